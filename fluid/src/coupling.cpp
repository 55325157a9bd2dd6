// The fluid coupling plugin (docs/fluid.md). Every DEM step it gives each particle the
// fluid's forces: drag (semi-implicit, through the store's implicit force), pressure gradient
// and viscous stress, and the added mass through an effective mass. Every k steps it hands
// the particles' drag impulses to the fluid through the void-fraction weights, maps the void
// fraction again and advances the fluid model; with `overlap`, that fluid step runs beside the
// DEM while it advances the next interval (docs/fluid.md, "Overlapped fluid steps").
#include "fluid_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include <tbb/global_control.h>

namespace pellet::fluid {

double FluidProperties::superficialVelocity(double t) const
{
    if (t <= startTime) return 0.0;
    if (rampTime <= 0.0 || t >= startTime + rampTime) return inletVelocity;
    return inletVelocity * (t - startTime) / rampTime;
}

void FluidCoupling::setup(World& w, bool restarting)
{
    auto& P = w.particles;
    const double dmax = 2.0 * *std::max_element(P.radius.begin(), P.radius.end());
    if (!mSettings.filterLengthGiven) mSettings.voids.filterLength = dmax;
    mFluidStepSeconds = mSettings.interval * w.settings.dt;
    if (mSettings.voids.scheme == VoidScheme::Centre && dmax > mSettings.cellSize)
        std::cerr << "warning: [fluid] void_fraction = \"centre\" with particles (d = " << dmax
                  << " m) larger than the cells (" << mSettings.cellSize
                  << " m): the void fraction will clip and the bed may freeze; use \"diffusion\"\n";
    const double dmin = P.size() ? 2.0 * *std::min_element(P.radius.begin(), P.radius.end()) : 0.0;
    if (mSettings.voids.scheme == VoidScheme::CfdemBigParticle && dmin > 0.0 && mSettings.cellSize > 0.5 * dmin)
        throw SetupError("[fluid] cell_size: void_fraction = \"cfdem_big_particle\" needs cells of at most d/2 "
                         "(CFDEM's documentation asks for about 8 per diameter); cell_size = " +
                         std::to_string(mSettings.cellSize) + " m, smallest d = " + std::to_string(dmin) + " m");
    const bool cfdemScheme =
        mSettings.voids.scheme == VoidScheme::CfdemBigParticle || mSettings.voids.scheme == VoidScheme::CfdemDivided;
    if (cfdemScheme && w.settings.periodic.any())
        throw SetupError("[fluid] void_fraction: the CFDEM schemes do not wrap a periodic box");
    if (mFluid.formulation == FluidProperties::Formulation::B && !mModel->solvesModelB())
        throw SetupError("[fluid] model_type: \"B\" is in the plug and volume_averaged models only (model = \"" +
                         mModel->name() + "\" solves model A)");
    if (mSettings.implicitSlipExchange && !mModel->usesDragCoefficient())
        throw SetupError("[fluid] exchange: \"implicit_slip\" needs model = \"volume_averaged\" with "
                         "implicit_drag = true (the fluid's drag is then all implicit)");
    if (mSettings.implicitSlipExchange && mFluctuation)
        throw SetupError("[fluid] drag_fluctuation: needs exchange = \"particle_drag\" (with \"implicit_slip\" "
                         "the fluid would not take the fluctuation's reaction)");
    usePeriodicBox(w.settings.periodic);
    if (!restarting) warnIfRegionMissesThePipe(mSettings.region, w);
    mGrid.emplace(mSettings.region, mSettings.cellSize);
    mCellCenters.resize(mGrid->size());
    mCellVolumes.resize(mGrid->size());
    for (std::size_t c = 0; c < mGrid->size(); ++c)
        mCellCenters[c] = mGrid->center(c), mCellVolumes[c] = mGrid->openVolume(c);
    mVoids.emplace(*mGrid, mSettings.voids);
    if (mSettings.forces.drag) P.enableImplicitForce();
    if (mSettings.forces.addedMass)
        P.addTranslationalInertia(
            [&](double r) { return mSettings.addedMassCoefficient * mFluid.density * volume(r); });
    mVoids->map(P.position, P.radius);
    mEpsPrevious = mSampled.voidFraction = mVoids->voidFraction();
    mModel->initialize(*mGrid, mFluid, w.time, mFields);
    prepareSampling(mSampled);
    if (mSettings.overlap) mSampled.velocity = mFields.velocity;
    mLastFluidStep = w.step;
    ModelReport report{0.0, mFluid.superficialVelocity(w.time), 0};
    if (restarting && mRestored) {
        PluginState saved = std::move(*mRestored);
        mRestored.reset();
        report = restore(saved);
    }
    // On one core the overlapped step runs in turn: the same results, no thread.
    if (mSettings.overlap && tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism) > 1)
        mRunner.emplace();
    declareProbes(w.probes);
    publish(w.probes, report);
}

