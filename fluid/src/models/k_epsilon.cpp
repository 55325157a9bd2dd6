#include "k_epsilon.hpp"

#include <algorithm>
#include <cmath>

namespace pellet::fluid {

namespace {
constexpr double kFloor = 1e-14, eFloor = 1e-16;
}

KEpsilon::KEpsilon(const Grid& grid, const KEpsilonSettings& settings, double hydraulicDiameter)
    : mGrid(grid), mSettings(settings),
      mLength(settings.inletLength > 0.0 ? settings.inletLength : 0.07 * hydraulicDiameter)
{
    const std::size_t n = grid.size();
    mWallCell.assign(n, 0);
    for (std::size_t c = 0; c < n; ++c) mWallCell[c] = grid.wallArea(c) > 0.0;
}

double KEpsilon::inletK(const FluidProperties& fluid, double t) const
{
    const double u = mSettings.inletIntensity * fluid.superficialVelocity(t);
    return std::max(kFloor, 1.5 * u * u);
}

double KEpsilon::inletEpsilon(const FluidProperties& fluid, double t) const
{
    return std::max(eFloor, std::pow(Cmu, 0.75) * std::pow(inletK(fluid, t), 1.5) / mLength);
}

void KEpsilon::initialize(const FluidProperties& fluid, double t)
{
    const std::size_t n = mGrid.size();
    mK.assign(n, mSettings.initialK >= 0.0 ? std::max(kFloor, mSettings.initialK) : inletK(fluid, t));
    mE.assign(n, mSettings.initialEpsilon >= 0.0 ? std::max(eFloor, mSettings.initialEpsilon) : inletEpsilon(fluid, t));
    mWall.assign(n, 0.0);
    for (std::size_t c = 0; c < n; ++c)
        if (mWallCell[c]) mWall[c] = fluid.viscosity / fluid.density / mGrid.wallDistance(c);
    updateViscosity();
}

void KEpsilon::updateViscosity()
{
    mNut.resize(mK.size());
    for (std::size_t c = 0; c < mK.size(); ++c) mNut[c] = Cmu * mK[c] * mK[c] / mE[c];
}

double KEpsilon::strainRate2(const std::vector<Vec3>& u, std::size_t c) const
{
    // grad u by central differences (one-sided where a neighbour is missing).
    const double h = mGrid.cellSize();
    double g[3][3] = {};
    for (int d = 0; d < 3; ++d) {
        const auto lo = mGrid.neighbors(c)[std::size_t(2 * d)], hi = mGrid.neighbors(c)[std::size_t(2 * d + 1)];
        const Vec3 a = lo >= 0 ? u[std::size_t(lo)] : u[c], b = hi >= 0 ? u[std::size_t(hi)] : u[c];
        const double span = ((lo >= 0) + (hi >= 0)) * h;
        if (span == 0.0) continue;
        for (int i = 0; i < 3; ++i) g[i][d] = (b[i] - a[i]) / span; // du_i/dx_d
    }
    double s2 = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double s = 0.5 * (g[i][j] + g[j][i]);
            s2 += s * s;
        }
    return 2.0 * s2;
}

void KEpsilon::updateWalls(const FluidProperties& fluid, const std::vector<Vec3>& u)
{
    const double nu = fluid.viscosity / fluid.density;
    for (std::size_t c = 0; c < mGrid.size(); ++c) {
        if (!mWallCell[c]) continue;
        const double y = mGrid.wallDistance(c), up = norm(u[c]);
        // u_tau from the viscous sublayer, then from the log law above y+ = 11.25.
        double tau = std::sqrt(nu * up / y);
        if (tau * y / nu > 11.25)
            for (int it = 0; it < 30; ++it) tau = kappa * up / std::log(E * y * tau / nu);
        mWall[c] = up > 0.0 ? tau * tau / up : nu / y;
        mK[c] = std::max(kFloor, tau * tau / std::sqrt(Cmu));
        mE[c] = std::max(eFloor, tau * tau * tau / (kappa * y));
    }
}

