// HDF5 output: snapshots of the particle columns and contact lists, time series of global
// quantities and wall loads, the scene text and version, and an XDMF sidecar for ParaView.
// The file is written as NAME.partial and renamed to NAME only when the run completed, so a
// file under its final name is always whole. Layout: docs/output.md.

#include "builtin_parts.hpp"
#include "pellet/plugins/h5.hpp"

#include "pellet/engine/world.hpp"
#include "pellet/plugins/builtin.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pellet {

namespace {

struct Sample {
    double time, kineticEnergy, maxOverlapRatio, top, granularTemperature;
    std::uint64_t step, contacts, wallContacts;
    std::vector<WallLoad> loads;
    std::vector<double> probes; ///< the world's probe values, index by index of their declarations
};

/// Point fields written with a snapshot (for the XDMF sidecar).
struct FieldInfo {
    std::string plugin;
    std::size_t points;
    std::vector<std::string> scalars, vectors;
};

struct SnapshotInfo {
    std::string group;
    double time;
    std::size_t particles;
    std::vector<FieldInfo> fields;
};

class Hdf5Output final : public Plugin {
public:
    Hdf5Output(std::filesystem::path path, std::string sceneText, double snapshotInterval, double seriesInterval,
               bool contacts, std::int64_t fieldsEvery)
        : mPath(std::move(path)), mSceneText(std::move(sceneText)), mSnapshotInterval(snapshotInterval),
          mSeriesInterval(seriesInterval), mContacts(contacts), mFieldsEvery(fieldsEvery)
    {
    }
    std::string_view name() const override { return "hdf5 output"; }

    void setup(World& w, bool restarting) override
    {
        mFile = h5::createFile(partialPath().string());
        auto meta = h5::createGroup(mFile, "pellet");
        h5::attribute(meta, "version", std::string(pelletVersion()));
        h5::attribute(meta, "restarted", std::uint8_t(restarting));
        auto scene = h5::createGroup(mFile, "scene");
        h5::writeText(scene, "text", mSceneText);
        writeWalls(w);
        h5::createGroup(mFile, "snapshots");
        // Only once this run's file has begun well: an older complete result, and its sidecar,
        // must not pass for this run's.
        std::filesystem::remove(mPath);
        std::filesystem::remove(xdmfPath());
    }

    void start(World& w) override
    {
        mSnapshotEvery = std::max<std::uint64_t>(1, std::uint64_t(std::llround(mSnapshotInterval / w.settings.dt)));
        mSeriesEvery = std::max<std::uint64_t>(1, std::uint64_t(std::llround(mSeriesInterval / w.settings.dt)));
        // The next multiples of the intervals (a restart starts between them); a comparison a
        // step, not two 64-bit divisions.
        mNextSnapshot = (w.step / mSnapshotEvery + 1) * mSnapshotEvery;
        mNextSeries = (w.step / mSeriesEvery + 1) * mSeriesEvery;
        h5::attribute(h5::openGroup(mFile, "pellet"), "dt", w.settings.dt);
        sample(w);
        snapshot(w);
    }

    bool writesOutput() const override { return true; }
    void record(const World& w) override
    {
        if (w.step >= mNextSeries) {
            sample(w);
            mNextSeries += mSeriesEvery;
        }
        if (w.step >= mNextSnapshot) {
            snapshot(w);
            mNextSnapshot += mSnapshotEvery;
        }
    }

    void finish(World& w, RunStatus status) override
    {
        if (mFile.id() < 0) return;
        if (status != RunStatus::Failed) { // a failed state is never written as data
            if (mSnapshots.empty() || mLastSnapshotStep != w.step) snapshot(w);
            if (mSeries.empty() || mSeries.back().step != w.step) sample(w);
        }
        writeSeries(w.walls.size());
        auto meta = h5::openGroup(mFile, "pellet");
        h5::attribute(meta, "status",
                      std::string(status == RunStatus::Completed ? "completed"
                                  : status == RunStatus::Failed  ? "failed"
                                                                 : "interrupted"));
        if (w.failure()) h5::attribute(meta, "failure", *w.failure());
        if (status == RunStatus::Completed) h5::attribute(meta, "complete", std::uint8_t(1));
        meta.reset();
        // Checked: on a full disk the output stays *.partial and the run reports it.
        h5::closeFile(mFile, partialPath().string());
        if (status != RunStatus::Completed) return;
        const auto xdmfPartial = writeXdmfPartial();
        std::filesystem::rename(partialPath(), mPath);
        std::filesystem::rename(xdmfPartial, xdmfPath());
    }

private:
    std::filesystem::path partialPath() const { return mPath.string() + ".partial"; }
    std::filesystem::path xdmfPath() const { return mPath.string() + ".xdmf"; }

