// The volume-averaged model's projection (docs/fluid.md, "volume_averaged"): the pressure
// equation solved by PCG, the face fluxes and cell velocities corrected, the continuity
// residual, the pressure drop and the fields the coupling samples.
#include "volume_averaged.hpp"

namespace pellet::fluid {

Vec3 VolumeAveraged::cellGradient(const std::vector<double>& q, std::size_t c) const
{
    const Grid& g = *mGrid;
    const double h = g.cellSize();
    Vec3 grad;
    for (int d = 0; d < 3; ++d) {
        const auto lo = g.neighbors(c)[std::size_t(2 * d)], hi = g.neighbors(c)[std::size_t(2 * d + 1)];
        double sum = 0.0;
        int count = 0;
        if (lo >= 0) sum += (q[c] - q[std::size_t(lo)]) / h, ++count;
        if (hi >= 0)
            sum += (q[std::size_t(hi)] - q[c]) / h, ++count;
        else if (d == 2 && topLayer(c))
            sum += (0.0 - q[c]) / (0.5 * h), ++count;
        grad[d] = count ? sum / count : 0.0;
    }
    return grad;
}

int VolumeAveraged::project(double t, double dt, const std::vector<double>& epsOld)
{
    const Grid& g = *mGrid;
    const std::size_t n = g.size();
    const double h = g.cellSize(), rho = mFluid.density;
    forCells(n, [&](std::size_t c) {
        for (int d = 0; d < 3; ++d) {
            const auto nb = g.neighbors(c)[std::size_t(2 * d + 1)];
            if (nb >= 0) {
                const auto m = std::size_t(nb);
                const double e = 0.5 * (mEps[c] + mEps[m]);
                const double un = 0.5 * (mU[c][d] + mU[m][d]);
                const double rc = (dt / rho) * (0.5 * (mGradP[c][d] + mGradP[m][d]) - (mP[m] - mP[c]) / h);
                mFlux[c][std::size_t(d)] = g.faceFraction(c, 2 * d + 1) * area() * (e * un + (modelB() ? 1.0 : e) * rc);
            } else if (d == 2 && topLayer(c)) {
                mFlux[c][2] = section(c) * area() * mEps[c] * mU[c].z;
            } else {
                mFlux[c][std::size_t(d)] = 0.0;
            }
        }
    });
    std::vector<double>&b = mRhs, &phiv = mPhi;
    b.resize(n);
    forCells(n, [&](std::size_t c) { b[c] = (rho / dt) * divergence(c, t, dt, epsOld); });
    const int iterations = mPressure->solve(b, phiv, mSettings.pressureTolerance);
    forCells(n, [&](std::size_t c) {
        for (int d = 0; d < 3; ++d) {
            const auto nb = g.neighbors(c)[std::size_t(2 * d + 1)];
            if (nb >= 0)
                mFlux[c][std::size_t(d)] -=
                    (dt / rho) * mPressure->coefficient(c, 2 * d + 1) * (phiv[std::size_t(nb)] - phiv[c]);
            else if (d == 2 && topLayer(c))
                mFlux[c][2] -= (dt / rho) * mPressure->outletCoefficient(c) * (0.0 - phiv[c]);
        }
    });
    forCells(n, [&](std::size_t c) { mU[c] -= (dt / (rho * mEps[c]) * pressureWeight(c)) * cellGradient(phiv, c); });
    forCells(n, [&](std::size_t c) { mP[c] += phiv[c]; });
    return iterations;
}

double VolumeAveraged::divergence(std::size_t c, double t, double dt, const std::vector<double>& epsOld) const
{
    const Grid& g = *mGrid;
    double div = mFlux[c][0] + mFlux[c][1] + mFlux[c][2];
    for (int d = 0; d < 3; ++d) {
        const auto lo = g.neighbors(c)[std::size_t(2 * d)];
        if (lo >= 0)
            div -= mFlux[std::size_t(lo)][std::size_t(d)];
        else if (d == 2 && bottom(c))
            div -= mFluid.superficialVelocity(t) * section(c) * area();
    }
    if (mSettings.voidFractionRate) div += g.openVolume(c) * (mEps[c] - epsOld[c]) / dt;
    return div;
}

double VolumeAveraged::continuityResidual(double t, double dt, const std::vector<double>& epsOld) const
{
    double worst = 0.0;
    for (std::size_t c = 0; c < mGrid->size(); ++c) worst = std::max(worst, std::abs(divergence(c, t, dt, epsOld)));
    const double inflow = std::max(1e-30, mFluid.superficialVelocity(t) * mGrid->region().crossSection());
    return worst / inflow;
}

double VolumeAveraged::pressureDrop() const
{
    // Inlet pressure: the bottom cells extrapolated h/2 down, area-weighted; minus the
    // hydrostatic column, p(outlet) = 0.
    double sum = 0.0, weight = 0.0;
    for (std::size_t c = 0; c < mGrid->size(); ++c)
        if (bottom(c)) {
            const double w = section(c);
            sum += w * (mP[c] - 0.5 * mGrid->cellSize() * mGradP[c].z);
            weight += w;
        }
    const double L = mGrid->region().zMax - mGrid->region().zMin;
    return sum / weight + mFluid.density * mFluid.gravity.z * L;
}

void VolumeAveraged::updateFields(CellFields& fields)
{
    // For div tau, with this step's nu_t; laminar, it depends on the grid alone.
    if (mTurbulence || mViscousPlain.diag.size() != mGrid->size()) buildViscous(mViscousPlain, false);
    if (mInverseEps.size() != mEps.size()) rebuildViscous();
    const std::size_t n = mGrid->size();
    mGradP.resize(n);
    forCells(n, [&](std::size_t c) { mGradP[c] = cellGradient(mP, c); });
    fields.velocity = mU;
    fields.pressureGradient = mGradP;
    // div tau = mu lap u, from the same stencil without eps.
    std::vector<double>&y = mStressIn, &lap = mStressOut;
    y.resize(3 * n), lap.resize(3 * n);
    forCells(n, [&](std::size_t c) {
        for (int d = 0; d < 3; ++d) y[3 * c + std::size_t(d)] = mEps[c] * mU[c][d];
    });
    viscousPart(mTime, y.data(), lap.data(), mViscousPlain);
    if (mTurbulence) {
        fields.turbulentKineticEnergy = mTurbulence->k();
        fields.dissipationRate = mTurbulence->epsilon();
    }
    fields.viscousStress.resize(n);
    forCells(n, [&](std::size_t c) {
        fields.viscousStress[c] = mFluid.density * Vec3{lap[3 * c], lap[3 * c + 1], lap[3 * c + 2]};
    });
}

} // namespace pellet::fluid
