#pragma once
// The variable-coefficient pressure equation of the projection (docs/fluid.md,
// "volume_averaged"): for each cell c,
//     sum_f C_f (phi_n - phi_c) - C_out phi_c = b_c,   C_f = a_f h eps_f,  C_out = a h eps_c/(h/2),
// zero flux through walls and the inlet, phi = 0 half a cell above the top cells (the outlet).
// SPD after a sign change; solved by preconditioned conjugate gradients, preconditioned by either
// two levels, Jacobi plus an exact solve of the layer-averaged (1D, tridiagonal) problem, which
// removes the slow axial modes of a long pipe, or an aggregation multigrid V-cycle
// (multigrid.hpp). The CG's loops run in parallel, each product fused with the dot product that
// follows it, and its sums in a tree fixed by the cell count (the same bits on any number of
// threads).
#include "multigrid.hpp"

#include "pellet/fluid/grid.hpp"

#include <array>
#include <memory>
#include <vector>

namespace pellet::fluid {

class PressureEquation {
public:
    enum class Preconditioner { TwoLevel, Multigrid };
    PressureEquation(const Grid& grid, Preconditioner preconditioner);
    PressureEquation(const PressureEquation&) = delete;
    PressureEquation& operator=(const PressureEquation&) = delete;

    /// The coefficients for a void-fraction field (per cell).
    void assemble(const std::vector<double>& eps);
    /// Solves for phi from zero to ||residual|| <= relativeTolerance ||b||; returns the
    /// iterations. Throws std::runtime_error when PCG does not converge in 2000 iterations.
    int solve(const std::vector<double>& b, std::vector<double>& phi, double relativeTolerance);

    double coefficient(std::size_t c, int face) const { return mCoef[c][std::size_t(face)]; }
    double outletCoefficient(std::size_t c) const { return mOutlet[c]; }

private:
    /// (A x)_c for the SPD form A = diag - off-diagonals.
    double product(const std::vector<double>& x, std::size_t c) const;
    void precondition(const std::vector<double>& r, std::vector<double>& z);
    void twoLevel(const double* r, double* z);

    const Grid& mGrid;
    std::vector<double> mR, mZ, mP, mQ; ///< PCG's residual, preconditioned residual, direction, A p
    std::vector<std::array<double, 6>> mCoef;
    std::vector<double> mOutlet, mDiag;
    // The two-level preconditioner's coarse problem: one unknown per layer (R sums a layer's
    // cells), A_c = R A R^T, tridiagonal; its LDL^T pivots and couplings.
    std::vector<double> mCoarsePivot, mCoarseLower, mCoarseR, mCoarseX;
    std::unique_ptr<AggregationMultigrid> mMultigrid; ///< null: the two-level preconditioner
};

} // namespace pellet::fluid