void KEpsilon::advance(const FluidProperties& fluid, double t, double dt, const std::vector<Vec3>& u,
                       const std::vector<std::array<double, 3>>& flux, const std::vector<double>& alpha,
                       const std::vector<double>& alphaOld)
{
    if (mSettings.implicitTransport)
        advanceImplicit(fluid, t, dt, u, flux, alpha, alphaOld);
    else
        advanceExplicit(fluid, t, dt, u, flux, alpha, alphaOld);
    updateViscosity();
}

void KEpsilon::advanceImplicit(const FluidProperties& fluid, double t, double dt, const std::vector<Vec3>& u,
                               const std::vector<std::array<double, 3>>& flux, const std::vector<double>& alpha,
                               const std::vector<double>& alphaOld)
{
    const Grid& g = mGrid;
    const std::size_t n = g.size();
    const double h = g.cellSize(), nu = fluid.viscosity / fluid.density;
    if (mA.diag.size() != n) {
        mA.resize(n);
        for (std::size_t c = 0; c < n; ++c) mA.neighbor[c] = g.neighborsOrSelf(c);
    }
    mProduction.resize(n);
    mB.resize(n);
    forCells(n, [&](std::size_t c) { mProduction[c] = mNut[c] * strainRate2(u, c); });
    mKOld = mK, mEOld = mE; // into the kept arrays: no allocation per step
    const std::vector<double>&kOld = mKOld, &eOld = mEOld;
    // The wall functions first: their k and e are fixed values of the wall cells' rows, which
    // is what the interior cells balance against (as after each explicit sub-step).
    updateWalls(fluid, u);
    const double inflow = fluid.superficialVelocity(t + dt);
    // One field: (alpha V/dt + alpha V sink) q + advection - diffusion = alphaOld V q^n/dt + alpha V
    // source, with the sink and source rates from the old k and e.
    auto solveField = [&](std::vector<double>& q, double sigma, double inletValue, auto sinkRate, auto source) {
        forCells(n, [&](std::size_t c) {
            if (mWallCell[c]) {
                mA.diag[c] = 1.0, mA.off[c] = {}, mB[c] = q[c];
                return;
            }
            const double V = g.openVolume(c);
            double diag = alpha[c] * V * (1.0 / dt + sinkRate(c));
            std::array<double, 6> off{};
            for (std::size_t f = 0; f < 6; ++f) {
                const auto nb = g.neighbors(c)[f];
                if (nb < 0) continue;
                const auto m = std::size_t(nb);
                const double D = 0.5 * (alpha[c] + alpha[m]) * g.faceFraction(c, int(f)) * h *
                                 (nu + 0.5 * (mNut[c] + mNut[m]) / sigma);
                diag += D;
                off[f] -= D;
            }
            double b = alphaOld[c] * V * q[c] / dt + alpha[c] * V * source(c);
            if (addUpwindAdvection(g, flux, c, diag, off)) b += inflow * g.openFraction()[c] * h * h * inletValue;
            mA.diag[c] = diag;
            mA.off[c] = off;
            mB[c] = b;
        });
        solveBiCGStab(mA, mB, q, 1e-5, mWork, "k-epsilon");
    };
    solveField(
        mK, sigmaK, inletK(fluid, t + dt), [&](std::size_t c) { return eOld[c] / kOld[c]; },
        [&](std::size_t c) { return mProduction[c]; });
    solveField(
        mE, sigmaE, inletEpsilon(fluid, t + dt), [&](std::size_t c) { return C2 * eOld[c] / kOld[c]; },
        [&](std::size_t c) { return C1 * mProduction[c] * eOld[c] / kOld[c]; });
    for (std::size_t c = 0; c < n; ++c) mK[c] = std::max(kFloor, mK[c]), mE[c] = std::max(eFloor, mE[c]);
}

