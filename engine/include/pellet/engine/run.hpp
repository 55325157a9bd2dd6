#pragma once
/// @file run.hpp
/// Runs a world through its stages (for example settle, then hold). A stage ends after its
/// duration, or earlier when its condition holds (kinetic energy below a threshold, checked
/// every few steps once a minimum duration has passed).

#include "pellet/engine/world.hpp"

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pellet {

struct Stage {
    std::string name;
    double duration = 0.0;                    ///< the longest the stage may last [s]
    std::optional<double> kineticEnergyBelow; ///< end when KE < this [J]
    double minDuration = 0.0;                 ///< the condition is not checked before this [s]
    std::uint64_t checkInterval = 100;        ///< steps between checks of the condition
    int movingWall = -1;                      ///< index of a wall that moves during the stage, or -1
    Vec3 wallVelocity;                        ///< its velocity [m/s]
};

struct Progress {
    std::string stage;
    double time = 0.0;     ///< simulated [s]
    double stageEnd = 0.0; ///< simulated time at which the stage ends at the latest [s]
    std::uint64_t step = 0;
    double stepsPerSecond = 0.0;
    double etaSeconds = 0.0; ///< wall seconds to the end of all stages at the latest
    double kineticEnergy = 0.0;
};

struct RunOutcome {
    RunStatus status = RunStatus::Completed;
    std::string message;
    bool smallerStepMayHelp = false; ///< failed in the DEM's own step (not by a plugin's doing)
    double wallSeconds = 0.0;
};

using ProgressSink = std::function<void(const Progress&)>;

/// Runs from world.run.stage to the end: world.initialize() (unless restarting: the caller
/// restored the state), then the plugins' start(), then the steps. The plugins' setup() must
/// have been called already (the scene loader does, see prepareScene).
RunOutcome runStages(World& world, const std::vector<Stage>& stages, bool restarting, const ProgressSink& progress,
                     double progressIntervalSeconds = 2.0);

/// Set from a signal handler to end the run after the current step.
std::atomic<bool>& stopRequested();

} // namespace pellet