void FluidCoupling::addFluidForces(StepView& w)
{
    auto& P = w.particles;
    mParticles = P.size();
    const std::size_t n = P.size();
    if (mSettings.holdBetweenFluidSteps) {
        const ParticleId top = n ? *std::max_element(P.id.begin(), P.id.end()) : 0;
        mHeldForce.assign(std::size_t(top) + 1, Vec3{});
    }
    mEpsP.resize(n), mRe.resize(n), mD.resize(n), mFhat.resize(n);
    mSlipTarget.resize(n);
    mExplicitForce.assign(n, Vec3{});
    mStrongest = {};
    const std::vector<Vec3>& fluidVelocity = mSettings.overlap ? mSampled.velocity : mFields.velocity;
    findStencils(P, fluidVelocity);
    // Held forces come from the newest void fraction; sampled ones interpolate in time.
    const double alpha =
        mSettings.holdBetweenFluidSteps ? 1.0 : std::min(1.0, double(w.step - mLastFluidStep) / mSettings.interval);
    addExplicitForces(P, alpha, fluidVelocity);
    if (mSettings.forces.drag)
        setDrag(w);
    else
        for (std::size_t i = 0; i < n; ++i) noteStrongest(P, i, Vec3{}, dot(mFluid.gravity, mFluid.gravity));
}

void FluidCoupling::findStencils(const ParticleStore& P, const std::vector<Vec3>& fluidVelocity)
{
    // The fields were written by the fluid's step, on the other core: every line read is a
    // miss. The stencils first, each cell's lines requested as it is found, so that the misses
    // overlap instead of stalling the sampling one after another.
    mStencils.resize(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) {
        mStencils[i] =
            mSettings.centreCellSampling ? centreCell(*mGrid, P.position[i]) : trilinear(*mGrid, P.position[i]);
        const Stencil& s = mStencils[i];
        for (int k = 0; k < s.count; ++k) {
            const auto c = std::size_t(s.cell[std::size_t(k)]);
            __builtin_prefetch(&mSampled.voidFraction[c]);
            __builtin_prefetch(&fluidVelocity[c]);
        }
    }
}

void FluidCoupling::addExplicitForces(ParticleStore& P, double alpha, const std::vector<Vec3>& fluidVelocity)
{
    const bool modelB = mFluid.formulation == FluidProperties::Formulation::B;
    const bool archimedes = modelB && !mSettings.bfull; // else the sampled pressure gradient carries buoyancy
    const ExchangeLayout& layout = mModel->exchangeLayout();
    auto sampleSampled = [&](const Stencil& s, const std::vector<Vec3>& f) { return layout.sample(s, f, *mGrid); };
    for (std::size_t i = 0; i < P.size(); ++i) {
        const Stencil& s = mStencils[i];
        mD[i] = 2.0 * P.radius[i];
        if (s.count == 0) { // outside the fluid region: no fluid force
            mEpsP[i] = 1.0, mRe[i] = 1e-12, mSlipTarget[i] = P.velocity[i];
            continue;
        }
        // Each field sampled is a cache miss per corner here (the fluid's step wrote it): only
        // what is not known to be zero or weighted out is read.
        const double epsNow = sample(s, mSampled.voidFraction);
        const double eps = alpha == 1.0 ? epsNow : (1.0 - alpha) * sample(s, mEpsPrevious) + alpha * epsNow;
        const Vec3 u = sample(s, fluidVelocity);
        mEpsP[i] = eps;
        mRe[i] = std::max(1e-12, mFluid.density * mD[i] * eps * norm(u - P.velocity[i]) / mFluid.viscosity);
        mSlipTarget[i] = u;
        const double v = volume(P.radius[i]);
        Vec3 f;
        if (archimedes) {
            if (mSettings.forces.pressureGradient) f -= v * mFluid.density * mFluid.gravity; // Archimedes
        } else {
            if (mSettings.forces.pressureGradient) f -= v * sampleSampled(s, mSampled.pressureGradient);
            if (mSettings.forces.viscousStress && mSampled.viscousStressSampled)
                f += v * sampleSampled(s, mSampled.viscousStress);
        }
        P.force[i] += f;
        mExplicitForce[i] = f;
        if (mSettings.holdBetweenFluidSteps) mHeldForce[P.id[i]] = f;
    }
}

