#include "pellet/plugins/checkpoint.hpp"

#include "builtin_parts.hpp"
#include "pellet/plugins/h5.hpp"

#include "pellet/plugins/builtin.hpp"

#include <cmath>
#include <sstream>
#include <type_traits>

namespace pellet {

namespace {

constexpr std::uint32_t kCheckpointFormat = 3; // 3: plugins' own state

std::vector<std::uint16_t> widen(const std::vector<std::uint8_t>& v) { return {v.begin(), v.end()}; }

/// /plugins/NAME holds one dataset per column and the column names as an attribute.
void writePluginStates(hid_t f, const World& w)
{
    auto group = h5::createGroup(f, "plugins");
    for (const auto& p : w.plugins) {
        const PluginState state = p->saveState();
        if (state.empty()) continue;
        const std::string name(p->name());
        if (h5::exists(group, name)) throw std::runtime_error("two plugins named '" + name + "' carry state");
        auto g = h5::createGroup(group, name);
        std::string columns;
        for (const auto& [column, values] : state) {
            h5::write(g, column, values);
            columns += (columns.empty() ? "" : "\n") + column;
        }
        h5::attribute(g, "columns", columns);
    }
}

void readPluginStates(hid_t f, World& w)
{
    auto group = h5::openGroup(f, "plugins");
    for (auto& p : w.plugins) {
        const std::string name(p->name());
        if (!h5::exists(group, name)) continue;
        auto g = h5::openGroup(group, name);
        PluginState state;
        std::istringstream columns(h5::readStringAttribute(g, "columns"));
        for (std::string column; std::getline(columns, column);) state[column] = h5::read<double>(g, column);
        p->loadState(std::move(state));
    }
}

} // namespace

void writeCheckpoint(const World& w, const std::filesystem::path& path)
{
    const auto tmp = path.string() + ".writing";
    {
        auto f = h5::createFile(tmp);
        auto s = h5::createGroup(f, "state");
        h5::attribute(s, "format", kCheckpointFormat);
        h5::attribute(s, "version", std::string(pelletVersion()));
        h5::attribute(s, "time", w.time);
        h5::attribute(s, "step", std::uint64_t(w.step));
        h5::attribute(s, "dt", w.settings.dt);
        h5::attribute(s, "stage", std::uint64_t(w.run.stage));
        h5::attribute(s, "stage_start_step", std::uint64_t(w.run.stageStartStep));
        h5::attribute(s, "neighbor_builds", std::uint64_t(w.profile.neighborBuilds));
        h5::attribute(s, "next_id", std::uint64_t(w.particles.nextId));
        h5::attribute(s, "materials", std::uint64_t(w.materials.size()));
        h5::attribute(s, "walls", std::uint64_t(w.walls.size()));
        // Every particle column by its name (flags widened: HDF5 has no native unsigned byte here).
        w.particles.forEachColumn([&](const char* name, const auto& column) {
            if constexpr (std::is_same_v<typename std::decay_t<decltype(column)>::value_type, std::uint8_t>)
                h5::write(s, name, widen(column));
            else
                h5::write(s, name, column);
        });
        h5::write(s, "reference_position", w.pairs().referencePosition);

        const auto saved = w.savedContacts();
        std::vector<std::uint32_t> a, b;
        std::vector<Vec3> t, r;
        std::vector<double> stiffness;
        for (const auto& c : saved) {
            a.push_back(c.idA);
            b.push_back(c.idB);
            t.push_back(c.history.tangential);
            r.push_back(c.history.rolling);
            stiffness.push_back(c.history.stiffness);
        }
        auto c = h5::createGroup(f, "contacts");
        h5::write(c, "id_a", a);
        h5::write(c, "id_b", b);
        h5::write(c, "tangential", t);
        h5::write(c, "rolling", r);
        h5::write(c, "stiffness", stiffness);
        auto wg = h5::createGroup(f, "wall_contacts");
        for (std::size_t k = 0; k < w.wallContacts().size(); ++k) {
            // One entry per particle (zero where it has no contact with the wall).
            const auto& col = w.wallContacts()[k];
            const std::size_t n = w.particles.size();
            std::vector<Vec3> wt(n), wr(n);
            std::vector<double> ws(n, 0.0);
            for (std::size_t slot = 0; slot < col.size(); ++slot) {
                const std::uint32_t i = col.particle[slot];
                wt[i] = col.history[slot].tangential;
                wr[i] = col.history[slot].rolling;
                ws[i] = col.history[slot].stiffness;
            }
            auto g = h5::createGroup(wg, std::to_string(k));
            h5::write(g, "tangential", wt);
            h5::write(g, "rolling", wr);
            h5::write(g, "stiffness", ws);
            h5::attribute(g, "displacement", w.walls[k]->displacement());
        }
        writePluginStates(f, w);
        s.reset(), c.reset(), wg.reset(); // every object closed, so that closing the file writes it
        try {
            h5::closeFile(f, tmp);
        } catch (const std::exception& e) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw std::runtime_error(std::string(e.what()) + "; the previous checkpoint " + path.string() + " is kept");
        }
    }
    std::filesystem::rename(tmp, path); // only a whole checkpoint replaces the last one
}