    void writeWalls(const World& w)
    {
        auto g = h5::createGroup(mFile, "walls");
        h5::attribute(g, "count", std::uint64_t(w.walls.size()));
        for (std::size_t k = 0; k < w.walls.size(); ++k) {
            auto wg = h5::createGroup(g, std::to_string(k));
            const Wall& wall = *w.walls[k];
            h5::attribute(wg, "description", wall.describe());
            h5::attribute(wg, "material", w.materials[wall.material()].name);
            const WallShape shape = wall.shape();
            h5::attribute(wg, "type", shape.type);
            for (const auto& [key, v] : shape.vectors) h5::attribute(wg, key, v);
            for (const auto& [key, x] : shape.numbers) h5::attribute(wg, key, x);
        }
    }

    void sample(const World& w)
    {
        const auto& P = w.particles;
        double top = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < P.size(); ++i) top = std::max(top, P.position[i].z + P.radius[i]);
        Sample s{w.time,
                 w.kineticEnergy(),
                 w.maxOverlapRatio(),
                 top,
                 granularTemperature(P.velocity),
                 w.step,
                 w.touchingPairs(),
                 0,
                 w.wallLoads(),
                 w.probes.values()};
        if (w.probes.specs().size() != mProbeSpecs.size()) mProbeSpecs = w.probes.specs(); // declarations only grow
        for (const auto& l : s.loads) s.wallContacts += l.contacts;
        mSeries.push_back(std::move(s));
    }

    void snapshot(const World& w)
    {
        std::ostringstream name;
        name << std::setw(6) << std::setfill('0') << mSnapshots.size();
        auto g = h5::createGroup(h5::openGroup(mFile, "snapshots"), name.str());
        h5::attribute(g, "time", w.time);
        h5::attribute(g, "step", std::uint64_t(w.step));
        const auto& P = w.particles;
        h5::write(g, "id", P.id);
        h5::write(g, "position", P.position);
        h5::write(g, "velocity", P.velocity);
        h5::write(g, "omega", P.omega);
        h5::write(g, "force", P.force);
        h5::write(g, "radius", P.radius);
        h5::write(g, "mass", P.mass);
        h5::write(g, "material", P.material);
        if (mContacts) writeContacts(g, w);
        std::vector<FieldInfo> fields;
        if (mFieldsEvery > 0 && mSnapshots.size() % std::size_t(mFieldsEvery) == 0) fields = writeFields(g, w);
        mSnapshots.push_back({name.str(), w.time, P.size(), std::move(fields)});
        mLastSnapshotStep = w.step;
    }

    /// Each plugin's point fields under snapshots/N/fields/PLUGIN; its points and their
    /// volumes once, under fields/PLUGIN.
    std::vector<FieldInfo> writeFields(hid_t snapshot, const World& w)
    {
        std::vector<FieldInfo> out;
        for (const auto& plugin : w.plugins) {
            const auto f = plugin->pointFields();
            if (!f || !f->points) continue;
            std::string name(plugin->name());
            std::replace(name.begin(), name.end(), ' ', '_');
            if (!h5::exists(mFile, "fields")) h5::createGroup(mFile, "fields");
            if (!h5::exists(h5::openGroup(mFile, "fields"), name)) {
                auto fixed = h5::createGroup(h5::openGroup(mFile, "fields"), name);
                h5::write(fixed, "points", *f->points);
                if (f->pointVolume) h5::write(fixed, "point_volume", *f->pointVolume);
            }
            if (!h5::exists(snapshot, "fields")) h5::createGroup(snapshot, "fields");
            auto g = h5::createGroup(h5::openGroup(snapshot, "fields"), name);
            FieldInfo info{name, f->points->size(), {}, {}};
            for (const auto& [key, values] : f->scalars)
                if (values->size() == info.points) h5::write(g, key, *values), info.scalars.push_back(key);
            for (const auto& [key, values] : f->vectors)
                if (values->size() == info.points) h5::write(g, key, *values), info.vectors.push_back(key);
            out.push_back(std::move(info));
        }
        return out;
    }

