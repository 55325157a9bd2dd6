#pragma once
// The fluid coupling plugin's class (docs/fluid.md, "One coupled step"), its members defined by
// phase: coupling.cpp the particles' side (set-up, sampling and forces, the step's cadence),
// coupling_step.cpp the fluid step (capture, exchange, map, advance, install), coupling_state.cpp
// what it reports and saves (timings, fields, probes, the restart state).
#include "coupling.hpp"
#include "exchange_layout.hpp"
#include "fluid_step_runner.hpp"
#include "interpolate.hpp"
#include "pellet/engine/world.hpp"
#include "pellet/fluid/drag.hpp"
#include "pellet/fluid/view.hpp"
#include "stopwatch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>

namespace pellet::fluid {

class FluidCoupling final : public Plugin, public FluidView {
public:
    FluidCoupling(CouplingSettings s, FluidProperties fluid, DragLaw law, std::unique_ptr<FluidModel> model)
        : mSettings(std::move(s)), mFluid(fluid), mLaw(std::move(law)), mModel(std::move(model))
    {
        if (mSettings.fluctuation.enabled()) mFluctuation.emplace(mSettings.fluctuation);
    }
    std::string_view name() const override { return "fluid"; }
    const Grid& grid() const override { return *mGrid; }
    // The view and the output show the newest solved fluid step, its void fraction with its
    // fields (with overlap, one interval ahead of what the particles sample).
    const std::vector<double>& voidFraction() const override
    {
        settle();
        return newestVoidFraction();
    }
    const std::vector<Vec3>& velocity() const override
    {
        settle();
        return mFields.velocity;
    }
    const std::vector<Vec3>& pressureGradient() const override
    {
        settle();
        return mFields.pressureGradient;
    }
    FluidTimings timings() const override;
    ForcePhase forcePhase() const override { return ForcePhase::AfterContacts; }
    std::optional<PointFields> pointFields() const override;

    void setup(World& w, bool restarting) override;

    // The state a restart needs to continue bitwise (docs/fluid.md, "Restarts"): the fields the
    // particles sample and the held forces (the implicit drag's columns are the particles'), the fluid step's cadence,
    // the model's fields, an overlapped step's solved results, and the positions of the last
    // map (whose weights spread the next exchange).
    PluginState saveState() const override;

    void loadState(PluginState state) override { mRestored = std::move(state); }

private:
    /// What a fluid step takes from the particles, copied so that the DEM may go on: the
    /// interval and its end, the positions and radii to map, and with an implicit drag that the
    /// model spreads, each particle's K (and K v for CFDEM's exchange).
    struct CapturedParticles {
        double interval = 0.0, time = 0.0;
        std::vector<Vec3> positions;
        std::vector<double> radii, dragCoefficient;
        std::vector<Vec3> slipMomentum;
    };
    /// A fluid step's results as the particles sample them: the void fraction at its end, the
    /// pressure gradient and viscous stress through the deposit's adjoint (per cell, or per layer
    /// for layered models), with overlap the fluid velocity (the next step changes the model's).
    struct SampledStep {
        std::vector<double> voidFraction;
        std::vector<Vec3> pressureGradient, viscousStress, velocity;
        bool viscousStressSampled = false; ///< whether viscousStress is non-zero anywhere
        std::size_t clipped = 0;           ///< cells clipped by the step's map
        ModelReport report;
    };