void KEpsilon::advanceExplicit(const FluidProperties& fluid, double t, double dt, const std::vector<Vec3>& u,
                               const std::vector<std::array<double, 3>>& flux, const std::vector<double>& alpha,
                               const std::vector<double>& alphaOld)
{
    const Grid& g = mGrid;
    const std::size_t n = g.size();
    const double h = g.cellSize(), nu = fluid.viscosity / fluid.density;
    std::vector<double> production(n);
    double cfl = 0.0, diffusion = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
        production[c] = mNut[c] * strainRate2(u, c);
        double out = 0.0;
        for (int d = 0; d < 3; ++d) out += std::abs(flux[c][std::size_t(d)]);
        cfl = std::max(cfl, out * dt / (alpha[c] * g.openVolume(c)));
        diffusion = std::max(diffusion, (nu + mNut[c] / sigmaK) * dt * 6.0 / (h * h));
    }
    const int steps = std::max(1, int(std::ceil(std::max(cfl / 0.5, diffusion / 0.25))));
    const double tau = dt / steps;
    std::vector<double> k(n), e(n);
    for (int s = 0; s < steps; ++s) {
        const double w0 = double(s) / steps, w1 = double(s + 1) / steps; // alpha through the step
        const double ts = t + w1 * dt;
        const double kIn = inletK(fluid, ts), eIn = inletEpsilon(fluid, ts);
        for (std::size_t c = 0; c < n; ++c) {
            double ak = 0.0, ae = 0.0; // advection and diffusion, per cell [m^3 x field / s]
            for (int d = 0; d < 3; ++d) {
                const auto up = g.neighbors(c)[std::size_t(2 * d + 1)], down = g.neighbors(c)[std::size_t(2 * d)];
                const double out = flux[c][std::size_t(d)];
                if (up >= 0) {
                    const auto m = std::size_t(up);
                    ak -= out * (out > 0 ? mK[c] : mK[m]);
                    ae -= out * (out > 0 ? mE[c] : mE[m]);
                } else if (d == 2 && g.layer(c) == g.layers() - 1) { // the outlet: zero gradient
                    ak -= out * mK[c];
                    ae -= out * mE[c];
                }
                if (down >= 0) {
                    const auto m = std::size_t(down);
                    const double in = flux[m][std::size_t(d)];
                    ak += in * (in > 0 ? mK[m] : mK[c]);
                    ae += in * (in > 0 ? mE[m] : mE[c]);
                } else if (d == 2 && g.layer(c) == 0) { // the inlet
                    const double in = fluid.superficialVelocity(ts) * g.openFraction()[c] * h * h;
                    ak += in * kIn;
                    ae += in * eIn;
                }
            }
            for (int f = 0; f < 6; ++f) {
                const auto nb = g.neighbors(c)[std::size_t(f)];
                if (nb < 0) continue;
                const auto m = std::size_t(nb);
                const double conductance = 0.5 * (alpha[c] + alpha[m]) * g.faceFraction(c, f) * h, // A_f / h
                    nut = 0.5 * (mNut[c] + mNut[m]);
                ak += conductance * (nu + nut / sigmaK) * (mK[m] - mK[c]);
                ae += conductance * (nu + nut / sigmaE) * (mE[m] - mE[c]);
            }
            const double V = g.openVolume(c);
            const double a0 = alphaOld[c] + w0 * (alpha[c] - alphaOld[c]),
                         a1 = alphaOld[c] + w1 * (alpha[c] - alphaOld[c]);
            const double rate = mE[c] / mK[c]; // e/k [1/s], the sinks taken implicitly
            k[c] = (a0 * V * mK[c] + tau * (ak + a1 * V * production[c])) / (a1 * V * (1.0 + tau * rate));
            e[c] =
                (a0 * V * mE[c] + tau * (ae + a1 * V * C1 * production[c] * rate)) / (a1 * V * (1.0 + tau * C2 * rate));
        }
        for (std::size_t c = 0; c < n; ++c) mK[c] = std::max(kFloor, k[c]), mE[c] = std::max(eFloor, e[c]);
        updateWalls(fluid, u);
    }
}

} // namespace pellet::fluid