    static void writeContacts(hid_t g, const World& w)
    {
        const auto& L = w.pairs();
        const auto& P = w.particles;
        std::vector<std::uint32_t> a, b;
        std::vector<Vec3> f, n;
        std::vector<double> fn, overlap;
        // Sized exactly (no growth by doubling): the memory estimate counts 72 B a contact.
        std::size_t touching = 0;
        for (std::size_t p = 0; p < L.partner.size(); ++p) touching += L.overlap[p] > 0.0;
        a.reserve(touching), b.reserve(touching), f.reserve(touching), n.reserve(touching);
        fn.reserve(touching), overlap.reserve(touching);
        for (std::size_t i = 0; i + 1 < L.offset.size(); ++i)
            for (std::uint32_t p = L.offset[i]; p < L.offset[i + 1]; ++p) {
                if (L.overlap[p] <= 0.0) continue;
                const std::uint32_t j = L.partner[p];
                a.push_back(P.id[i]);
                b.push_back(P.id[j]);
                f.push_back(L.force[p]);
                const Vec3 d = w.settings.periodic.image(P.position[i] - P.position[j]);
                n.push_back(d * (1.0 / norm(d)));
                fn.push_back(L.normalForce[p]);
                overlap.push_back(L.overlap[p]);
            }
        auto pp = h5::createGroup(g, "contacts");
        h5::write(pp, "id_a", a);
        h5::write(pp, "id_b", b);
        h5::write(pp, "force", f);  // on a, by b
        h5::write(pp, "normal", n); // from b to a
        h5::write(pp, "normal_force", fn);
        h5::write(pp, "overlap", overlap);

        std::vector<std::uint32_t> id, wall;
        f.clear(), n.clear(), fn.clear(), overlap.clear();
        for (std::size_t k = 0; k < w.wallContacts().size(); ++k) {
            const auto& c = w.wallContacts()[k];
            for (std::size_t s = 0; s < c.size(); ++s) {
                if (c.overlap[s] <= 0.0) continue;
                id.push_back(P.id[c.particle[s]]);
                wall.push_back(std::uint32_t(k));
                f.push_back(c.force[s]);
                n.push_back(c.normal[s]);
                fn.push_back(c.normalForce[s]);
                overlap.push_back(c.overlap[s]);
            }
        }
        auto pw = h5::createGroup(g, "wall_contacts");
        h5::write(pw, "id", id);
        h5::write(pw, "wall", wall);
        h5::write(pw, "force", f);  // on the particle, by the wall
        h5::write(pw, "normal", n); // from the wall to the particle
        h5::write(pw, "normal_force", fn);
        h5::write(pw, "overlap", overlap);
    }

