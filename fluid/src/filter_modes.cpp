#include "filter_modes.hpp"

#include <Eigen/Eigenvalues>

#include <stdexcept>

namespace pellet::fluid {

SectionModes sectionModes(std::span<const double> diagonal, std::span<const std::array<std::uint32_t, 4>> lateral,
                          std::span<const std::array<double, 4>> weight, std::span<const double> volume)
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
    // The generalised symmetric-definite problem, normalised so that Phi^T V Phi = I.
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(M, V);
    if (solver.info() != Eigen::Success) throw std::runtime_error("the filter's section modes did not converge");
    SectionModes s;
    s.count = std::size_t(n);
    s.phi.resize(s.count * s.count);
    s.lambda.resize(s.count);
    for (Eigen::Index m = 0; m < n; ++m) {
        s.lambda[std::size_t(m)] = solver.eigenvalues()(m);
        for (Eigen::Index c = 0; c < n; ++c) {
            const double v = solver.eigenvectors()(c, m);
            s.phi[std::size_t(c * n + m)] = v;
        }
    }
    return s;
}

namespace {
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstRows = Eigen::Map<const RowMajor>;
using Rows = Eigen::Map<RowMajor>;
} // namespace

void SectionModes::toModes(std::span<const double> x, std::span<double> alpha, std::size_t layers) const
{
    const auto L = Eigen::Index(layers), P = Eigen::Index(count);
    Rows(alpha.data(), L, P).noalias() = ConstRows(x.data(), L, P) * ConstRows(phi.data(), P, P);
}

void SectionModes::fromModes(std::span<const double> alpha, std::span<double> x, std::size_t layers) const
{
    const auto L = Eigen::Index(layers), P = Eigen::Index(count);
    Rows(x.data(), L, P).noalias() = ConstRows(alpha.data(), L, P) * ConstRows(phi.data(), P, P).transpose();
}

void LayerSolver::factor(std::span<const double> lambda, double beta, std::size_t layers, bool ring)
{
    const std::size_t P = lambda.size(), L = layers;
    mModes = P, mLayers = L, mRing = ring, mBeta = beta;
    mInverse.assign(L * P, 0.0);
    mUpper.assign(L * P, 0.0);
    mGamma.assign(ring ? P : 0, 0.0);
    for (std::size_t m = 0; m < P; ++m) {
        // The diagonal: lambda plus beta per vertical neighbour; a ring's corners are moved onto
        // its first and last diagonal (gamma = -diagonal_0).
        auto diagonal = [&](std::size_t l) {
            const double neighbours = ring ? 2.0 : double((l > 0) + (l + 1 < L));
            double d = lambda[m] + beta * neighbours;
            if (ring && l == 0) d -= -(lambda[m] + 2.0 * beta);
            if (ring && l + 1 == L) d -= beta * beta / -(lambda[m] + 2.0 * beta);
            return d;
        };
        double pivot = diagonal(0);
        for (std::size_t l = 0;;) {
            mInverse[l * P + m] = 1.0 / pivot;
            mUpper[l * P + m] = beta / pivot;
            if (++l == L) break;
            pivot = diagonal(l) - beta * beta / pivot;
        }
        if (ring) mGamma[m] = -(lambda[m] + 2.0 * beta);
    }
    if (!ring) return;
    // z = T'^-1 u, u = (gamma, 0 .. 0, -beta), and 1 / (1 + v . z), v = (1, 0 .. 0, -beta / gamma).
    mZ.assign(L * P, 0.0);
    for (std::size_t m = 0; m < P; ++m) mZ[m] = mGamma[m], mZ[(L - 1) * P + m] = -beta;
    thomas(std::span<double>(mZ));
    mScale.resize(P);
    for (std::size_t m = 0; m < P; ++m) mScale[m] = 1.0 / (1.0 + mZ[m] - beta * mZ[(L - 1) * P + m] / mGamma[m]);
}

template <class T> void LayerSolver::thomas(std::span<T> x) const
{
    const std::size_t P = mModes, L = mLayers;
    for (std::size_t m = 0; m < P; ++m) x[m] = mInverse[m] * x[m];
    for (std::size_t l = 1; l < L; ++l)
        for (std::size_t m = 0; m < P; ++m) {
            const std::size_t k = l * P + m;
            x[k] = mInverse[k] * (x[k] + mBeta * x[k - P]);
        }
    for (std::size_t l = L - 1; l-- > 0;)
        for (std::size_t m = 0; m < P; ++m) {
            const std::size_t k = l * P + m;
            x[k] += mUpper[k] * x[k + P];
        }
}

template <class T> void LayerSolver::solve(std::span<T> x) const
{
    thomas(x);
    if (!mRing) return;
    const std::size_t P = mModes, L = mLayers;
    for (std::size_t m = 0; m < P; ++m) {
        const T f = mScale[m] * (x[m] - (mBeta / mGamma[m]) * x[(L - 1) * P + m]);
        for (std::size_t l = 0; l < L; ++l) x[l * P + m] -= mZ[l * P + m] * f;
    }
}

template void LayerSolver::solve<double>(std::span<double>) const;
template void LayerSolver::solve<Vec3>(std::span<Vec3>) const;

} // namespace pellet::fluid
