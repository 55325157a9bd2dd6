#pragma once
// An aggregation multigrid V-cycle for the pressure equation's SPD 7-point matrix
//     (A x)_c = d_c x_c - sum_f a_cf x_nb(c,f),
// used as PCG's preconditioner (docs/fluid.md, "volume_averaged"). Each coarse cell is a
// 2 x 2 x 2 block of the finer level's lattice, so its Galerkin operator R A R^T (R sums a
// block, P = R^T repeats the block's value) is again a 7-point matrix, built by summing the
// fine couplings that cross blocks. The topology is built once per grid; the coefficients once
// per fluid step, since eps changes them. Smoother: one red-black Gauss-Seidel sweep (cells
// coloured by the parity of i + j + k, so that each colour's updates are independent and run
// in parallel, the same bits on any number of threads) before the coarse correction, red then
// black, and one after, black then red, which keeps the cycle symmetric, as PCG needs; the
// coarsest level (at most a few hundred cells) is solved by a dense Cholesky factor. The coarse
// correction is over-corrected by 1.5: a piecewise-constant prolongation leaves the coarse
// correction too small (its Galerkin operator is stiffer than the smooth error it corrects;
// Braess, Computing 54 (1995) 1; Blaheta, Numer. Lin. Alg. Appl. 1986), and a scalar factor in
// (0, 2) keeps the symmetric cycle positive definite. Measured (CFDEM scene, one thread): PCG
// iterations 19.8 / 19.6 / 27.9 -> 12.7 / 12.1 / 14.6 on cells of d/2, d/3, d/4
// (analysis/bench/results/2026-12-21-multigrid-overcorrection.md).
#include "pellet/fluid/grid.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace pellet::fluid {

class AggregationMultigrid {
public:
    explicit AggregationMultigrid(const Grid& grid);

    /// The fine level's coefficients: diagonal d_c and face couplings a_cf (0 across walls).
    void setup(const std::vector<double>& diag, const std::vector<std::array<double, 6>>& coupling);
    /// z = V-cycle applied to r.
    void apply(const double* r, double* z);

private:
    struct Level {
        std::vector<std::array<std::int32_t, 6>> neighbor; ///< -1: none
        std::vector<std::array<double, 6>> coupling;
        std::vector<double> diag, inverseDiag;
        std::vector<std::int32_t> parent;                 ///< the coarser level's cell (not on the coarsest)
        std::vector<std::uint32_t> childStart, children;  ///< the finer level's cells of each (CSR)
        std::array<std::vector<std::uint32_t>, 2> colour; ///< red and black cells; empty: lexicographic
        std::vector<double> r, z;
        std::size_t size() const { return diag.size(); }
    };
    void coarsen(const Level& fine, const std::vector<std::array<int, 3>>& ijk, Level& coarse,
                 std::vector<std::array<int, 3>>& coarseIjk, std::vector<std::int32_t>& parent);
    void cycle(std::size_t level);
    void sweep(Level& L, bool forward);
    void sweepFromZero(Level& L); ///< the forward sweep from z = 0
    void relax(Level& L, std::size_t c);
    static void colour(Level& L, const std::vector<std::array<int, 3>>& ijk);
    void factorCoarsest();
    void solveCoarsest();

    std::vector<Level> mLevels;
    std::vector<double> mCholesky; ///< the coarsest level's lower factor, row-major
};

} // namespace pellet::fluid