    void writeSeries(std::size_t nw)
    {
        auto g = h5::createGroup(mFile, "timeseries");
        const std::size_t n = mSeries.size();
        std::vector<double> t(n), ke(n), ov(n), top(n), gt(n), wn(n * nw * 3), wt(n * nw * 3), wm(n * nw);
        std::vector<std::uint64_t> step(n), c(n), wc(n);
        for (std::size_t k = 0; k < n; ++k) {
            const Sample& s = mSeries[k];
            t[k] = s.time, ke[k] = s.kineticEnergy, ov[k] = s.maxOverlapRatio, top[k] = s.top;
            gt[k] = s.granularTemperature;
            step[k] = s.step, c[k] = s.contacts, wc[k] = s.wallContacts;
            for (std::size_t w = 0; w < nw && w < s.loads.size(); ++w) {
                for (int d = 0; d < 3; ++d) {
                    wn[(k * nw + w) * 3 + d] = s.loads[w].normal[d];
                    wt[(k * nw + w) * 3 + d] = s.loads[w].tangential[d];
                }
                wm[k * nw + w] = s.loads[w].normalMagnitude;
            }
        }
        h5::write(g, "time", t);
        h5::write(g, "step", step);
        h5::write(g, "kinetic_energy", ke);
        h5::write(g, "contacts", c);
        h5::write(g, "wall_contacts", wc);
        h5::write(g, "max_overlap_ratio", ov);
        h5::write(g, "top", top); // max(z + r): the bed height of the reference study
        h5::write(g, "granular_temperature", gt);
        // Loads received by each wall, rows = samples, cols = wall * 3 + component.
        h5::write(g, "wall_normal_force", wn.data(), n, nw * 3);
        h5::write(g, "wall_tangential_force", wt.data(), n, nw * 3);
        h5::write(g, "wall_normal_magnitude", wm.data(), n, nw);
        writeProbes(g);
    }

    /// Each probe "plugin/quantity" as timeseries/probes/plugin/quantity with its `unit` and
    /// `doc` attributes, NaN before it was declared or first set.
    void writeProbes(hid_t series) const
    {
        if (mProbeSpecs.empty()) return;
        auto root = h5::createGroup(series, "probes");
        std::map<std::string, h5::Handle> groups;
        for (std::size_t p = 0; p < mProbeSpecs.size(); ++p) {
            const std::string& name = mProbeSpecs[p].name;
            const auto slash = name.find('/');
            const std::string group = slash == std::string::npos ? "" : name.substr(0, slash);
            const std::string leaf = slash == std::string::npos ? name : name.substr(slash + 1);
            if (!group.empty() && !groups.count(group)) groups.emplace(group, h5::createGroup(root, group));
            std::vector<double> v(mSeries.size(), std::numeric_limits<double>::quiet_NaN());
            for (std::size_t k = 0; k < mSeries.size(); ++k)
                if (p < mSeries[k].probes.size()) v[k] = mSeries[k].probes[p];
            const hid_t parent = group.empty() ? hid_t(root) : hid_t(groups.at(group));
            h5::write(parent, leaf, v);
            h5::Handle set(h5::check(H5Dopen2(parent, leaf.c_str(), H5P_DEFAULT), "open dataset " + leaf), H5Dclose);
            h5::attribute(set, "unit", mProbeSpecs[p].unit);
            h5::attribute(set, "doc", mProbeSpecs[p].doc);
        }
    }

    /// The sidecar under a temporary name, whole (the caller renames it after the file it
    /// describes), or an error with nothing left behind.
    std::filesystem::path writeXdmfPartial() const
    {
        const std::filesystem::path partial = xdmfPath().string() + ".partial";
        std::ofstream x(partial);
        writeXdmf(x);
        x.close();
        if (!x) {
            std::filesystem::remove(partial);
            throw std::runtime_error("cannot write " + xdmfPath().string() +
                                     " (the disk is full or the folder not writable); the output stays as " +
                                     partialPath().string());
        }
        return partial;
    }
    void writeXdmf(std::ostream& x) const
    {
        const std::string h5name = mPath.filename().string();
        x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
          << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
        for (const auto& s : mSnapshots) {
            const std::string at = h5name + ":/snapshots/" + s.group + "/";
            const std::size_t n = s.particles;
            x << "   <Grid Name=\"" << s.group << "\">\n    <Time Value=\"" << std::setprecision(17) << s.time
              << "\"/>\n"
              << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
              << "    <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"" << n
              << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << at
              << "position</DataItem></Geometry>\n";
            auto attr = [&](const char* name, const char* type, const char* dims, const char* num, int prec) {
                x << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"Node\">"
                  << "<DataItem Dimensions=\"" << n << dims << "\" NumberType=\"" << num << "\" Precision=\"" << prec
                  << "\" Format=\"HDF\">" << at << name << "</DataItem></Attribute>\n";
            };
            attr("radius", "Scalar", "", "Float", 8);
            attr("id", "Scalar", "", "UInt", 4);
            attr("velocity", "Vector", " 3", "Float", 8);
            attr("omega", "Vector", " 3", "Float", 8);
            attr("force", "Vector", " 3", "Float", 8);
            x << "   </Grid>\n";
        }
        x << "  </Grid>\n";
        writeFieldsXdmf(x, h5name);
        x << " </Domain>\n</Xdmf>\n";
    }

