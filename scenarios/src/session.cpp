#include "session.hpp"

#include "pellet/fluid/register.hpp"
#include "pellet/plugins/builtin.hpp"
#include "pellet/plugins/checkpoint.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

namespace pellet {

const Registry& builtinRegistry()
{
    static const Registry r = [] {
        Registry reg;
        registerEngineFactories(reg);
        registerBuiltinPlugins(reg);
        fluid::registerFluidPlugins(reg);
        return reg;
    }();
    return r;
}

Scene loadPrepared(const std::filesystem::path& scenePath, const RunOptions& options, PluginSetup which)
{
    LoadOptions lo;
    lo.outputPath = options.outputPath;
    lo.overrides = options.overrides;
    Scene scene = loadScene(scenePath, builtinRegistry(), lo);
    if (!options.restartFrom) {
        prepareScene(scene, false, which);
        return scene;
    }
    World& w = *scene.world;
    RestoredState restored;
    try {
        restored = readCheckpoint(w, *options.restartFrom);
    } catch (const std::runtime_error& e) {
        throw SceneError(options.restartFrom->string() + ": cannot restart: " + e.what());
    }
    prepareScene(scene, true, which);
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
    Session s{loadPrepared(scenePath, options, PluginSetup::All), {}};
    s.outcome = runStages(*s.scene.world, s.scene.stages, options.restartFrom.has_value(), options.progress,
                          options.progressInterval);
    return s;
}

} // namespace pellet

namespace pellet {

BenchResult benchScene(const std::filesystem::path& scenePath, std::uint64_t steps,
                       const std::optional<std::filesystem::path>& outputPath, const Overrides& overrides)
{
    RunOptions options;
    options.outputPath = outputPath;
    options.overrides = overrides;
    Scene sc = loadPrepared(scenePath, options, PluginSetup::AllButWriters);
    World& w = *sc.world;
    std::vector<std::unique_ptr<Plugin>> kept;
    for (std::size_t k = 0; k < w.plugins.size(); ++k) {
        const bool writes = w.plugins[k]->writesOutput();
        if (writes && !outputPath) continue;
        if (writes) w.plugins[k]->setup(w, false); // outputs open their files here
        kept.push_back(std::move(w.plugins[k]));
    }
    w.plugins = std::move(kept);
    if (steps == 0) {
        double total = 0.0;
        for (const auto& st : sc.stages) total += st.duration;
        steps = std::uint64_t(std::ceil(total / w.settings.dt - 1e-6));
    }
    w.initialize();
    for (auto& p : w.plugins)
        if (p->writesOutput()) p->start(w); // the initial snapshot
    BenchResult r;
    r.particles = w.particles.size();
    const std::size_t touchingBefore = w.touchingPairs();
    w.profile = Profile{};
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; k < steps; ++k)
        if (!w.advance()) throw std::runtime_error(*w.failure());
    r.loopSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (auto& p : w.plugins)
        if (p->writesOutput()) p->finish(w, RunStatus::Completed);
    r.steps = steps;
    r.profile = w.profile;
    r.neighborBuilds = w.profile.neighborBuilds;
    r.finalTouchingPairs = w.touchingPairs();
    r.finalListedPairs = w.pairs().pairCount();
    r.meanTouchingPairs = 0.5 * double(touchingBefore + r.finalTouchingPairs);
    r.finalKineticEnergy = w.kineticEnergy();
    r.stateHash = w.stateHash();
    for (const auto& p : w.plugins)
        if (const auto* f = dynamic_cast<const fluid::FluidView*>(p.get())) r.fluid = f->timings();
    return r;
}

} // namespace pellet
