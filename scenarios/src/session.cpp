#include "session.hpp"

#include "pellet/plugins/builtin.hpp"
#include "pellet/plugins/checkpoint.hpp"

#include <sstream>

namespace pellet {

const Registry& builtinRegistry()
{
    static const Registry r = [] {
        Registry reg;
        registerEngineFactories(reg);
        registerBuiltinPlugins(reg);
        return reg;
    }();
    return r;
}

Scene loadPrepared(const std::filesystem::path& scenePath, const RunOptions& options, bool setupOthers)
{
    LoadOptions lo;
    lo.outputPath = options.outputPath;
    Scene scene = loadScene(scenePath, builtinRegistry(), lo);
    if (!options.restartFrom) {
        prepareScene(scene, false, setupOthers);
        return scene;
    }
    World& w = *scene.world;
    RestoredState restored;
    try {
        restored = readCheckpoint(w, *options.restartFrom);
    } catch (const std::runtime_error& e) {
        throw SceneError(options.restartFrom->string() + ": cannot restart: " + e.what());
    }
    prepareScene(scene, true, setupOthers);
    if (restored.dt != w.settings.dt) {
        std::ostringstream s;
        s << options.restartFrom->string() << ": written with dt = " << restored.dt << " s, but the scene now gives "
          << w.settings.dt << " s; a restart must continue with the same time step";
        throw SceneError(s.str());
    }
    w.initializeFromCheckpoint(std::move(restored.referencePositions), restored.contacts, restored.neighborBuilds);
    return scene;
}

Session runScene(const std::filesystem::path& scenePath, const RunOptions& options)
{
    Session s{loadPrepared(scenePath, options, true), {}};
    s.outcome = runStages(*s.scene.world, s.scene.stages, options.restartFrom.has_value(), options.progress,
                          options.progressInterval);
    return s;
}

} // namespace pellet
