#include "scene.hpp"

#include "overrides.hpp"
#include "pellet/engine/placement.hpp"
#include "table_check.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace pellet {

using namespace std::string_view_literals;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Declarations of the scene's own tables

std::vector<ParamSpec> sceneParams()
{
    return {stringParam("name", "name of the scene, used for default output names; default: the file's stem",
                        std::string{}),
            stringParam("description", "free text", std::string{}),
            intParam("seed", "seed of every random choice (insertion)", 1, 0, 9.2e18)};
}

std::vector<ParamSpec> timeParams()
{
    return {
        optionalParam(realParam("dt", "s",
                                "time step; default: automatic, min(rayleigh_fraction t_R, t_c / steps_per_contact)",
                                std::nullopt, 0.0, kInf, true)),
        realParam("rayleigh_fraction", "-", "automatic dt as a fraction of the Rayleigh time t_R", 0.2, 0.0,
                  TimeStepPolicy::kMaxRayleighFraction, true),
        realParam("steps_per_contact", "-", "automatic dt resolves the Hertz contact duration t_c with this many steps",
                  20.0, TimeStepPolicy::kMinStepsPerContact, 1e6),
        realParam("impact_speed", "m/s", "expected relative impact speed, for t_c and the expected overlap", 1.0, 0.0,
                  1e4, true),
        boolParam("accept_large_dt", "allow a dt above the stability limit (0.5 t_R or t_c / 10)", false)};
}

std::vector<ParamSpec> neighborParams()
{
    return {optionalParam(realParam("skin", "m",
                                    "Verlet skin; the list is rebuilt when a particle has moved half of it; default: "
                                    "skin_fraction times the largest diameter",
                                    std::nullopt, 0.0, kInf, true)),
            realParam("skin_fraction", "-", "default skin as a fraction of the largest diameter", 0.1, 0.0, 10.0, true),
            intParam("reorder_interval",
                     "reorder the particles along a Morton curve every this many list builds (0: never)", 20, 0, 1e9)};
}

std::vector<ParamSpec> periodicParams()
{
    ParamSpec axes;
    axes.key = "axes";
    axes.type = ParamType::StringList;
    axes.doc = "the periodic axes, any of \"x\", \"y\", \"z\"";
    axes.fallback = ParamValue(std::vector<std::string>{"x", "y", "z"});
    return {axes, vectorParam("min", "m", "low corner of the periodic box", std::nullopt),
            vectorParam("max", "m", "high corner of the periodic box", std::nullopt)};
}

std::vector<ParamSpec> materialParams()
{
    return {stringParam("name", "name the other tables refer to", std::nullopt),
            realParam("youngs_modulus", "Pa", "Young's modulus E", std::nullopt, 0.0, kInf, true),
            realParam("poisson_ratio", "-", "Poisson's ratio nu", std::nullopt, -1.0, 0.5, true),
            realParam("density", "kg/m^3", "density rho", std::nullopt, 0.0, kInf, true)};
}

std::vector<ParamSpec> interactionParams()
{
    ParamSpec m = stringParam("materials", "the two materials (may be the same)", std::nullopt);
    m.type = ParamType::StringList;
    return {m, realParam("restitution", "-", "normal coefficient of restitution e", std::nullopt, 0.0, 1.0),
            realParam("friction", "-", "Coulomb sliding friction coefficient mu", std::nullopt, 0.0, 100.0),
            realParam("rolling_friction", "-", "rolling friction coefficient mu_r (used by the rolling laws)", 0.0, 0.0,
                      10.0)};
}

std::vector<ParamSpec> stageParams()
{
    return {stringParam("name", "name shown in progress lines", std::string{"stage"}),
            realParam("duration", "s", "the longest the stage lasts", std::nullopt, 0.0, kInf, true),
            optionalParam(realParam("until_kinetic_energy_below", "J",
                                    "end the stage earlier once the kinetic energy is below this", std::nullopt, 0.0,
                                    kInf, true)),
            realParam("min_duration", "s", "the kinetic-energy condition is not checked before this", 0.0, 0.0),
            intParam("check_interval", "steps between checks of the condition", 100, 1, 1e9),
            intParam("moving_wall",
                     "index (from 0, in the order of the [[wall]] tables) of a wall that translates "
                     "during this stage; -1: none",
                     -1, -1, 1e6),
            vectorParam("wall_velocity", "m/s", "velocity of the moving wall during this stage", Vec3{})};
}

