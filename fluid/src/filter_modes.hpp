#pragma once
// The diffusion filter's direct solve on a prismatic region with a small cross-section
// (docs/fluid.md, "Void fraction"): the filter's matrix is M (x) I + beta V (x) T, M = V + kappa L
// the section's matrix, V its open volumes and T the second difference along the layers. With the
// section's generalised eigenvectors (M phi = lambda V phi, Phi^T V Phi = I) it splits into one
// tridiagonal system (lambda_m + beta T) per mode: a transform, Thomas solves, a transform back.
#include "pellet/engine/vec3.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace pellet::fluid {

/// The generalised eigenvectors of one cross-section's filter matrix, by symmetry class. The
/// grid's cells are centred on the region's axis, so the section is mirror-symmetric in x and in
/// y (no cell on a mirror line: an even number across). The mirrors commute with the filter's
/// matrix, so its modes split into four classes, even or odd in x and in y, each spanned by the
/// orbits' symmetrised vectors b_o = (e_c +- e_mx(c) +- e_my(c) +- e_mxy(c)) / 2: four Q x Q
/// blocks (Q = P / 4) in place of one P x P matrix, a quarter of the flops of each transform. A
/// section that is not symmetric to 1e-12 is one class of single cells.
class SectionModes {
public:
    std::size_t count = 0;      ///< cells per layer, and modes
    std::vector<double> lambda; ///< M phi_m = lambda_m V phi_m, class by class (the uniform mode: 1)

    std::size_t classes() const { return mClasses.size(); }
    /// alpha = x Phi and x = alpha Phi^T over `layers` rows of `count` values, Phi^T V Phi = I.
    void toModes(std::span<const double> x, std::span<double> alpha, std::size_t layers);
    void fromModes(std::span<const double> alpha, std::span<double> x, std::size_t layers);

private:
    friend SectionModes sectionModes(std::span<const double>, std::span<const std::array<std::uint32_t, 4>>,
                                     std::span<const std::array<double, 4>>, std::span<const double>,
                                     std::span<const std::array<int, 2>>);
    struct Class {
        std::size_t first = 0;        ///< its first mode
        std::array<double, 4> sign{}; ///< of the orbit's cells in its vectors (1 for a lone cell)
        std::vector<double> psi;      ///< psi[o * Q + m]: orbit o's coefficient in the class's mode m
    };
    std::vector<std::array<std::uint32_t, 4>> mOrbits; ///< c, mx(c), my(c), mxy(c), or a lone cell
    std::size_t mOrbitSize = 1;
    std::vector<Class> mClasses;
    std::vector<double> mFolded, mProduct; ///< per (layer, orbit)
};

/// The section matrix as the filter assembles it: diagonal per cell, and up to four lateral
/// neighbours with their (positive) off-diagonal weights; V the open volumes; ij each cell's
/// section coordinates (cells i = -n..n-1 about the axis, so the mirror of i is -1 - i).
SectionModes sectionModes(std::span<const double> diagonal, std::span<const std::array<std::uint32_t, 4>> lateral,
                          std::span<const std::array<double, 4>> weight, std::span<const double> volume,
                          std::span<const std::array<int, 2>> ij);

/// Solves (lambda_m + beta T) x_m = r_m for every mode m at once along a window of layers, T the
/// second difference with zero-flux ends, or around a ring of layers (Sherman-Morrison on the
/// cyclic system, Press et al., Numerical Recipes 2.7). x is stored layer by layer,
/// x[l * modes + m], so that each sweep runs over the modes in lockstep.
class LayerSolver {
public:
    void factor(std::span<const double> lambda, double beta, std::size_t layers, bool ring);
    bool factored(std::size_t modes, std::size_t layers, bool ring) const
    {
        return mModes == modes && mLayers == layers && mRing == ring && !mInverse.empty();
    }
    template <class T> void solve(std::span<T> x) const;

private:
    template <class T> void thomas(std::span<T> x) const;
    std::size_t mModes = 0, mLayers = 0;
    bool mRing = false;
    double mBeta = 0.0;
    std::vector<double> mInverse, mUpper;   ///< per (l, m): 1 / pivot and beta / pivot
    std::vector<double> mZ, mGamma, mScale; ///< the ring's correction vector and its factors per mode
};

} // namespace pellet::fluid
