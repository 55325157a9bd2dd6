// What the coupling reports and saves: its timings, its cells' fields for the output, the probes
// and the state a restart needs (docs/fluid.md, "Restarts").
#include "fluid_coupling.hpp"
#include "state_columns.hpp"

namespace pellet::fluid {

PluginState FluidCoupling::saveState() const
{
    settle();
    PluginState s;
    for (const auto& [name, value] : scalarState()) s[name] = {value};
    s["eps_previous"] = mEpsPrevious, s["eps_current"] = mSampled.voidFraction;
    s["step_eps_current"] = mSolved.voidFraction;
    s["step_radii"] = mCaptured.radii;
    s["turbulent_kinetic_energy"] = mFields.turbulentKineticEnergy;
    s["dissipation_rate"] = mFields.dissipationRate;
    for (const auto& [name, v] : vectorState(*this)) s[name] = flatten(*v);
    for (auto& [name, v] : mModel->saveState()) s["model." + name] = std::move(v);
    for (auto& [name, v] : mVoids->warmStarts()) s["voids." + name] = std::move(v);
    if (mFluctuation) mFluctuation->save(s);
    return s;
}

std::vector<std::pair<std::string, double>> FluidCoupling::scalarState() const
{
    return {{"last_fluid_step", double(mLastFluidStep)},
            {"fluid_steps", double(mFluidSteps)},
            {"clip_events", double(mClipEvents)},
            {"dem_steps", double(mDemSteps)},
            {"particles", double(mParticles)},
            {"resample", double(mResample)},
            {"step_pending", double(mStepPending)},
            {"step_clipped", double(newestSolved().clipped)},
            {"viscous_stress_sampled", double(mSampled.viscousStressSampled)},
            {"step_viscous_stress_sampled", double(mSolved.viscousStressSampled)},
            {"step_interval", mCaptured.interval},
            {"step_time", mCaptured.time},
            {"step_report.pressure_drop", newestSolved().report.pressureDrop},
            {"step_report.superficial_velocity", newestSolved().report.superficialVelocity},
            {"step_report.iterations", double(newestSolved().report.iterations)},
            {"step_report.continuity_residual", newestSolved().report.continuityResidual}};
}

ModelReport FluidCoupling::restore(PluginState& s)
{
    auto column = [&](const char* name, std::size_t size) -> std::vector<double>& {
        auto it = s.find(name);
        if (it == s.end() || (size != 0 && it->second.size() != size))
            throw SetupError(std::string("[fluid]: the checkpoint's fluid state has no valid '") + name +
                             "' (written by another scene?)");
        return it->second;
    };
    auto scalar = [&](const char* name) { return column(name, 1)[0]; };
    mLastFluidStep = std::uint64_t(scalar("last_fluid_step")), mFluidSteps = std::uint64_t(scalar("fluid_steps"));
    mClipEvents = std::uint64_t(scalar("clip_events")), mDemSteps = std::uint64_t(scalar("dem_steps"));
    mParticles = std::size_t(scalar("particles")), mResample = scalar("resample") != 0.0;
    mStepPending = scalar("step_pending") != 0.0;
    SampledStep& newest = mStepPending ? mSolved : mSampled;
    newest.clipped = std::size_t(scalar("step_clipped"));
    mSampled.viscousStressSampled = scalar("viscous_stress_sampled") != 0.0;
    mSolved.viscousStressSampled = scalar("step_viscous_stress_sampled") != 0.0;
    mCaptured.interval = scalar("step_interval"), mCaptured.time = scalar("step_time");
    newest.report = ModelReport{scalar("step_report.pressure_drop"), scalar("step_report.superficial_velocity"),
                                int(scalar("step_report.iterations"))};
    newest.report.continuityResidual = scalar("step_report.continuity_residual");
    const std::size_t cells = mGrid->size();
    mEpsPrevious = column("eps_previous", cells), mSampled.voidFraction = column("eps_current", cells);
    mSolved.voidFraction = column("step_eps_current", 0);
    mCaptured.radii = column("step_radii", 0);
    mFields.turbulentKineticEnergy = column("turbulent_kinetic_energy", 0);
    mFields.dissipationRate = column("dissipation_rate", 0);
    for (const auto& [name, v] : vectorState(*this)) *v = unflatten(column(name.c_str(), 0));
    PluginState model;
    for (auto& [name, v] : s)
        if (name.rfind("model.", 0) == 0) model[name.substr(6)] = v;
    try {
        mModel->restoreState(model);
    } catch (const std::runtime_error& e) {
        throw SetupError(std::string("[fluid]: ") + e.what());
    }
    // The weights of the last map, for the next exchange.
    if (!mCaptured.positions.empty()) mVoids->map(mCaptured.positions, mCaptured.radii);
    // That map's filter started cold: the solves after it start where the run's did.
    std::vector<std::pair<std::string, std::vector<double>>> warm;
    for (auto& [name, v] : s)
        if (name.rfind("voids.", 0) == 0) warm.emplace_back(name.substr(6), std::move(v));
    mVoids->restoreWarmStarts(warm);
    if (mFluctuation) mFluctuation->restore(s);
    return newest.report;
}

FluidTimings FluidCoupling::timings() const
{
    settle();
    FluidTimings t;
    t.deposit = mVoids->depositSeconds();
    t.filter = mVoids->filterSeconds();
    t.exchange = mCosts.exchange; // spreading and sampling, their filters apart
    t.model = mCosts.model;
    t.predictor = mCosts.predictor;
    t.pressure = mCosts.pressure;
    t.turbulence = mCosts.turbulence;
    t.interpolation = double(mInterpolationTicks) * Profile::secondsPerTick();
    t.predictorEvaluations = mCosts.predictorEvaluations;
    t.pressureIterations = mCosts.pressureIterations;
    t.fluidSteps = mFluidSteps;
    t.demSteps = mDemSteps;
    t.cells = mGrid->size();
    t.particles = mParticles;
    return t;
}

std::optional<PointFields> FluidCoupling::pointFields() const
{
    settle();
    PointFields f;
    f.points = &mCellCenters;
    f.pointVolume = &mCellVolumes;
    f.scalars = {{"void_fraction", &newestVoidFraction()}};
    if (!mFields.turbulentKineticEnergy.empty())
        f.scalars.insert(f.scalars.end(), {{"turbulent_kinetic_energy", &mFields.turbulentKineticEnergy},
                                           {"dissipation_rate", &mFields.dissipationRate}});
    f.vectors = {{"velocity", &mFields.velocity},
                 {"pressure_gradient", &mFields.pressureGradient},
                 {"viscous_stress", &mFields.viscousStress}};
    return f;
}

namespace {

constexpr const char* kPhases[] = {"deposit",   "filter",   "exchange",   "model",
                                   "predictor", "pressure", "turbulence", "interpolation"};

double zSum(const std::vector<Vec3>& forces)
{
    double sum = 0.0;
    for (const auto& f : forces) sum += f.z;
    return sum;
}

} // namespace

const std::vector<FluidCoupling::ProbeRow>& FluidCoupling::probeRows()
{
    using C = const FluidCoupling&;
    using R = const ModelReport&;
    static const std::vector<ProbeRow> rows{
        {"pressure_drop", "Pa", "inlet to outlet, without the hydrostatic part", [](C, R r) { return r.pressureDrop; }},
        {"superficial_velocity", "m/s", "the inlet's, with its ramp", [](C, R r) { return r.superficialVelocity; }},
        {"min_void_fraction", "-", "the smallest cell void fraction of the last map, before clipping",
         [](C c, R) { return c.mVoids->minimum(); }},
        {"clipped_cells", "-", "cells clipped at min_void_fraction at the last fluid step",
         [](C c, R) { return double(c.mVoids->clippedCells()); }},
        {"dropped_volume", "m^3", "particle volume the clipping took out at the last map",
         [](C c, R) { return c.mVoids->droppedVolume(); }},
        {"drag_on_particles_z", "N", "the particles' mean drag over the interval, summed, z",
         [](C c, R) { return zSum(c.mMeanDrag); }},
        {"drag_from_cells_z", "N", "the drag the cells took, summed, z (equal to drag_on_particles_z)",
         [](C c, R) { return zSum(c.mExchangedDrag); }},
        {"cells", "-", "active fluid cells", [](C c, R) { return double(c.mGrid->size()); }},
        {"continuity_residual", "-", "the largest cell's net outflow after projection, over the inflow",
         [](C, R r) { return r.continuityResidual; }},
        {"pressure_iterations", "-", "the last pressure solve's iterations",
         [](C, R r) { return double(r.iterations); }},
        {"predictor_steps", "-", "the momentum predictor's sub-steps in the last fluid step",
         [](C, R r) { return double(r.predictorSteps); }},
        {"predictor_evaluations", "-", "its right-hand-side evaluations",
         [](C, R r) { return double(r.predictorEvaluations); }},
        {"predictor_linear_iterations", "-", "its implicit solves' iterations",
         [](C, R r) { return double(r.predictorLinearIterations); }},
        {"seconds_predictor_step", "s", "wall time of the last predictor", [](C, R r) { return r.predictorSeconds; }},
        {"seconds_pressure_step", "s", "wall time of the last pressure solve",
         [](C, R r) { return r.pressureSeconds; }},
    };
    return rows;
}

void FluidCoupling::declareProbes(Probes& p)
{
    static_assert(std::size(kPhases) == std::tuple_size_v<decltype(mPhaseSeconds)>);
    mProbes.clear();
    for (const ProbeRow& row : probeRows())
        mProbes.push_back(p.declare({std::string("fluid/") + row.name, row.unit, row.doc}));
    for (std::size_t k = 0; k < mPhaseSeconds.size(); ++k)
        mPhaseSeconds[k] = p.declare({std::string("fluid/seconds_") + kPhases[k], "s",
                                      std::string("wall time of the phase ") + kPhases[k] + " since the start"});
}

void FluidCoupling::reportTimings(Probes& probes) const
{
    if (mFluidSteps == 0) return;
    const FluidTimings t = timings();
    const double seconds[] = {t.deposit,   t.filter,   t.exchange,   t.model,
                              t.predictor, t.pressure, t.turbulence, t.interpolation};
    static_assert(std::size(seconds) == std::size(kPhases));
    for (std::size_t k = 0; k < std::size(seconds); ++k) probes.set(mPhaseSeconds[k], seconds[k]);
}

void FluidCoupling::publish(Probes& p, const ModelReport& r) const
{
    const auto& rows = probeRows();
    for (std::size_t k = 0; k < rows.size(); ++k) p.set(mProbes[k], rows[k].value(*this, r));
}

void FluidCoupling::usePeriodicBox(const Periodic& periodic)
{
    if (!periodic.any()) return;
    Region& r = mSettings.region;
    if (mModel->name() != "plug")
        throw SetupError("[fluid]: the " + mModel->name() + " model does not support [periodic] yet (plug does)");
    if (r.shape != Region::Shape::Box) throw SetupError("[fluid]: with [periodic], the region must be a box");
    for (int k = 0; k < 3; ++k) {
        if (!periodic.axis[std::size_t(k)]) continue;
        const double lo = k == 2 ? r.zMin : r.boxMin[k], hi = k == 2 ? r.zMax : r.boxMax[k];
        if (std::abs(lo - periodic.low[k]) > 1e-12 || std::abs(hi - periodic.high[k]) > 1e-12)
            throw SetupError(std::string("[fluid]: box_min/box_max must match the [periodic] box along ") +
                             char('x' + k));
        r.periodic[std::size_t(k)] = true;
    }
}

} // namespace pellet::fluid