/// Builds an object of a registered type named by the table's `type` key.
template <class Product>
std::unique_ptr<Product> build(const toml::table& t, const FactoryTable<Product>& table,
                               const std::string& fallbackType, const Where& w, const BuildContext& ctx,
                               const std::string& typeKey = "type")
{
    std::string type = fallbackType;
    toml::source_region at = t.source();
    if (const toml::node* n = t.get(typeKey)) {
        auto v = n->value_exact<std::string>();
        if (!v) fail(w, n->source(), typeKey, "expected a string");
        type = *v;
        at = n->source();
    }
    if (type.empty())
        fail(
            w, t.source(), typeKey, "missing required key; one of: " + [&] {
                std::string all;
                for (const auto& nm : table.names()) all += (all.empty() ? "" : ", ") + nm;
                return all;
            }());
    const Factory<Product>* f = table.find(type);
    if (!f) {
        std::string all;
        for (const auto& nm : table.names()) all += (all.empty() ? "" : ", ") + nm;
        const std::string near = closestMatch(type, table.names());
        fail(w, at, typeKey,
             "unknown type '" + type + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                 "; registered: " + all);
    }
    Where typed = w;
    typed.table = w.table + " (" + type + ")";
    const Params p = checkTable(t, f->params, typed, {typeKey});
    try {
        return f->make(p, ctx);
    } catch (const ParamError& e) {
        const toml::node* n = t.get(e.key);
        fail(typed, n ? n->source() : t.source(), e.key, e.what());
    } catch (const std::invalid_argument& e) {
        fail(typed, t.source(), "", e.what());
    }
}

/// Spheres placed inside each other or a wall: beyond half a diameter the run would stop at
/// once as passing through (refused here, with the placement to blame, not dt); beyond 5 % they
/// fly apart at the speed printed.
void checkPlacement(const World& w, const std::string& file)
{
    const InitialOverlaps o = initialOverlaps(w);
    if (o.pairRatio > 0.5 || o.wallRatio > 0.5)
        throw SceneError(file + ": the initial placement puts spheres through each other or a wall: " +
                         describeOverlaps(w, o, 0.5) + "; move them (the time step is not the cause)");
    const std::string deep = describeOverlaps(w, o, 0.05);
    if (!deep.empty()) std::cerr << "warning: " << file << ": " << deep << "\n";
}

} // namespace

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates)
{
    auto distance = [](const std::string& a, const std::string& b) {
        std::vector<std::size_t> row(b.size() + 1);
        for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
        for (std::size_t i = 1; i <= a.size(); ++i) {
            std::size_t diag = row[0];
            row[0] = i;
            for (std::size_t j = 1; j <= b.size(); ++j) {
                const std::size_t up = row[j];
                row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
                diag = up;
            }
        }
        return row[b.size()];
    };
    std::string best;
    std::size_t bestDistance = std::max<std::size_t>(2, word.size() / 3) + 1;
    for (const auto& c : candidates) {
        const std::size_t d = distance(word, c);
        if (d < bestDistance) bestDistance = d, best = c;
    }
    return best;
}

std::vector<TableDoc> sceneTables()
{
    return {{"[scene]", "name and seed", sceneParams()},
            {"[time]", "the time step (docs/contact-models.md, \"Time step\")", timeParams()},
            {"[neighbors]", "the Verlet list", neighborParams()},
            {"[periodic]",
             "periodic boundaries: the box repeats along the given axes (each at least three cut-off distances, "
             "2 r_max + skin, long)",
             periodicParams()},
            {"[[material]]", "one table per material; particles and walls name them", materialParams()},
            {"[[interaction]]", "one table per pair of materials that can touch", interactionParams()},
            {"[[stage]]", "the run is a list of stages, run in order", stageParams()}};
}

Scene loadScene(const std::filesystem::path& path, const Registry& registry, const LoadOptions& options)
{
    return loadSceneText(readTextFile(path, "scene"), path, registry, options);
}

namespace {

/// A scene's parsed TOML and the file it came from, with the lookups every table reader uses.
struct SceneSource {
    const toml::table& root;
    std::string file;

