#pragma once
/// @file plugin.hpp
/// The plugin interface. A plugin is a small object with a name that uses some hooks of the
/// step: it may add per-particle forces every step (in a fixed phase), and act after each
/// step, for example an output every so many steps or a fluid solve every k steps. The engine
/// calls only the plugins the scene created, in the order the scene created them.

#include "pellet/engine/vec3.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pellet {

class World;
struct ParticleStore;
class Probes;
struct EngineSettings;

/// What a plugin's per-step hooks may touch: the particles (their forces, and the columns the
/// plugin owns, as the implicit force), the clock and the engine's settings to read, and the
/// probes. Set-up sees the whole World; outputs and checkpoints read it (record()).
struct StepView {
    ParticleStore& particles;
    double time;        ///< [s], of the state the hook sees
    std::uint64_t step; ///< steps completed
    const EngineSettings& settings;
    Probes& probes;
};

enum class ForcePhase {
    None,          ///< adds no force
    Body,          ///< before the contacts (gravity, external fields)
    AfterContacts, ///< after particle and wall contacts (fluid coupling, probes that need F)
};

enum class RunStatus { Completed, Failed, Interrupted };

/// Thrown by a plugin's addForces() or afterStep() when the state it computes is unusable (a
/// non-finite field, say): the step fails as a blow-up does, with this message as diagnosis.
struct StepFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Fields a plugin shows in the output, on points of its own (the fluid's cell centres, say):
/// views valid until its next step. The output writes them with the snapshots without
/// knowing what they mean.
struct PointFields {
    const std::vector<Vec3>* points = nullptr;        ///< fixed for the run [m]
    const std::vector<double>* pointVolume = nullptr; ///< volume each point stands for [m^3], fixed
    std::vector<std::pair<std::string, const std::vector<double>*>> scalars;
    std::vector<std::pair<std::string, const std::vector<Vec3>*>> vectors;
};

/// A plugin's own state across a checkpoint: named columns of numbers, which the engine and
/// the checkpoint file carry without knowing what they mean.
using PluginState = std::map<std::string, std::vector<double>>;

class Plugin {
public:
    virtual ~Plugin() = default;
    virtual std::string_view name() const = 0;

    /// Once, before the first step; `restarting` is true when the state came from a checkpoint.
    virtual void setup(World& /*world*/, bool /*restarting*/) {}
    /// Once, after the initial forces are known and before the first step (initial output).
    virtual void start(World& /*world*/) {}
    virtual ForcePhase forcePhase() const { return ForcePhase::None; }
    /// Adds to world.particles.force/torque; called every step in forcePhase(). Must write
    /// only per-particle entries it owns by index, so that the result is thread-count independent.
    virtual void addForces(StepView& /*step*/) {}
    /// After each completed step: a plugin that acts on the particles (the fluid's step).
    virtual void afterStep(StepView& /*step*/) {}
    /// After each completed step, after afterStep: a plugin that writes what it reads (outputs,
    /// checkpoints).
    virtual void record(const World& /*world*/) {}
    /// True for a plugin that writes files (output, checkpoints): its hooks are timed as the
    /// step's output phase (Profile::Output), the others' as the plugins phase.
    virtual bool writesOutput() const { return false; }
    /// Once, at the end of the run (also after a failure, with the status).
    virtual void finish(World& /*world*/, RunStatus /*status*/) {}
    /// What the plugin must carry across a checkpoint so that a restarted run continues bitwise
    /// (nothing, by default: a plugin whose state follows from the particles').
    virtual PluginState saveState() const { return {}; }
    /// A restart's saved state, handed over before setup(world, true).
    virtual void loadState(PluginState /*state*/) {}
    /// Point fields for the output's snapshots, if the plugin has any.
    virtual std::optional<PointFields> pointFields() const { return std::nullopt; }
    /// After a failed step: the plugin's account of it when its own forces drove the failure
    /// (a fluid that pushed a particle with many times its weight), else nothing. The run's
    /// error then says so instead of suggesting a shorter DEM step.
    virtual std::optional<std::string> explainFailure() const { return std::nullopt; }
    /// Lines for `pellet check` and a run's header, after setup: (label, what the plugin
    /// derived from the scene), e.g. the fluid's cells and drag law; none by default.
    virtual std::vector<std::pair<std::string, std::string>> summary() const { return {}; }
    /// The uniform acceleration the plugin gives every particle (gravity), if it does, so that
    /// the scene can hand the same field to the plugins built after it (the fluid's).
    virtual std::optional<Vec3> uniformAcceleration() const { return std::nullopt; }
};

} // namespace pellet
