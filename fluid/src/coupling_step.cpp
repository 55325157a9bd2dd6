// The fluid step of the coupling (docs/fluid.md, "One coupled step"): the particles captured, their
// drag spread to the cells, the void fraction mapped again, the model advanced, the fields
// prepared for sampling and installed.
#include "fluid_coupling.hpp"

#include <iostream>
#include <sstream>

namespace pellet::fluid {

void FluidCoupling::captureFluidStep(StepView& w, double interval)
{
    auto& P = w.particles;
    CapturedParticles& c = mCaptured;
    c.interval = interval;
    c.time = w.time;
    mMeanDrag.assign(P.size(), Vec3{});
    if (P.hasImplicitForce())
        for (std::size_t i = 0; i < P.size(); ++i) {
            mMeanDrag[i] = (1.0 / interval) * P.implicitForce.takeImpulse(i);
        }
    const bool spreadK = P.hasImplicitForce() && mModel->usesDragCoefficient(); // 3D models only
    if (spreadK)
        c.dragCoefficient = P.implicitForce.coefficients();
    else
        c.dragCoefficient.clear();
    c.slipMomentum.clear();
    if (spreadK && mSettings.implicitSlipExchange)
        for (std::size_t i = 0; i < P.size(); ++i)
            c.slipMomentum.push_back(P.implicitForce.coefficient(i) * P.velocity[i]);
    c.positions = P.position;
    c.radii = P.radius;
}

void FluidCoupling::solveFluidStep()
{
    auto t0 = Clock::now();
    const double filterBefore = mVoids->filterSeconds();
    ExchangeState exchange;
    mModel->exchangeLayout().spreadDrag(*mVoids, mMeanDrag, mExchangedDrag, exchange);
    if (!mCaptured.dragCoefficient.empty()) { // a 3D model's implicit drag
        mVoids->spread(std::span<const double>(mCaptured.dragCoefficient), mCellK);
        exchange.dragCoefficient = &mCellK;
    }
    if (!mCaptured.slipMomentum.empty()) {
        // CFDEM's exchange: the fluid's drag -K_c (u - Us_c) with K_c Us_c = sum w K v; at
        // the step's start K_c u^n - sum w K v, the model's implicit drag the rest.
        mVoids->spread(std::span<const Vec3>(mCaptured.slipMomentum), mCellSlipMomentum);
        for (std::size_t c = 0; c < mExchangedDrag.size(); ++c)
            mExchangedDrag[c] = mCellK[c] * mFields.velocity[c] - mCellSlipMomentum[c];
    }
    mCosts.exchange += since(t0) - (mVoids->filterSeconds() - filterBefore);

    SampledStep& out = mSolved;
    mVoids->map(mCaptured.positions, mCaptured.radii); // timed inside: deposit and filter
    out.voidFraction = mVoids->voidFraction();         // the step's start is the installed one
    out.clipped = mVoids->clippedCells();

    t0 = Clock::now();
    exchange.voidFraction = &out.voidFraction;
    exchange.previousVoidFraction = &mSampled.voidFraction;
    const double interval = mCaptured.interval;
    out.report = mModel->advance(*mGrid, mFluid, mCaptured.time - interval, interval, exchange, mFields);
    mCosts.model += since(t0);
    mCosts.predictor += out.report.predictorSeconds;
    mCosts.pressure += out.report.pressureSeconds;
    mCosts.turbulence += out.report.turbulenceSeconds;
    mCosts.predictorEvaluations += std::uint64_t(out.report.predictorEvaluations);
    mCosts.pressureIterations += std::uint64_t(std::max(0, out.report.iterations));
    if (!allFinite(mFields.velocity) || !allFinite(mFields.pressureGradient))
        for (std::size_t c = 0; c < mGrid->size(); ++c)
            if (!isFinite(mFields.velocity[c]) || !isFinite(mFields.pressureGradient[c]))
                throw StepFailure("the " + mModel->name() + " fluid model produced a non-finite field in cell " +
                                  std::to_string(c) + " at z = " + std::to_string(mGrid->center(c).z) + " m");
    checkCourantNumber();
    prepareSampling(out);
    if (mSettings.overlap) out.velocity = mFields.velocity;
}

void FluidCoupling::checkCourantNumber() const
{
    const double h = mGrid->cellSize();
    std::size_t worst = 0;
    double fastest = 0.0;
    for (std::size_t c = 0; c < mFields.velocity.size(); ++c) {
        const double u = norm(mFields.velocity[c]);
        if (u > fastest) fastest = u, worst = c;
    }
    const double courant = fastest * mCaptured.interval / h;
    if (courant <= 10.0) return;
    const Vec3 x = mGrid->center(worst);
    std::ostringstream m;
    m << "the " << mModel->name() << " fluid model's velocity field ran away: |u| = " << fastest << " m/s in cell "
      << worst << " at (" << x.x << ", " << x.y << ", " << x.z << ") m (open fraction "
      << mGrid->openVolume(worst) / mGrid->cellVolume() << ", void fraction " << mSolved.voidFraction[worst] << "), "
      << courant << " cells per fluid step; a fluid step shorter (coupling_interval), "
      << "implicit_drag = true or a smoother void fraction (void_fraction = \"diffusion\") may hold it";
    throw StepFailure(m.str());
}

void FluidCoupling::installFluidStep(StepView& w)
{
    settle();
    mStepPending = false;
    std::swap(mSampled, mSolved);
    mEpsPrevious.swap(mSolved.voidFraction); // the one installed until now; mSolved's is scratch
    if (mSampled.clipped > 0) {
        ++mClipEvents;
        if (mClipEvents == 1 || mClipEvents % 1000 == 0)
            std::cerr << "warning: [fluid] t = " << w.time << " s: " << mSampled.clipped
                      << " cells below min_void_fraction = " << mSettings.voids.minVoidFraction << " were clipped ("
                      << mClipEvents << " fluid steps so far)\n";
    }
    mResample = true;
    ++mFluidSteps;
    publish(w.probes, mSampled.report);
}

void FluidCoupling::prepareSampling(SampledStep& step)
{
    auto t0 = Clock::now();
    const double filterBefore = mVoids->filterSeconds();
    adjoint(mFields.pressureGradient, step.pressureGradient);
    step.viscousStressSampled = mSettings.forces.viscousStress && hasNonZero(mFields.viscousStress);
    if (step.viscousStressSampled)
        adjoint(mFields.viscousStress, step.viscousStress);
    else
        step.viscousStress.assign(mModel->exchangeLayout().sampledSize(*mGrid), Vec3{});
    mCosts.exchange += since(t0) - (mVoids->filterSeconds() - filterBefore);
}

void FluidCoupling::adjoint(const std::vector<Vec3>& field, std::vector<Vec3>& sampled)
{
    mModel->exchangeLayout().prepareSampling(*mVoids, *mGrid, field, sampled);
}

} // namespace pellet::fluid