    /// The Vec3 columns of the state, by name (the same list saves and restores them).
    template <class Self>
    using StateColumn = std::conditional_t<std::is_const_v<Self>, const std::vector<Vec3>, std::vector<Vec3>>;
    template <class Self> static std::vector<std::pair<std::string, StateColumn<Self>*>> vectorState(Self& self)
    {
        return {{"sampled_pressure_gradient", &self.mSampled.pressureGradient},
                {"sampled_viscous_stress", &self.mSampled.viscousStress},
                {"step_sampled_pressure_gradient", &self.mSolved.pressureGradient},
                {"step_sampled_viscous_stress", &self.mSolved.viscousStress},
                {"fluid_velocity", &self.mSampled.velocity},
                {"step_fluid_velocity", &self.mSolved.velocity},
                {"velocity", &self.mFields.velocity},
                {"pressure_gradient", &self.mFields.pressureGradient},
                {"viscous_stress", &self.mFields.viscousStress},
                {"held_force", &self.mHeldForce},
                {"step_positions", &self.mCaptured.positions},
                {"mean_drag", &self.mMeanDrag},
                {"exchanged_drag", &self.mExchangedDrag}};
    }
    /// Puts a saved state back (after setup built the grid); returns the report to publish.
    ModelReport restore(PluginState& s);
    /// The counters and the pending step's report, by name (counts below 2^53: exact as doubles).
    std::vector<std::pair<std::string, double>> scalarState() const;

public:
    void addForces(StepView& w) override
    {
        const std::uint64_t t0 = Profile::now(); // every step: the cheap clock
        if (mSettings.holdBetweenFluidSteps && !mResample && mParticles == w.particles.size())
            addHeldForces(w.particles);
        else
            addFluidForces(w);
        mResample = false;
        mInterpolationTicks += Profile::now() - t0;
        ++mDemSteps;
    }

    void addHeldForces(ParticleStore& P) const
    {
        for (std::size_t i = 0; i < P.size(); ++i) P.force[i] += mHeldForce[P.id[i]];
    }

    /// Samples the fields at each particle and gives it the fluid's forces: its cells
    /// (findStencils), the pressure-gradient and viscous forces, the drag law's K and target.
    void addFluidForces(StepView& w);
    void findStencils(const ParticleStore& P, const std::vector<Vec3>& fluidVelocity);
    void addExplicitForces(ParticleStore& P, double alpha, const std::vector<Vec3>& fluidVelocity);
    void setDrag(StepView& w);

    void afterStep(StepView& w) override;

    /// A failed step's account when the fluid's force on some particle, at its last sampling,
    /// exceeded kFluidDrivenRatio times its weight (docs/reliability.md). In a bed the fluid
    /// carries about each particle's buoyant weight, a few times it in a transient; ten times
    /// is no state of a bed.
    static constexpr double kFluidDrivenRatio = 10.0;
    std::optional<std::string> explainFailure() const override;
    std::vector<std::pair<std::string, std::string>> summary() const override;

    void finish(World& w, RunStatus status) override;

private:
    static double volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

    /// What a fluid step needs from the particles, copied so that the DEM may go on: the drag
    /// the fluid gave each over the interval, their positions and radii.
    void captureFluidStep(StepView& w, double interval);

    /// The fluid step from the captured particles: the drag spread with the weights of the last
    /// map (the cells' sum is the particles' sum, to round-off), the void fraction mapped again,
    /// the model advanced over the interval, the fields prepared for sampling. Touches only the
    /// fluid's own state, never the World.
    void solveFluidStep();

    /// A fluid velocity that crosses ten cells in one fluid step is no longer a flow the models'
    /// explicit parts can carry (their advection is stable below one): the step fails here,
    /// naming the cell, before the particles are dragged through the walls by it.
    void checkCourantNumber() const;

    /// The solved step becomes what the particles sample (rethrows the step's failure).
    void installFluidStep(StepView& w);

    /// The void fraction of the newest solved step: still the step's while it is pending.
    const std::vector<double>& newestVoidFraction() const
    {
        return mStepPending ? mSolved.voidFraction : mSampled.voidFraction;
    }
    /// The newest solved step's report and clipped cells (saved for a restart).
    const SampledStep& newestSolved() const { return mStepPending ? mSolved : mSampled; }

    /// Waits for a fluid step running beside the DEM.
    void settle() const
    {
        if (mRunner) mRunner->wait();
    }

    void reportTimings(Probes& probes) const;

    /// A periodic scene makes the fluid's box periodic along the same axes: the box must be the
    /// periodic box there, and only the plug model (no inlet, outlet or walls to speak of) runs
    /// in it yet.
    void usePeriodicBox(const Periodic& periodic);