void FluidCoupling::setDrag(StepView& w)
{
    auto& P = w.particles;
    const std::size_t n = P.size();
    const bool modelB = mFluid.formulation == FluidProperties::Formulation::B;
    const double g2 = dot(mFluid.gravity, mFluid.gravity);
    const pellet_drag_batch batch{
        n, mEpsP.data(), mRe.data(), mD.data(), mFluid.density, mFluid.viscosity, mFhat.data(), nullptr};
    mLaw.evaluate(&batch);
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(mFhat[i]) || mFhat[i] < 0.0)
            throw StepFailure("drag law '" + mLaw.name + "' returned " + std::to_string(mFhat[i]) +
                              " at eps = " + std::to_string(mEpsP[i]) + ", Re = " + std::to_string(mRe[i]));
        // F_d = 3 pi mu d eps Fhat (u - v) in model A, divided by eps in model B.
        const double K = 3.0 * std::numbers::pi * mFluid.viscosity * mD[i] * (modelB ? 1.0 : mEpsP[i]) * mFhat[i];
        const Vec3 target =
            mFluctuation ? mFluctuation->target(P.id[i], w.step, w.settings.dt, mD[i], mSlipTarget[i], P.velocity[i])
                         : mSlipTarget[i];
        P.implicitForce.set(i, K, target);
        noteStrongest(P, i, K * (target - P.velocity[i]), g2);
    }
}

void FluidCoupling::noteStrongest(const ParticleStore& P, std::size_t i, const Vec3& drag, double g2)
{
    const double weight2 = P.mass[i] * P.mass[i] * g2;
    if (!(weight2 > 0.0)) return; // no gravity: no scale to judge a force by
    const Vec3 f = mExplicitForce[i] + drag;
    const double ratio2 = dot(f, f) / weight2;
    if (ratio2 <= mStrongest.ratio2) return;
    mStrongest = {ratio2, P.id[i], P.position[i], mExplicitForce[i], drag, mEpsP[i]};
}

std::vector<std::pair<std::string, std::string>> FluidCoupling::summary() const
{
    std::ostringstream cells, drag, step;
    cells << std::setprecision(4) << mModel->name() << " on " << (mGrid ? mGrid->size() : 0) << " cells of "
          << mSettings.cellSize << " m, void fraction \"" << voidSchemeName(mSettings.voids.scheme) << "\"";
    if (mSettings.voids.scheme == VoidScheme::Diffusion) cells << " over b = " << mSettings.voids.filterLength << " m";
    drag << mLaw.name;
    for (std::size_t k = 0; k < mLaw.constants.size(); ++k)
        drag << (k ? ", " : " (") << (mLaw.library ? std::string(mLaw.constants[k].name) : mLaw.key(mLaw.constants[k]))
             << " = " << mLaw.values[k] << (k + 1 == mLaw.constants.size() ? ")" : "");
    if (mSettings.fluctuation.enabled()) drag << ", fluctuation sigma = " << mSettings.fluctuation.relativeStd;
    step << std::setprecision(4) << mFluidStepSeconds << " s (every " << mSettings.interval << " DEM steps)"
         << (mSettings.overlap ? ", overlapped" : "");
    return {{"fluid", cells.str()}, {"drag", drag.str()}, {"fluid step", step.str()}};
}

std::optional<std::string> FluidCoupling::explainFailure() const
{
    if (mStrongest.ratio2 < kFluidDrivenRatio * kFluidDrivenRatio) return std::nullopt;
    const StrongestFluidForce& s = mStrongest;
    std::ostringstream m;
    m << std::setprecision(4) << "the fluid drove it: at its last sampling the fluid pushed particle id " << s.id
      << " at (" << s.position.x << ", " << s.position.y << ", " << s.position.z << ") m (cell "
      << mGrid->cellAt(s.position) << ") with " << std::sqrt(s.ratio2) << " times its weight (drag " << norm(s.drag)
      << " N, pressure gradient and viscous stress " << norm(s.explicitForce) << " N; void fraction there "
      << s.voidFraction << ") - a fluid field, not the DEM's time step: a void fraction that jumps between cells "
      << "and fluid steps (void_fraction = \"cfdem_big_particle\" on short fluid steps; docs/study.md, \"The CFDEM "
      << "mode's fluid step\") or a fluid step too long for the drag (implicit_drag = true)";
    return m.str();
}

void FluidCoupling::afterStep(StepView& w)
{
    if (w.step - mLastFluidStep < std::uint64_t(mSettings.interval)) return;
    const double interval = double(w.step - mLastFluidStep) * w.settings.dt;
    mLastFluidStep = w.step;
    if (mStepPending) installFluidStep(w); // overlap: the step solved over the last interval
    captureFluidStep(w, interval);
    if (mRunner)
        mRunner->start([this] { solveFluidStep(); });
    else
        solveFluidStep();
    mStepPending = true;
    if (!mSettings.overlap) installFluidStep(w);
}

void FluidCoupling::finish(World& w, RunStatus status)
{
    settle();
    StepView view = w.stepView();
    if (mStepPending && status == RunStatus::Completed) installFluidStep(view);
    reportTimings(w.probes);
}

std::unique_ptr<Plugin> makeFluidCoupling(CouplingSettings settings, FluidProperties fluid, DragLaw law,
                                          std::unique_ptr<FluidModel> model)
{
    return std::make_unique<FluidCoupling>(std::move(settings), fluid, std::move(law), std::move(model));
}

} // namespace pellet::fluid
