#pragma once
/// @file session.hpp
/// One run of a scene from start to end, as `pellet run` does it, callable from tests and
/// benchmarks: load, prepare (or restore a checkpoint), run the stages.

#include "scene.hpp"

#include "pellet/fluid/view.hpp"

#include <filesystem>
#include <optional>

namespace pellet {

/// A registry with the engine's and the built-in plugins' factories.
const Registry& builtinRegistry();

struct RunOptions {
    std::optional<std::filesystem::path> outputPath;
    std::optional<std::filesystem::path> restartFrom; ///< a checkpoint file
    Overrides overrides;                              ///< --set KEY=VALUE (LoadOptions)
    ProgressSink progress;
    double progressInterval = 2.0; ///< wall seconds between progress reports
};

struct Session {
    Scene scene;
    RunOutcome outcome;
};

/// Loads and prepares a scene without running it (for `pellet check` and tests).
Scene loadPrepared(const std::filesystem::path& scenePath, const RunOptions& options, PluginSetup which);

/// A timed run of a scene's particles and contacts without its outputs (`pellet bench`).
struct BenchResult {
    std::size_t particles = 0;
    std::uint64_t steps = 0;
    double loopSeconds = 0.0;       ///< the step loop only (set-up and the initial forces excluded)
    double meanTouchingPairs = 0.0; ///< particle-particle, mean of the first and last step
    std::size_t finalTouchingPairs = 0;
    std::size_t finalListedPairs = 0; ///< pairs on the neighbour list at the end (touching or within the skin)
    double finalKineticEnergy = 0.0;
    std::uint64_t neighborBuilds = 0;
    Profile profile; ///< of the loop
    std::uint64_t stateHash = 0;
    std::optional<fluid::FluidTimings> fluid; ///< when the scene has a [fluid] table
};

/// Loads a scene and times `steps` steps (0: the scene's stages' total duration); without an
/// output path its output and checkpoint plugins are dropped, with one they write there (and
/// their time is the profile's output phase).
BenchResult benchScene(const std::filesystem::path& scenePath, std::uint64_t steps,
                       const std::optional<std::filesystem::path>& outputPath = std::nullopt,
                       const Overrides& overrides = {});

/// Runs a scene. Bad input throws SceneError or SetupError before the first step; a run that
/// fails (non-finite state) returns with outcome.status == RunStatus::Failed.
Session runScene(const std::filesystem::path& scenePath, const RunOptions& options);

} // namespace pellet