RestoredState readCheckpoint(World& w, const std::filesystem::path& path)
{
    if (!std::filesystem::is_regular_file(path)) throw std::runtime_error("no checkpoint file " + path.string());
    auto f = h5::openFile(path.string());
    if (!h5::exists(f, "state")) throw std::runtime_error(path.string() + " is not a pellet checkpoint (no /state)");
    auto s = h5::openGroup(f, "state");
    if (h5::readAttribute<std::uint32_t>(s, "format") != kCheckpointFormat)
        throw std::runtime_error(path.string() + ": unsupported checkpoint format");
    if (h5::readAttribute<std::uint64_t>(s, "materials") != w.materials.size() ||
        h5::readAttribute<std::uint64_t>(s, "walls") != w.walls.size())
        throw std::runtime_error(path.string() + " was written by a scene with other materials or walls");
    ParticleStore& P = w.particles;
    P = ParticleStore{};
    if (h5::exists(s, "implicit_coefficient")) P.enableImplicitForce(); // its columns, read with the others
    std::size_t n = 0;
    bool first = true;
    P.forEachColumn([&](const char* name, auto& column) {
        using T = typename std::decay_t<decltype(column)>::value_type;
        if constexpr (std::is_same_v<T, Vec3>)
            column = h5::readVec3(s, name);
        else if constexpr (std::is_same_v<T, std::uint8_t>) {
            const auto wide = h5::read<std::uint16_t>(s, name);
            column.assign(wide.begin(), wide.end());
        } else
            column = h5::read<T>(s, name);
        if (first) n = column.size(), first = false;
        if (column.size() != n) throw std::runtime_error(path.string() + ": particle columns of different lengths");
    });
    P.nextId = ParticleId(h5::readAttribute<std::uint64_t>(s, "next_id"));
    for (auto m : P.material)
        if (m >= w.materials.size()) throw std::runtime_error(path.string() + ": material index out of range");

    w.time = h5::readAttribute<double>(s, "time");
    w.step = h5::readAttribute<std::uint64_t>(s, "step");
    w.run.stage = h5::readAttribute<std::uint64_t>(s, "stage");
    w.run.stageStartStep = h5::readAttribute<std::uint64_t>(s, "stage_start_step");

    auto c = h5::openGroup(f, "contacts");
    const auto a = h5::read<std::uint32_t>(c, "id_a"), b = h5::read<std::uint32_t>(c, "id_b");
    const auto t = h5::readVec3(c, "tangential"), rolling = h5::readVec3(c, "rolling");
    const auto stiffness = h5::read<double>(c, "stiffness");
    if (b.size() != a.size() || t.size() != a.size() || rolling.size() != a.size() || stiffness.size() != a.size())
        throw std::runtime_error(path.string() + ": contact history columns of different lengths");
    std::vector<SavedContact> saved(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) saved[k] = {a[k], b[k], {t[k], rolling[k], stiffness[k]}};
    auto wg = h5::openGroup(f, "wall_contacts");
    for (std::size_t k = 0; k < w.walls.size(); ++k) {
        auto g = h5::openGroup(wg, std::to_string(k));
        const auto wt = h5::readVec3(g, "tangential"), wr = h5::readVec3(g, "rolling");
        const auto ws = h5::read<double>(g, "stiffness");
        if (wt.size() != n || wr.size() != n || ws.size() != n)
            throw std::runtime_error(path.string() + ": wall history size mismatch");
        const auto d = h5::readVec3Attribute(g, "displacement");
        w.walls[k]->setDisplacement(d);
        auto& hist = w.wallContactHistory(k);
        for (std::size_t i = 0; i < n; ++i) hist[i] = {wt[i], wr[i], ws[i]};
    }
    readPluginStates(f, w);
    RestoredState r;
    r.dt = h5::readAttribute<double>(s, "dt");
    r.referencePositions = h5::readVec3(s, "reference_position");
    if (r.referencePositions.size() != n)
        throw std::runtime_error(path.string() + ": reference positions size mismatch");
    r.contacts = std::move(saved);
    r.neighborBuilds = h5::readAttribute<std::uint64_t>(s, "neighbor_builds");
    return r;
}

namespace {

/// Writes a checkpoint every so many steps (atomically, see writeCheckpoint).
class Checkpointer final : public Plugin {
public:
    Checkpointer(std::filesystem::path path, double interval) : mPath(std::move(path)), mInterval(interval) {}
    std::string_view name() const override { return "checkpoint"; }
    void start(World& w) override
    {
        mEvery = std::max<std::uint64_t>(1, std::uint64_t(std::llround(mInterval / w.settings.dt)));
    }
    bool writesOutput() const override { return true; }
    void record(const World& w) override
    {
        if (w.step % mEvery == 0) writeCheckpoint(w, mPath);
    }

private:
    std::filesystem::path mPath;
    double mInterval;
    std::uint64_t mEvery = 1;
};

} // namespace

void registerCheckpoint(Registry& r)
{
    r.plugins[PluginKind::Checkpoint].add(
        {"hdf5",
         "the whole state every so often, for `pellet run --restart FILE`",
         {realParam("interval", "s", "simulated time between checkpoints", std::nullopt, 0.0, 1e30, true),
          stringParam("file", "checkpoint file; default: the output's name with .checkpoint.h5", std::string{})},
         [](const Params& p, const BuildContext& ctx) -> std::unique_ptr<Plugin> {
             std::filesystem::path path = p.string("file");
             if (path.empty()) {
                 path = ctx.outputPath;
                 path.replace_extension(".checkpoint.h5");
             } else if (path.is_relative()) {
                 path = ctx.outputPath.parent_path() / path;
             }
             checkWritable(path, "file");
             return std::make_unique<Checkpointer>(path, p.real("interval"));
         }});
}

} // namespace pellet
