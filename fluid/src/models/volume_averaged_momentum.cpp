// The volume-averaged model's momentum predictor (docs/fluid.md, "volume_averaged"): the
// right-hand sides ARKStep integrates (advection and sources explicit, viscous diffusion
// implicit), or one backward-Euler step with the last fluxes; the grad-div term and the
// implicit drag.
#include "volume_averaged.hpp"

namespace pellet::fluid {

void VolumeAveraged::createImexPredictor(double t)
{
    mY = N_VNew_Serial(sunindextype(3 * mGrid->size()), mCtx);
    packState();
    // Before ARKStep and GMRES clone their vectors from mY, so that theirs have them too.
    checkSundials(N_VEnableFusedOps_Serial(mY, SUNTRUE), "fused vector operations");
    useFastReductions(mY);
    mArk.emplace("volume_averaged", explicitRhs, implicitRhs, this, t, mY, mCtx, mSettings.relativeTolerance,
                 mSettings.absoluteTolerance);
    void* ark = mArk->memory();
    mGmres = SUNLinSol_SPGMR(mY, SUN_PREC_LEFT, 10, mCtx);
    // Classical Gram-Schmidt: one fused multi-dot per Krylov vector (the modified one's
    // separate dot products took 40 % of the predictor).
    checkSundials(SUNLinSol_SPGMRSetGSType(mGmres, SUN_CLASSICAL_GS), "GMRES Gram-Schmidt");
    checkSundials(ARKStepSetLinearSolver(ark, mGmres, nullptr), "ARKStepSetLinearSolver");
    checkSundials(ARKStepSetLinear(ark, 0), "ARKStepSetLinear"); // the implicit part is linear (affine)
    checkSundials(ARKStepSetPreconditioner(ark, viscousSetup, viscousJacobi), "ARKStepSetPreconditioner");
    checkSundials(ARKStepSetOrder(ark, mSettings.order), "ARKStepSetOrder");
    mArk->setFixedSteps(mSettings.predictorSteps);
}

int VolumeAveraged::implicitEulerStep(double t, double dt)
{
    const std::size_t n = mGrid->size();
    const double rho = mFluid.density;
    mSource.resize(n);
    forCells(n, [&](std::size_t c) {
        mSource[c] = pressureWeight(c) * (mFluid.gravity - (1.0 / rho) * mGradP[c]) -
                     (1.0 / (rho * mGrid->openVolume(c))) * mDrag[c];
    });
    const MomentumStep step{*mGrid,
                            mEps,
                            mFlux,
                            mViscousEps,
                            mSettings.implicitDrag ? mDragRate : mNoRate,
                            mSource,
                            mFluid.superficialVelocity(t + dt),
                            dt};
    return mImplicitMomentum.solve(step, mU, mSettings.relativeTolerance);
}

void VolumeAveraged::explicitPart(double t, const double* y, double* dy)
{
    const Grid& g = *mGrid;
    const std::size_t n = g.size();
    const double rho = mFluid.density;
    auto u = [&](std::size_t c) { return Vec3{y[3 * c], y[3 * c + 1], y[3 * c + 2]} * (1.0 / mEps[c]); };
    forCells(n, [&](std::size_t c) {
        Vec3 r =
            pressureWeight(c) * (mFluid.gravity - (1.0 / rho) * mGradP[c]) - (1.0 / (rho * g.openVolume(c))) * mDrag[c];
        // Upwind advection with the last projected face fluxes (volume fluxes of eps u).
        Vec3 adv;
        for (int d = 0; d < 3; ++d) {
            const double out = mFlux[c][std::size_t(d)];
            const auto up = g.neighbors(c)[std::size_t(2 * d + 1)];
            if (up >= 0 || (d == 2 && topLayer(c)))
                adv += out * (out > 0 ? u(c) : (up >= 0 ? u(std::size_t(up)) : u(c)));
            const auto down = g.neighbors(c)[std::size_t(2 * d)];
            if (down >= 0) {
                const double in = mFlux[std::size_t(down)][std::size_t(d)];
                adv -= in * (in > 0 ? u(std::size_t(down)) : u(c));
            } else if (d == 2 && bottom(c)) {
                adv -= mFluid.superficialVelocity(t) * section(c) * area() * inflowVelocity(c, t);
            }
        }
        r -= (1.0 / g.openVolume(c)) * adv;
        for (int d = 0; d < 3; ++d) dy[3 * c + std::size_t(d)] = r[d];
    });
}

void VolumeAveraged::addImplicitDrag(const double* y, double* dy) const
{
    for (std::size_t c = 0; c < mGrid->size(); ++c) {
        if (mDragRate[c] == 0.0) continue;
        const Vec3 change = (1.0 / mEps[c]) * Vec3{y[3 * c], y[3 * c + 1], y[3 * c + 2]} - mVelocityAtStart[c];
        for (int d = 0; d < 3; ++d) dy[3 * c + std::size_t(d)] -= mDragRate[c] * change[d];
    }
}

void VolumeAveraged::addGradDiv(double t, const double* y, double* dy)
{
    const Grid& g = *mGrid;
    const std::size_t n = g.size();
    mResidual.assign(n, 0.0);
    for (std::size_t c = 0; c < n; ++c) {
        double out = 0.0;
        for (int d = 0; d < 3; ++d) {
            const auto up = g.neighbors(c)[std::size_t(2 * d + 1)];
            if (up >= 0) {
                const double flux = g.faceFraction(c, 2 * d + 1) * area() * 0.5 *
                                    (y[3 * c + std::size_t(d)] + y[3 * std::size_t(up) + std::size_t(d)]);
                out += flux;
                mResidual[std::size_t(up)] -= flux / g.openVolume(std::size_t(up));
            } else if (d == 2 && topLayer(c)) {
                out += section(c) * area() * y[3 * c + 2];
            }
        }
        if (bottom(c)) out -= mFluid.superficialVelocity(t) * section(c) * area();
        mResidual[c] += out / g.openVolume(c);
        if (mSettings.voidFractionRate && mEpsOld) mResidual[c] += (mEps[c] - (*mEpsOld)[c]) / mDt;
    }
    // The residual's gradient, zero beyond walls, inlet and outlet.
    const double h = g.cellSize(), gamma = mSettings.gradDiv;
    for (std::size_t c = 0; c < n; ++c)
        for (int d = 0; d < 3; ++d) {
            const auto lo = g.neighbors(c)[std::size_t(2 * d)], hi = g.neighbors(c)[std::size_t(2 * d + 1)];
            double sum = 0.0;
            int count = 0;
            if (lo >= 0) sum += (mResidual[c] - mResidual[std::size_t(lo)]) / h, ++count;
            if (hi >= 0) sum += (mResidual[std::size_t(hi)] - mResidual[c]) / h, ++count;
            if (count) dy[3 * c + std::size_t(d)] += gamma * sum / count;
        }
}

void VolumeAveraged::buildViscous(ViscousStencil& S, bool withEps) const
{
    const Grid& g = *mGrid;
    const std::size_t n = g.size();
    const double h = g.cellSize(), nu = mFluid.viscosity / mFluid.density;
    S.face.assign(n, {});
    S.neighbor.assign(n, {});
    S.diag.assign(n, 0.0);
    S.inlet.assign(n, 0.0);
    forCells(n, [&](std::size_t c) {
        const double volume = g.openVolume(c);
        double total = 0.0;
        for (std::size_t f = 0; f < 6; ++f) {
            const auto nb = g.neighbors(c)[f];
            S.neighbor[c][f] = g.neighborsOrSelf(c)[f];
            if (nb < 0) continue;
            const double e = withEps ? 0.5 * (mEps[c] + mEps[std::size_t(nb)]) : 1.0;
            const double a = faceViscosity(c, std::size_t(nb), nu) * e * g.faceFraction(c, int(f)) * area() / h;
            S.face[c][f] = a / volume;
            total += a;
        }
        const double ec = withEps ? mEps[c] : 1.0;
        if (bottom(c)) {
            const double a = cellViscosity(c, nu) * ec * section(c) * area() / (0.5 * h);
            S.inlet[c] = a / volume;
            total += a;
        }
        if (g.wallArea(c) > 0.0) total += wallConductance(c, nu) * ec * g.wallArea(c);
        S.diag[c] = total / volume;
    });
}

void VolumeAveraged::rebuildViscous()
{
    buildViscous(mViscousEps, true);
    mInverseEps.resize(mEps.size());
    for (std::size_t c = 0; c < mEps.size(); ++c) mInverseEps[c] = 1.0 / mEps[c];
}

void VolumeAveraged::viscousPart(double t, const double* y, double* dy, const ViscousStencil& S)
{
    const std::size_t n = mGrid->size();
    mVelocityScratch.resize(n);
    forCells(n, [&](std::size_t c) {
        mVelocityScratch[c] = mInverseEps[c] * Vec3{y[3 * c], y[3 * c + 1], y[3 * c + 2]};
    });
    const double inflow = mFluid.superficialVelocity(t);
    forCells(n, [&](std::size_t c) {
        Vec3 sum = -S.diag[c] * mVelocityScratch[c];
        sum.z += S.inlet[c] * inflow * mInverseEps[c];
        for (std::size_t f = 0; f < 6; ++f) sum += S.face[c][f] * mVelocityScratch[S.neighbor[c][f]];
        for (int d = 0; d < 3; ++d) dy[3 * c + std::size_t(d)] = sum[d];
    });
}

} // namespace pellet::fluid
