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

/// The generalised eigenvectors of one cross-section's filter matrix.
struct SectionModes {
    std::size_t count = 0;
    std::vector<double> phi;    ///< phi[c * count + m]: cell c of mode m, Phi^T V Phi = I
    std::vector<double> lambda; ///< M phi_m = lambda_m V phi_m (lambda_0 = 1, the uniform mode)

    /// alpha = x Phi and x = alpha Phi^T over `layers` rows of `count` values (dense products).
    void toModes(std::span<const double> x, std::span<double> alpha, std::size_t layers) const;
    void fromModes(std::span<const double> alpha, std::span<double> x, std::size_t layers) const;
};

/// The section matrix as the filter assembles it: diagonal per cell, and up to four lateral
/// neighbours with their (positive) off-diagonal weights; V the open volumes.
SectionModes sectionModes(std::span<const double> diagonal, std::span<const std::array<std::uint32_t, 4>> lateral,
                          std::span<const std::array<double, 4>> weight, std::span<const double> volume);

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
