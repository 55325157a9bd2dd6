#include "pressure.hpp"

#include "pellet/engine/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pellet::fluid {

PressureEquation::PressureEquation(const Grid& grid, Preconditioner preconditioner) : mGrid(grid)
{
    if (preconditioner == Preconditioner::Multigrid) mMultigrid = std::make_unique<AggregationMultigrid>(grid);
}

void PressureEquation::assemble(const std::vector<double>& eps)
{
    const Grid& g = mGrid;
    const std::size_t n = g.size();
    const double h = g.cellSize(), area = h * h;
    mCoef.resize(n);
    mOutlet.resize(n);
    mDiag.resize(n);
    forEachIndex(
        n,
        [&](std::size_t c) {
            double diag = 0.0;
            for (int f = 0; f < 6; ++f) {
                const auto nb = g.neighbors(c)[std::size_t(f)];
                const double a = nb < 0 ? 0.0 : g.faceFraction(c, f) * area / h * 0.5 * (eps[c] + eps[std::size_t(nb)]);
                mCoef[c][std::size_t(f)] = a;
                diag += a;
            }
            // The top layer's cells: whole layers, so the area fraction is the volume fraction.
            mOutlet[c] = g.layer(c) == g.layers() - 1 ? g.openFraction()[c] * area / (0.5 * h) * eps[c] : 0.0;
            mDiag[c] = diag + mOutlet[c];
        },
        kLightInlineMax);
    if (mMultigrid) {
        mMultigrid->setup(mDiag, mCoef);
        return;
    }
    // A_c: a layer's diagonal is what its cells couple to other layers and to the outlet (the
    // couplings within the layer cancel); the off-diagonal is minus the summed axial couplings.
    const int L = g.layers();
    std::vector<double> diag(std::size_t(L), 0.0), lower(std::size_t(L), 0.0);
    for (std::size_t c = 0; c < n; ++c) {
        const auto l = std::size_t(g.layer(c));
        diag[l] += mCoef[c][4] + mCoef[c][5] + mOutlet[c];
        lower[l] += mCoef[c][4]; // to the layer below
    }
    mCoarsePivot.assign(std::size_t(L), 0.0);
    mCoarseLower = lower;
    for (int l = 0; l < L; ++l) {
        const auto k = std::size_t(l);
        mCoarsePivot[k] = diag[k] - (l > 0 ? lower[k] * lower[k] / mCoarsePivot[k - 1] : 0.0);
    }
    mCoarseR.assign(std::size_t(L), 0.0);
    mCoarseX.assign(std::size_t(L), 0.0);
}

double PressureEquation::product(const std::vector<double>& x, std::size_t c) const
{
    // Without a branch: a missing neighbour is the cell itself with a zero coefficient.
    double s = mDiag[c] * x[c];
    const auto& nb = mGrid.neighborsOrSelf(c);
    for (std::size_t f = 0; f < 6; ++f) s -= mCoef[c][f] * x[nb[f]];
    return s;
}

/// Two-level additive preconditioner z = D^-1 r + R^T A_c^-1 R r (both parts SPD). Jacobi alone
/// took 352 PCG iterations on the reference bed's 12 320 cells; a line preconditioner along the
/// axis, tried, saved only 16 %: the slow modes are the layer-uniform ones, which the coarse part
/// solves exactly.
void PressureEquation::precondition(const std::vector<double>& r, std::vector<double>& z)
{
    if (mMultigrid)
        mMultigrid->apply(r.data(), z.data());
    else
        twoLevel(r.data(), z.data());
}

void PressureEquation::twoLevel(const double* a, double* b)
{
    const Grid& g = mGrid;
    const int L = g.layers();
    std::fill(mCoarseR.begin(), mCoarseR.end(), 0.0);
    for (std::size_t c = 0; c < g.size(); ++c) mCoarseR[std::size_t(g.layer(c))] += a[c];
    // L D L^T of the tridiagonal A_c (off-diagonals -lower): forward, then backward.
    auto& x = mCoarseX;
    for (int l = 0; l < L; ++l) {
        const auto k = std::size_t(l);
        x[k] = mCoarseR[k] + (l > 0 ? mCoarseLower[k] * x[k - 1] / mCoarsePivot[k - 1] : 0.0);
    }
    for (int l = L - 1; l >= 0; --l) {
        const auto k = std::size_t(l);
        x[k] = (x[k] + (l + 1 < L ? mCoarseLower[k + 1] * x[k + 1] : 0.0)) / mCoarsePivot[k];
    }
    for (std::size_t c = 0; c < g.size(); ++c) b[c] = a[c] / mDiag[c] + x[std::size_t(g.layer(c))];
}

int PressureEquation::solve(const std::vector<double>& b, std::vector<double>& phi, double relativeTolerance)
{
    // The SPD form: A phi = -b with A = diag - off-diagonals; from phi = 0, r = -b.
    const std::size_t n = b.size();
    for (auto* v : {&mR, &mZ, &mP, &mQ}) v->resize(n);
    phi.assign(n, 0.0);
    const double bb = deterministicSum<double>(n, [&](std::size_t c) {
        mR[c] = -b[c];
        return b[c] * b[c];
    });
    const double goal = relativeTolerance * relativeTolerance * bb;
    double rr = bb;
    if (rr <= goal || bb == 0.0) return 0;
    precondition(mR, mZ);
    double rz = deterministicSum<double>(n, [&](std::size_t c) {
        mP[c] = mZ[c];
        return mR[c] * mZ[c];
    });
    constexpr int kMaxIterations = 2000;
    for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
        const double pq = deterministicSum<double>(n, [&](std::size_t c) {
            mQ[c] = product(mP, c);
            return mP[c] * mQ[c];
        });
        if (!(pq > 0.0) || !std::isfinite(rz))
            throw std::runtime_error("pressure equation: PCG broke down (p.Ap = " + std::to_string(pq) + ")");
        const double alpha = rz / pq;
        rr = deterministicSum<double>(n, [&](std::size_t c) {
            phi[c] += alpha * mP[c];
            mR[c] -= alpha * mQ[c];
            return mR[c] * mR[c];
        });
        if (rr <= goal) return iteration;
        precondition(mR, mZ);
        const double rzNext = deterministicSum<double>(n, [&](std::size_t c) { return mR[c] * mZ[c]; });
        const double beta = rzNext / rz;
        rz = rzNext;
        forEachIndex(
            n, [&](std::size_t c) { mP[c] = mZ[c] + beta * mP[c]; }, kLightInlineMax);
    }
    throw std::runtime_error("pressure equation: PCG did not converge in 2000 iterations (residual " +
                             std::to_string(std::sqrt(rr / bb)) + " of the right-hand side's)");
}

} // namespace pellet::fluid