    /// The table under `key` (an empty one when absent) and where its errors point.
    std::pair<const toml::table&, Where> table(const std::string& key) const
    {
        static const toml::table empty;
        const toml::table* t = subTable(root, key, file);
        return {t ? *t : empty, Where{file, "[" + key + "]", t ? t->source() : root.source()}};
    }
};

void checkTopLevel(const SceneSource& src)
{
    const std::vector<std::string> topLevel = {"scene",    "time",        "neighbors",  "periodic", "contact",
                                               "material", "interaction", "gravity",    "wall",     "insert",
                                               "fluid",    "output",      "checkpoint", "stage"};
    for (const auto& [k, v] : src.root) {
        const std::string key(k.str());
        if (std::find(topLevel.begin(), topLevel.end(), key) != topLevel.end()) continue;
        Where w{src.file, "top level", k.source()};
        const std::string near = closestMatch(key, topLevel);
        std::string all;
        for (const auto& c : topLevel) all += (all.empty() ? "" : ", ") + c;
        fail(w, k.source(), key,
             "unknown table" + (near.empty() ? "" : " (did you mean '" + near + "'?)") + "; known: " + all);
    }
}

/// [scene]: the name and the seed (returned).
std::uint64_t readSceneTable(const SceneSource& src, Scene& scene)
{
    auto [st, sw] = src.table("scene");
    const Params sp = checkTable(st, sceneParams(), sw);
    scene.name = sp.string("name").empty() ? scene.path.stem().string() : sp.string("name");
    // The default output is NAME.h5 (and NAME.checkpoint.h5): a name no file can have is the
    // name's fault, not [output]'s.
    if (const toml::node* n = st.get("name");
        n && (scene.name.size() > 200 || scene.name.find_first_of("/\\") != std::string::npos))
        fail(sw, n->source(), "name",
             "a name of " + std::to_string(scene.name.size()) + " characters" +
                 (scene.name.find_first_of("/\\") != std::string::npos ? " with a slash" : "") +
                 " cannot name the default output files: at most 200 characters, no slashes");
    return std::uint64_t(sp.integer("seed"));
}

/// [time] and [neighbors]: what the time step and the skin are derived from in prepareScene.
void readStepping(const SceneSource& src, Scene& scene)
{
    auto [tt, tw] = src.table("time");
    const Params tp = checkTable(tt, timeParams(), tw);
    scene.requestedDt = optionalReal(tt, "dt", tp);
    scene.policy.rayleighFraction = tp.real("rayleigh_fraction");
    scene.policy.stepsPerContact = tp.real("steps_per_contact");
    scene.policy.impactSpeed = tp.real("impact_speed");
    scene.acceptLargeDt = tp.flag("accept_large_dt");

    auto [nt, nw] = src.table("neighbors");
    const Params np = checkTable(nt, neighborParams(), nw);
    scene.requestedSkin = optionalReal(nt, "skin", np);
    scene.skinFraction = np.real("skin_fraction");
    scene.world->settings.reorderInterval = int(np.integer("reorder_interval"));
}

void readPeriodic(const SceneSource& src, Periodic& periodic)
{
    if (!subTable(src.root, "periodic", src.file)) return;
    auto [pt, pw] = src.table("periodic");
    const Params pp = checkTable(pt, periodicParams(), pw);
    periodic.low = pp.vector("min"), periodic.high = pp.vector("max");
    for (const auto& a : pp.get<std::vector<std::string>>("axes")) {
        if (a != "x" && a != "y" && a != "z")
            fail(pw, pt.get("axes")->source(), "axes", "unknown axis '" + a + "'; allowed: x, y, z");
        const int k = a[0] - 'x';
        periodic.axis[std::size_t(k)] = true;
        if (!(periodic.high[k] > periodic.low[k]))
            fail(pw, pt.get("max")->source(), "max", "max must exceed min along the periodic axis " + a);
    }
}

void readMaterials(const SceneSource& src, MaterialTable& materials)
{
    const auto tables = tableArray(src.root, "material", src.file);
    if (tables.empty())
        fail(Where{src.file, "[[material]]", src.root.source()}, src.root.source(), "",
             "a scene needs at least one [[material]]");
    for (std::size_t k = 0; k < tables.size(); ++k) {
        Where w{src.file, "[[material]] #" + std::to_string(k + 1), tables[k]->source()};
        const Params p = checkTable(*tables[k], materialParams(), w);
        if (materials.find(p.string("name")))
            fail(w, tables[k]->get("name")->source(), "name", "material '" + p.string("name") + "' is defined twice");
        materials.add({p.string("name"), p.real("youngs_modulus"), p.real("poisson_ratio"), p.real("density")});
    }
}

/// [[interaction]]: each pair's coefficients; returns which pairs the scene defines
/// (materials x materials), which prepareScene checks against the pairs that can meet.
std::vector<bool> readInteractions(const SceneSource& src, MaterialTable& materials)
{
    const std::size_t nm = materials.size();
    std::vector<bool> defined(nm * nm, false);
    const auto tables = tableArray(src.root, "interaction", src.file);
    for (std::size_t k = 0; k < tables.size(); ++k) {
        const toml::table& t = *tables[k];
        Where w{src.file, "[[interaction]] #" + std::to_string(k + 1), t.source()};
        const Params p = checkTable(t, interactionParams(), w);
        const auto& names = p.get<std::vector<std::string>>("materials");
        const toml::node* at = t.get("materials");
        if (names.size() != 2) fail(w, at->source(), "materials", "expected two material names");
        std::uint16_t ab[2];
        for (int m = 0; m < 2; ++m) {
            auto idx = materials.find(names[std::size_t(m)]);
            if (!idx)
                fail(w, at->source(), "materials",
                     "unknown material '" + names[std::size_t(m)] + "'; defined: " + materials.names());
            ab[m] = *idx;
        }
        if (defined[ab[0] * nm + ab[1]]) fail(w, at->source(), "materials", "this pair already has an interaction");
        defined[ab[0] * nm + ab[1]] = defined[ab[1] * nm + ab[0]] = true;
        materials.setInteraction(ab[0], ab[1], {p.real("restitution"), p.real("friction"), p.real("rolling_friction")});
    }
    return defined;
}

/// The output path: --out, else [output] file, else <name>.h5 in the current folder.
void resolveOutputPath(const SceneSource& src, const LoadOptions& options, Scene& scene)
{
    const toml::table* outTable = subTable(src.root, "output", src.file);
    scene.hasOutput = outTable != nullptr;
    scene.outputPath = scene.name + ".h5";
    if (outTable)
        if (auto f = outTable->get("file");
            f && f->value_exact<std::string>() && !f->value_exact<std::string>()->empty())
            scene.outputPath = *f->value_exact<std::string>();
    if (options.outputPath) scene.outputPath = *options.outputPath;
    if ((scene.hasOutput || options.outputPath) && std::filesystem::is_directory(scene.outputPath))
        throw SceneError(src.file + ": the output " + scene.outputPath.string() + " is a folder (" +
                         (options.outputPath ? "--out" : "[output] file") + "); name a file, e.g. " +
                         (scene.outputPath / (scene.name + ".h5")).string());
}

/// [contact] and [[wall]].
void readContactAndWalls(const SceneSource& src, const Registry& registry, const BuildContext& ctx, World& world)
{
    auto [ct, cw] = src.table("contact");
    world.contactModel = *build(ct, registry.contactLaws, "hertz_mindlin", cw, ctx, "law");
    const auto walls = tableArray(src.root, "wall", src.file);
    for (std::size_t k = 0; k < walls.size(); ++k) {
        Where w{src.file, "[[wall]] #" + std::to_string(k + 1), walls[k]->source()};
        world.walls.push_back(build(*walls[k], registry.walls, "", w, ctx));
    }
}

/// The plugins, in the order of their kinds: insertion, body forces, fluid, output, checkpoint.
void addPlugins(const SceneSource& src, const Registry& registry, BuildContext& ctx, Scene& scene)
{
    World& world = *scene.world;
    const std::uint64_t seed = ctx.seed;
    auto addPlugin = [&](PluginKind kind, const toml::table& t, const std::string& label, const std::string& fallback,
                         const std::string& typeKey = "type") {
        Where w{src.file, label, t.source()};
        auto it = registry.plugins.find(kind);
        static const FactoryTable<Plugin> none;
        world.plugins.push_back(build(t, it == registry.plugins.end() ? none : it->second, fallback, w, ctx, typeKey));
        scene.pluginKinds.push_back(kind);
    };
    const auto inserts = tableArray(src.root, "insert", src.file);
    for (std::size_t k = 0; k < inserts.size(); ++k) {
        ctx.seed = seed + 1000003ULL * k; // each insertion its own stream
        addPlugin(PluginKind::Insertion, *inserts[k], "[[insert]] #" + std::to_string(k + 1), "");
    }
    ctx.seed = seed; // the later plugins derive their streams from the scene's seed
    if (const toml::table* g = subTable(src.root, "gravity", src.file)) {
        addPlugin(PluginKind::BodyForce, *g, "[gravity]", "gravity");
        ctx.gravity = world.plugins.back()->uniformAcceleration();
    }
    if (const toml::table* f = subTable(src.root, "fluid", src.file))
        addPlugin(PluginKind::Fluid, *f, "[fluid]", "", "model");
    if (const toml::table* o = subTable(src.root, "output", src.file))
        addPlugin(PluginKind::Output, *o, "[output]", "hdf5");
    if (const toml::table* c = subTable(src.root, "checkpoint", src.file))
        addPlugin(PluginKind::Checkpoint, *c, "[checkpoint]", "hdf5");
}

std::vector<Stage> readStages(const SceneSource& src, std::size_t wallCount)
{
    const auto tables = tableArray(src.root, "stage", src.file);
    if (tables.empty())
        fail(Where{src.file, "[[stage]]", src.root.source()}, src.root.source(), "",
             "a scene needs at least one [[stage]] (with a duration)");
    std::vector<Stage> stages;
    for (std::size_t k = 0; k < tables.size(); ++k) {
        Where w{src.file, "[[stage]] #" + std::to_string(k + 1), tables[k]->source()};
        const Params p = checkTable(*tables[k], stageParams(), w);
        Stage s;
        s.name = p.string("name");
        s.duration = p.real("duration");
        s.kineticEnergyBelow = optionalReal(*tables[k], "until_kinetic_energy_below", p);
        s.minDuration = p.real("min_duration");
        s.checkInterval = std::uint64_t(p.integer("check_interval"));
        s.movingWall = int(p.integer("moving_wall"));
        s.wallVelocity = p.vector("wall_velocity");
        if (s.movingWall >= int(wallCount))
            fail(w, tables[k]->get("moving_wall")->source(), "moving_wall",
                 "there is no wall " + std::to_string(s.movingWall) + " (the scene has " + std::to_string(wallCount) +
                     ", counted from 0)");
        stages.push_back(s);
    }
    return stages;
}

} // namespace

