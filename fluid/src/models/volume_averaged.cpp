// The 3D volume-averaged model A (docs/fluid.md, "volume_averaged"). Per cell c of open
// volume V_c, with y = eps u (u interstitial):
//   d(eps u)/dt = -div(eps u u) + div(eps nu grad u) - (eps/rho) grad p + eps g - f/rho
//   d eps/dt + div(eps u) = 0
// Fractional step over one fluid step dt: ARKStep integrates the momentum with p frozen
// (viscous part implicit), then the projection solves
//   sum_f (a_f h eps_f) (phi_n - phi_c) = (rho/dt) [sum_f F*_f + V_c (eps' - eps)/dt]
// by preconditioned conjugate gradients, corrects the face fluxes exactly and the cell velocities with the cell
// gradient, and p += phi. Inlet: uniform superficial velocity; outlet: p = 0; walls: no slip.
// Model B (model_type = "B"): -(1/rho) grad p + g instead of -(eps/rho) grad p + eps g (the
// particles then feel the drag and Archimedes' force only), so the projection's coefficients
// lose their eps: a_f h (phi_n - phi_c), and u -= (dt / (rho eps)) grad phi.
#include "volume_averaged.hpp"

namespace pellet::fluid {

void VolumeAveraged::initialize(const Grid& grid, const FluidProperties& fluid, double t, CellFields& fields)
{
    mGrid = &grid;
    mFluid = fluid;
    const std::size_t n = grid.size();
    mEps.assign(n, 1.0);
    mU.assign(n, Vec3{0.0, 0.0, fluid.superficialVelocity(t)});
    mP.assign(n, 0.0);
    mFlux.assign(n, {0.0, 0.0, 0.0});
    mDrag.assign(n, Vec3{});
    // Hydrostatic start: p = rho g . (x - x_outlet) makes the first step quiet.
    const double top = grid.region().zMax;
    for (std::size_t c = 0; c < n; ++c) mP[c] = fluid.density * fluid.gravity.z * (grid.center(c).z - top);
    setInitialFluxes(t);
    if (mSettings.predictor == VolumeAveragedSettings::Predictor::ImexRk) createImexPredictor(t);
    mPressure = std::make_unique<PressureEquation>(grid, mSettings.multigridPressure
                                                             ? PressureEquation::Preconditioner::Multigrid
                                                             : PressureEquation::Preconditioner::TwoLevel);
    assemblePressure(true);
    if (mSettings.kEpsilon) {
        KEpsilonSettings k;
        k.inletIntensity = mSettings.inletIntensity, k.inletLength = mSettings.inletLength;
        k.initialK = mSettings.initialK, k.initialEpsilon = mSettings.initialEpsilon;
        k.implicitTransport = mSettings.predictor == VolumeAveragedSettings::Predictor::ImplicitEuler;
        mTurbulence = std::make_unique<KEpsilon>(grid, k, hydraulicDiameter(grid.region()));
        mTurbulence->initialize(fluid, t);
    }
    updateFields(fields);
}

PluginState VolumeAveraged::saveState() const
{
    PluginState s;
    auto flat = [](const auto& v) {
        std::vector<double> out;
        for (const auto& x : v)
            for (int d = 0; d < 3; ++d) out.push_back(x[d]);
        return out;
    };
    s["u"] = flat(mU), s["grad_p"] = flat(mGradP), s["flux"] = flat(mFlux), s["p"] = mP;
    s["last_step"] = {mArk ? mArk->lastStep() : 0.0};
    if (mTurbulence) {
        const auto fields = mTurbulence->state();
        for (std::size_t k = 0; k < fields.size(); ++k) s["turbulence_" + std::to_string(k)] = *fields[k];
    }
    return s;
}

void VolumeAveraged::restoreState(const PluginState& s)
{
    const std::size_t n = mU.size();
    auto column = [&](const std::string& name, std::size_t size) -> const std::vector<double>& {
        auto it = s.find(name);
        if (it == s.end() || it->second.size() != size)
            throw std::runtime_error("the checkpoint's volume_averaged state has no valid '" + name + "'");
        return it->second;
    };
    auto unflat = [&](const std::vector<double>& v, auto& out) {
        for (std::size_t c = 0; c < n; ++c)
            for (int d = 0; d < 3; ++d) out[c][d] = v[3 * c + std::size_t(d)];
    };
    unflat(column("u", 3 * n), mU), unflat(column("grad_p", 3 * n), mGradP), unflat(column("flux", 3 * n), mFlux);
    mP = column("p", n);
    if (mArk) mArk->setLastStep(column("last_step", 1)[0]);
    if (mTurbulence) {
        const auto fields = mTurbulence->state();
        for (std::size_t k = 0; k < fields.size(); ++k)
            *fields[k] = column("turbulence_" + std::to_string(k), fields[k]->size());
    }
}

ModelReport VolumeAveraged::advance(const Grid& grid, const FluidProperties& fluid, double t, double dt,
                                    const ExchangeState& ex, CellFields& fields)
{
    ModelReport report;
    if (dt <= 0.0) return report;
    mFluid = fluid;
    const std::size_t n = grid.size();
    const std::vector<double>& epsOld = *ex.previousVoidFraction;
    mEps = *ex.voidFraction;
    mEpsOld = &epsOld;
    mDt = dt;
    for (std::size_t c = 0; c < n; ++c) mDrag[c] = (*ex.dragOnParticles)[c];
    // Implicit drag: its rate per cell, beta_c / (rho V_c) [1/s], about the step's start u^n.
    if (mSettings.implicitDrag) {
        mDragRate.assign(n, 0.0);
        if (ex.dragCoefficient)
            for (std::size_t c = 0; c < n; ++c)
                mDragRate[c] = (*ex.dragCoefficient)[c] / (mFluid.density * grid.openVolume(c));
        mVelocityAtStart = mU;
    }
    mTime = t;
    assemblePressure(); // eps changed
    rebuildViscous();

    auto t0 = Clock::now();
    if (mArk) {
        packState();
        const ImexIntegrator::Counts counts = mArk->advance(t, dt, mY);
        report.predictorSteps = counts.steps;
        report.predictorEvaluations = counts.evaluations;
        report.predictorLinearIterations = counts.linearIterations;
        unpackState();
    } else {
        report.predictorLinearIterations = implicitEulerStep(t, dt);
        report.predictorSteps = 1;
        report.predictorEvaluations = 2 * report.predictorLinearIterations; // products with A
    }
    report.predictorSeconds = since(t0);

    t0 = Clock::now();
    report.iterations = project(t + dt, dt, epsOld);
    report.pressureSeconds = since(t0);
    if (mTurbulence) {
        t0 = Clock::now();
        mTurbulence->advance(fluid, t, dt, mU, mFlux, mEps, epsOld);
        report.turbulenceSeconds = since(t0);
    }
    report.continuityResidual = continuityResidual(t + dt, dt, epsOld);
    report.superficialVelocity = fluid.superficialVelocity(t + dt);
    report.pressureDrop = pressureDrop();
    updateFields(fields);
    return report;
}

std::unique_ptr<FluidModel> makeVolumeAveragedModel(const VolumeAveragedSettings& settings)
{
    return std::make_unique<VolumeAveraged>(settings);
}

} // namespace pellet::fluid