    /// The fields whose forces the fluid's equations balance through eps (pressure gradient,
    /// viscous stress) are sampled through the adjoint of the deposit, so that the particles'
    /// share and the fluid's add up (docs/fluid.md, "Coupling").
    void prepareSampling(SampledStep& step);
    /// The sampled fields are per cell, or per layer for a layered model, whose fields are
    /// uniform over each layer: their adjoint is then the 1D filter.
    void adjoint(const std::vector<Vec3>& field, std::vector<Vec3>& sampled);
    /// One vectorisable pass: a sum is finite only if every term is (or it overflowed).
    static bool allFinite(const std::vector<Vec3>& f)
    {
        double sum = 0.0;
        for (const auto& v : f) sum += 0.0 * (v.x + v.y + v.z);
        return std::isfinite(sum);
    }
    static bool hasNonZero(const std::vector<Vec3>& f)
    {
        return std::any_of(f.begin(), f.end(), [](const Vec3& v) { return v.x != 0.0 || v.y != 0.0 || v.z != 0.0; });
    }

    /// A probe the plugin publishes after each fluid step: its name under fluid/, unit, meaning
    /// and value (one table, so that a probe is declared and set in one place).
    struct ProbeRow {
        const char* name;
        const char* unit;
        const char* doc;
        double (*value)(const FluidCoupling&, const ModelReport&);
    };
    static const std::vector<ProbeRow>& probeRows();
    void declareProbes(Probes& probes);
    void publish(Probes& probes, const ModelReport& r) const;
    std::vector<Probes::Handle> mProbes;         ///< one per probeRows() row
    std::array<Probes::Handle, 8> mPhaseSeconds; ///< in the order of kPhases (coupling_state.cpp)

    CouplingSettings mSettings;
    FluidProperties mFluid;
    DragLaw mLaw;
    double mFluidStepSeconds = 0.0; ///< the coupling interval in seconds, for summary()
    std::unique_ptr<FluidModel> mModel;
    std::optional<Grid> mGrid;
    std::optional<VoidFraction> mVoids;
    CellFields mFields;
    std::vector<double> mEpsPrevious, mCellVolumes, mCellK;
    std::vector<Vec3> mCellCenters;
    std::vector<double> mEpsP, mRe, mD, mFhat;
    std::vector<Vec3> mSlipTarget, mMeanDrag, mExchangedDrag;
    std::vector<Vec3> mCellSlipMomentum; ///< K v per cell (implicit_slip)
    std::vector<Stencil> mStencils;      ///< addFluidForces' scratch
    // The fluid step's two sides (docs/fluid.md, "Overlapped fluid steps"): the particles write
    // mCaptured and read mSampled; the fluid step reads mCaptured and writes mSolved; the two
    // meet only in captureFluidStep and installFluidStep, both on the particles' side with no
    // step running (the worker waited for), where mSolved and mSampled are swapped.
    CapturedParticles mCaptured;
    SampledStep mSampled, mSolved;
    bool mStepPending = false;            ///< mSolved holds a step not yet installed
    std::optional<PluginState> mRestored; ///< a restart's state, until setup() puts it back
    std::uint64_t mLastFluidStep = 0, mFluidSteps = 0, mClipEvents = 0;
    std::uint64_t mDemSteps = 0, mInterpolationTicks = 0;
    std::size_t mParticles = 0;
    bool mResample = true;
    std::vector<Vec3> mHeldForce;     ///< explicit fluid force by particle id (held between fluid steps)
    std::vector<Vec3> mExplicitForce; ///< this sampling's pressure-gradient and viscous force by index
    /// The largest fluid force relative to a particle's weight at the last sampling.
    struct StrongestFluidForce {
        double ratio2 = 0.0; ///< (|force| / weight)^2: no square root per particle and step
        ParticleId id = 0;
        Vec3 position, explicitForce, drag;
        double voidFraction = 1.0;
    };
    StrongestFluidForce mStrongest;
    /// g2: |g|^2, once per sampling.
    void noteStrongest(const ParticleStore& P, std::size_t i, const Vec3& drag, double g2);
    std::optional<DragFluctuation> mFluctuation;
    struct {
        double model = 0, exchange = 0, predictor = 0, pressure = 0, turbulence = 0;
        std::uint64_t predictorEvaluations = 0, pressureIterations = 0;
    } mCosts;                                       ///< wall seconds of the phases and their work counts
    mutable std::optional<FluidStepRunner> mRunner; ///< last: its step ends before the state it uses goes
};

} // namespace pellet::fluid
