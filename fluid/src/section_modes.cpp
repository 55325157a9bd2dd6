// The filter's section modes (fluid/src/filter_modes.hpp): the generalised eigenvectors of the
// cross-section's filter matrix, by the classes of its mirror symmetry. Set-up only, once a run.
#include "filter_modes.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace pellet::fluid {

namespace {

/// The orbits {c, mx(c), my(c), mxy(c)} of the section under its two mirrors, from the cells of
/// the quadrant i, j >= 0; empty when a mirror image is missing or the matrix or the volumes are
/// not invariant under both mirrors to 1e-12 of their largest entry.
std::vector<std::array<std::uint32_t, 4>> mirrorOrbits(const Eigen::MatrixXd& M, std::span<const double> volume,
                                                       std::span<const std::array<int, 2>> ij)
{
    const std::size_t n = ij.size();
    std::map<std::array<int, 2>, std::uint32_t> index;
    for (std::size_t c = 0; c < n; ++c) index[ij[c]] = std::uint32_t(c);
    std::vector<std::array<std::uint32_t, 4>> image(n), orbits;
    for (std::size_t c = 0; c < n; ++c) {
        const auto [i, j] = ij[c];
        const std::array<std::array<int, 2>, 3> mirrors{{{-1 - i, j}, {i, -1 - j}, {-1 - i, -1 - j}}};
        image[c][0] = std::uint32_t(c);
        for (std::size_t g = 0; g < 3; ++g) {
            const auto it = index.find(mirrors[g]);
            if (it == index.end()) return {};
            image[c][g + 1] = it->second;
        }
        if (i >= 0 && j >= 0) orbits.push_back(image[c]);
    }
    const double tolerance = 1e-12 * M.cwiseAbs().maxCoeff();
    const double largestVolume = *std::max_element(volume.begin(), volume.end());
    for (std::size_t g = 1; g <= 2; ++g)
        for (std::size_t a = 0; a < n; ++a) {
            if (std::abs(volume[image[a][g]] - volume[a]) > 1e-12 * largestVolume) return {};
            for (std::size_t b = 0; b < n; ++b)
                if (std::abs(M(image[a][g], image[b][g]) - M(Eigen::Index(a), Eigen::Index(b))) > tolerance) return {};
        }
    return orbits;
}

} // namespace

SectionModes sectionModes(std::span<const double> diagonal, std::span<const std::array<std::uint32_t, 4>> lateral,
                          std::span<const std::array<double, 4>> weight, std::span<const double> volume,
                          std::span<const std::array<int, 2>> ij)
{
    const auto n = Eigen::Index(diagonal.size());
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index c = 0; c < n; ++c) {
        const auto k = std::size_t(c);
        M(c, c) += diagonal[k];
        for (std::size_t q = 0; q < 4; ++q) M(c, Eigen::Index(lateral[k][q])) -= weight[k][q];
        V(c, c) = volume[k];
    }
    SectionModes s;
    s.count = std::size_t(n);
    s.lambda.resize(s.count);
    s.mOrbits = mirrorOrbits(M, volume, ij);
    std::vector<std::array<double, 4>> signs{{1, 1, 1, 1}, {1, -1, 1, -1}, {1, 1, -1, -1}, {1, -1, -1, 1}};
    s.mOrbitSize = 4;
    if (s.mOrbits.empty()) { // one class of single cells
        for (std::uint32_t c = 0; c < std::uint32_t(n); ++c) s.mOrbits.push_back({c, c, c, c});
        signs = {{1, 0, 0, 0}};
        s.mOrbitSize = 1;
    }
    const auto Q = Eigen::Index(s.mOrbits.size());
    const double scale = 1.0 / std::sqrt(double(s.mOrbitSize));
    for (const auto& sign : signs) {
        Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, Q); // the class's orthonormal basis
        for (Eigen::Index o = 0; o < Q; ++o)
            for (std::size_t g = 0; g < s.mOrbitSize; ++g) B(s.mOrbits[std::size_t(o)][g], o) += scale * sign[g];
        // The generalised symmetric-definite problem of the block, normalised so that
        // Psi^T (B^T V B) Psi = I, hence Phi = B Psi has Phi^T V Phi = I.
        const Eigen::MatrixXd block = B.transpose() * M * B, blockVolume = B.transpose() * V * B;
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(block, blockVolume);
        if (solver.info() != Eigen::Success) throw std::runtime_error("the filter's section modes did not converge");
        SectionModes::Class k;
        k.first = s.mClasses.size() * std::size_t(Q);
        k.sign = sign;
        k.psi.resize(std::size_t(Q * Q));
        for (Eigen::Index m = 0; m < Q; ++m) {
            s.lambda[k.first + std::size_t(m)] = solver.eigenvalues()(m);
            for (Eigen::Index o = 0; o < Q; ++o) k.psi[std::size_t(o * Q + m)] = solver.eigenvectors()(o, m);
        }
        s.mClasses.push_back(std::move(k));
    }
    return s;
}

} // namespace pellet::fluid
