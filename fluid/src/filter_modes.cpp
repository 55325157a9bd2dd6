#include "filter_modes.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace pellet::fluid {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstRows = Eigen::Map<const RowMajor>;
using Rows = Eigen::Map<RowMajor>;
using Stride = Eigen::OuterStride<>;
/// A class's columns of the modes' amplitudes (one row a layer, count values apart).
using ClassColumns = Eigen::Map<RowMajor, 0, Stride>;
using ConstClassColumns = Eigen::Map<const RowMajor, 0, Stride>;
} // namespace

void SectionModes::toModes(std::span<const double> x, std::span<double> alpha, std::size_t layers)
{
    const std::size_t P = count, Q = mOrbits.size();
    const double scale = 1.0 / std::sqrt(double(mOrbitSize));
    mFolded.resize(layers * Q);
    for (const Class& k : mClasses) {
        for (std::size_t l = 0; l < layers; ++l) { // the layer's components along the class's b_o
            const double* xl = x.data() + l * P;
            double* f = mFolded.data() + l * Q;
            for (std::size_t o = 0; o < Q; ++o) {
                double v = 0.0;
                for (std::size_t g = 0; g < mOrbitSize; ++g) v += k.sign[g] * xl[mOrbits[o][g]];
                f[o] = scale * v;
            }
        }
        const auto L = Eigen::Index(layers), q = Eigen::Index(Q);
        ClassColumns(alpha.data() + k.first, L, q, Stride(Eigen::Index(P))).noalias() =
            ConstRows(mFolded.data(), L, q) * ConstRows(k.psi.data(), q, q);
    }
}

void SectionModes::fromModes(std::span<const double> alpha, std::span<double> x, std::size_t layers)
{
    const std::size_t P = count, Q = mOrbits.size();
    const double scale = 1.0 / std::sqrt(double(mOrbitSize));
    mProduct.resize(layers * Q);
    std::fill(x.begin(), x.begin() + std::ptrdiff_t(layers * P), 0.0);
    for (const Class& k : mClasses) {
        const auto L = Eigen::Index(layers), q = Eigen::Index(Q);
        Rows(mProduct.data(), L, q).noalias() =
            ConstClassColumns(alpha.data() + k.first, L, q, Stride(Eigen::Index(P))) *
            ConstRows(k.psi.data(), q, q).transpose();
        for (std::size_t l = 0; l < layers; ++l) { // back along each b_o
            double* xl = x.data() + l * P;
            const double* f = mProduct.data() + l * Q;
            for (std::size_t o = 0; o < Q; ++o)
                for (std::size_t g = 0; g < mOrbitSize; ++g) xl[mOrbits[o][g]] += scale * k.sign[g] * f[o];
        }
    }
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