Scene loadSceneText(std::string text, const std::filesystem::path& path, const Registry& registry,
                    const LoadOptions& options)
{
    Scene scene;
    scene.path = path;
    scene.text = std::move(text);
    const std::string file = path.string();
    toml::table root = parseToml(scene.text, file);
    if (!options.overrides.empty()) {
        scene.text += "\n# Set on the command line (pellet run --set), over the keys above:\n";
        for (const auto& [key, value] : options.overrides) {
            applyOverride(root, key, value, file);
            scene.text += "# " + key + " = " + value + "\n";
        }
    }
    const SceneSource src{root, file};
    checkTopLevel(src);

    World& world = *(scene.world = std::make_unique<World>());
    const std::uint64_t seed = readSceneTable(src, scene);
    readStepping(src, scene);
    readPeriodic(src, world.settings.periodic);
    readMaterials(src, world.materials);
    scene.interactionDefined = readInteractions(src, world.materials);
    resolveOutputPath(src, options, scene);

    BuildContext ctx{world.materials, path.parent_path(), scene.outputPath, seed, scene.text, std::nullopt};
    readContactAndWalls(src, registry, ctx, world);
    addPlugins(src, registry, ctx, scene);
    scene.stages = readStages(src, world.walls.size());
    return scene;
}

void prepareScene(Scene& scene, bool restarting, PluginSetup which)
{
    World& w = *scene.world;
    const std::string file = scene.path.string();
    for (std::size_t k = 0; k < w.plugins.size(); ++k)
        if (scene.pluginKinds[k] == PluginKind::Insertion) w.plugins[k]->setup(w, restarting);
    if (w.particles.empty()) throw SceneError(file + ": the scene has no particles (add an [[insert]] table)");

    // Every pair of materials that can meet needs its interaction.
    const std::size_t nm = w.materials.size();
    std::map<std::uint16_t, std::size_t> count;
    for (auto m : w.particles.material) ++count[m];
    std::set<std::uint16_t> wallMaterials;
    for (const auto& wall : w.walls) wallMaterials.insert(wall->material());
    for (const auto& [a, na] : count)
        for (std::uint16_t b = 0; b < nm; ++b) {
            const bool canMeet = wallMaterials.count(b) || (b == a ? na > 1 : count.count(b) > 0);
            if (canMeet && !scene.interactionDefined[a * nm + b])
                throw SceneError(file + ": no [[interaction]] for materials '" + w.materials[a].name + "' and '" +
                                 w.materials[b].name + "', which can touch");
        }

    const double dmax = 2.0 * *std::max_element(w.particles.radius.begin(), w.particles.radius.end());
    w.settings.skin = scene.requestedSkin ? *scene.requestedSkin : scene.skinFraction * dmax;
    const Periodic& periodic = w.settings.periodic;
    for (int k = 0; k < 3; ++k)
        if (periodic.axis[std::size_t(k)] && periodic.length(k) < 3.0 * (dmax + w.settings.skin)) {
            std::ostringstream s;
            s << file << ": [periodic]: the box is " << periodic.length(k) << " m along " << char('x' + k)
              << ", shorter than three cut-off distances (3 (d_max + skin) = " << 3.0 * (dmax + w.settings.skin)
              << " m); make it longer or the skin smaller";
            throw SceneError(s.str());
        }

    if (!restarting) checkPlacement(w, file);
    scene.scales = timeScales(w, scene.policy.impactSpeed);
    const double limit = stableTimeStepLimit(scene.scales);
    if (scene.requestedDt) {
        if (*scene.requestedDt > limit && !scene.acceptLargeDt) {
            std::ostringstream s;
            s << file << ": [time] key 'dt': " << *scene.requestedDt << " s is above the stability limit " << limit
              << " s (0.5 t_R = " << 0.5 * scene.scales.rayleighTime << " s, t_c/10 = " << scene.scales.contactTime / 10
              << " s for " << scene.scales.criticalPair << " at " << scene.policy.impactSpeed
              << " m/s); use dt <= " << automaticTimeStep(scene.scales, scene.policy)
              << " s, or set accept_large_dt = true";
            throw SceneError(s.str());
        }
        w.settings.dt = *scene.requestedDt;
    } else {
        w.settings.dt = automaticTimeStep(scene.scales, scene.policy);
    }
    // A step that is not a positive finite number, or a stage of more steps than a counter
    // holds, comes from extreme inputs (an impact speed of 1e-300 m/s gives dt = 0).
    if (!(w.settings.dt > 0.0) || !std::isfinite(w.settings.dt)) {
        std::ostringstream s;
        s << file << ": [time]: the time step is " << w.settings.dt << " s ("
          << (scene.requestedDt ? "key 'dt'"
                                : "automatic, from keys 'rayleigh_fraction', 'steps_per_contact' and "
                                  "'impact_speed' with the materials")
          << "); it must be a positive finite number";
        throw SceneError(s.str());
    }
    for (std::size_t k = 0; k < scene.stages.size(); ++k)
        if (!(scene.stages[k].duration / w.settings.dt < 1e15)) {
            std::ostringstream s;
            s << file << ": [[stage]] #" << k + 1 << ": key 'duration': " << scene.stages[k].duration << " s is "
              << scene.stages[k].duration / w.settings.dt << " steps of " << w.settings.dt
              << " s; at most 1e15 steps a stage";
            throw SceneError(s.str());
        }

    if (which == PluginSetup::InsertionsOnly) return;
    for (std::size_t k = 0; k < w.plugins.size(); ++k)
        if (scene.pluginKinds[k] != PluginKind::Insertion &&
            (which == PluginSetup::All || !w.plugins[k]->writesOutput()))
            w.plugins[k]->setup(w, restarting);
}

} // namespace pellet
