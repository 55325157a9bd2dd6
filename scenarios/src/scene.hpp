#pragma once
/// @file scene.hpp
/// The scene loader: a TOML file to a configured World. Every key of every table is checked
/// against its declaration (type, unit, default, allowed range) before anything runs; a bad
/// scene stops with the file, line, key and reason (SceneError). The reference of all keys,
/// docs/toml-reference.md, is generated from the same declarations (`pellet info --markdown`).

#include "pellet/engine/registry.hpp"
#include "pellet/engine/run.hpp"
#include "pellet/engine/timestep.hpp"
#include "pellet/engine/world.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pellet {

/// A scene that cannot be used. what() is the complete message, starting with file:line.
struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// `--set KEY=VALUE` pairs, in the order given.
using Overrides = std::vector<std::pair<std::string, std::string>>;

struct LoadOptions {
    std::optional<std::filesystem::path> outputPath; ///< overrides [output] file
    /// `pellet run --set KEY=VALUE`: dotted paths into the scene's tables (arrays of tables by
    /// index from 0 or by their `name`), values in TOML (a bare word is a string), applied
    /// over the file and then validated like it. Recorded at the end of the scene's text.
    Overrides overrides;
};

struct Scene {
    std::filesystem::path path;
    std::string name;
    std::string text;
    std::unique_ptr<World> world;
    std::vector<Stage> stages;
    std::vector<PluginKind> pluginKinds; ///< kind of each world.plugins entry, same order
    std::filesystem::path outputPath;
    bool hasOutput = false;

    // Time step and skin, resolved once the particles exist (resolveNumerics).
    TimeStepPolicy policy;
    std::optional<double> requestedDt;
    bool acceptLargeDt = false;
    std::optional<double> requestedSkin;
    double skinFraction = 0.1;
    TimeScales scales;
    std::vector<bool> interactionDefined; ///< materials x materials
};

Scene loadScene(const std::filesystem::path& path, const Registry& registry, const LoadOptions& options = {});
/// The same from text in memory; `path` names it in messages and anchors relative paths.
Scene loadSceneText(std::string text, const std::filesystem::path& path, const Registry& registry,
                    const LoadOptions& options = {});

/// Which plugins prepareScene sets up after the insertions: none, those that write no files
/// (body forces, the fluid: what `pellet check` validates), or all (outputs create their files
/// in setup()).
enum class PluginSetup { InsertionsOnly, AllButWriters, All };

/// Calls setup() of the insertion plugins, then fixes dt and the skin from the particles (and
/// checks that every pair of materials that can meet has an interaction), then calls setup() of
/// the other plugins `which` names. Throws SceneError (bad input) or SetupError.
void prepareScene(Scene& scene, bool restarting, PluginSetup which = PluginSetup::All);

/// The declarations of the scene's own tables, for the reference documentation.
struct TableDoc {
    std::string table; ///< as written in TOML, e.g. "[time]" or "[[material]]"
    std::string doc;
    std::vector<ParamSpec> params;
};
std::vector<TableDoc> sceneTables();

/// "did you mean" helper: the closest candidate within a small edit distance, or "".
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);

} // namespace pellet