    /// One temporal collection per plugin with point fields: vertices at its points.
    void writeFieldsXdmf(std::ostream& x, const std::string& h5name) const
    {
        std::set<std::string> plugins;
        for (const auto& s : mSnapshots)
            for (const auto& f : s.fields) plugins.insert(f.plugin);
        for (const auto& plugin : plugins) {
            x << "  <Grid Name=\"" << plugin << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
            for (const auto& s : mSnapshots)
                for (const auto& f : s.fields) {
                    if (f.plugin != plugin) continue;
                    const std::string at = h5name + ":/snapshots/" + s.group + "/fields/" + plugin + "/";
                    x << "   <Grid Name=\"" << plugin << "_" << s.group << "\">\n    <Time Value=\""
                      << std::setprecision(17) << s.time << "\"/>\n"
                      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << f.points << "\"/>\n"
                      << "    <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"" << f.points
                      << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5name << ":/fields/" << plugin
                      << "/points</DataItem></Geometry>\n";
                    auto attr = [&](const std::string& name, bool vector) {
                        x << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << (vector ? "Vector" : "Scalar")
                          << "\" Center=\"Node\"><DataItem Dimensions=\"" << f.points << (vector ? " 3" : "")
                          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << at << name
                          << "</DataItem></Attribute>\n";
                    };
                    for (const auto& name : f.scalars) attr(name, false);
                    for (const auto& name : f.vectors) attr(name, true);
                    x << "   </Grid>\n";
                }
            x << "  </Grid>\n";
        }
    }

    std::filesystem::path mPath;
    std::string mSceneText;
    double mSnapshotInterval, mSeriesInterval;
    bool mContacts;
    std::int64_t mFieldsEvery;
    std::uint64_t mSnapshotEvery = 1, mSeriesEvery = 1, mLastSnapshotStep = 0, mNextSnapshot = 0, mNextSeries = 0;
    h5::Handle mFile;
    std::vector<Sample> mSeries;
    std::vector<ProbeSpec> mProbeSpecs; ///< the world's declarations at the last sample
    std::vector<SnapshotInfo> mSnapshots;
};

} // namespace

void checkWritable(const std::filesystem::path& path, const std::string& key)
{
    const auto probe = path.string() + ".partial";
    std::FILE* f = std::fopen(probe.c_str(), "ab");
    if (!f)
        throw ParamError(key, "cannot write the output file '" + path.string() +
                                  "' (its folder is missing or not writable)");
    std::fclose(f);
    std::filesystem::remove(probe);
}

void registerHdf5Output(Registry& r)
{
    r.plugins[PluginKind::Output].add(
        {"hdf5",
         "snapshots, contact lists and time series in one HDF5 file with an XDMF sidecar (docs/output.md)",
         {stringParam("file",
                      "output file; the command line's --out wins; default: the scene's name with .h5, "
                      "in the current folder",
                      std::string{}),
          realParam("snapshot_interval", "s", "simulated time between snapshots", 0.05, 0.0, 1e30, true),
          realParam("timeseries_interval", "s", "simulated time between time-series samples", 1e-3, 0.0, 1e30, true),
          boolParam("contacts", "write the contact lists with each snapshot", true),
          intParam("fields_every",
                   "write the plugins' point fields (the fluid's cells) with every n-th snapshot; 0: never", 1, 0,
                   1e9)},
         [](const Params& p, const BuildContext& ctx) -> std::unique_ptr<Plugin> {
             checkWritable(ctx.outputPath, "file");
             return std::make_unique<Hdf5Output>(ctx.outputPath, ctx.sceneText, p.real("snapshot_interval"),
                                                 p.real("timeseries_interval"), p.flag("contacts"),
                                                 p.integer("fields_every"));
         }});
}

} // namespace pellet
