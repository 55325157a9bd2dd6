#include "pellet/analysis/output_file.hpp"
#include "pellet/analysis/profiles.hpp"

#include "pellet/plugins/h5.hpp"

#include <algorithm>
#include <fstream>

namespace pellet::analysis {

struct OutputFile::Handle {
    h5::Handle file;
    // The fluid's cell centres and open volumes, written once in the file: read once.
    std::vector<Vec3> fluidPoints;
    std::vector<double> fluidVolumes;
};

namespace {

bool looksLikeHdf5(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    return in.gcount() == 8 && std::equal(sig, sig + 8, "\x89HDF\r\n\x1a\n");
}

std::vector<std::string> children(hid_t group)
{
    std::vector<std::string> names;
    H5Literate(
        group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
        [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
            static_cast<std::vector<std::string>*>(out)->push_back(name);
            return 0;
        },
        &names);
    return names;
}

} // namespace

OutputFile::OutputFile(const std::filesystem::path& path, Accept accept)
    : mPath(path), mHandle(std::make_unique<Handle>())
{
    const std::string p = path.string();
    if (!std::filesystem::is_regular_file(path)) throw AnalysisError(p + ": no such file");
    if (!looksLikeHdf5(path)) throw AnalysisError(p + ": not an HDF5 file");
    try {
        mHandle->file = h5::openFile(p);
    } catch (const std::runtime_error&) {
        throw AnalysisError(p + ": an HDF5 file that cannot be opened (truncated or corrupt)");
    }
    const hid_t f = mHandle->file;
    if (!h5::exists(f, "pellet") || !h5::exists(f, "snapshots") || !h5::exists(f, "walls"))
        throw AnalysisError(p + ": an HDF5 file, but not a pellet output (no /pellet, /snapshots or /walls)");
    try {
        auto meta = h5::openGroup(f, "pellet");
        const bool complete = H5Aexists(meta, "complete") > 0 && h5::readAttribute<std::uint8_t>(meta, "complete") == 1;
        if (!complete) {
            mStatus = H5Aexists(meta, "status") > 0 ? h5::readStringAttribute(meta, "status") : "";
            if (accept == Accept::Completed || (mStatus != "interrupted" && mStatus != "failed"))
                throw AnalysisError(p + ": a pellet output of a run that did not complete" +
                                    (mStatus == "interrupted" || mStatus == "failed"
                                         ? " (" + mStatus + "; --partial analyses it up to where it stopped)"
                                         : " (killed before pellet could close it)"));
        }
        auto scene = h5::openGroup(f, "scene");
        // A dataset; outputs written before the scene text outgrew attributes hold an attribute.
        mSceneText = H5Lexists(scene, "text", H5P_DEFAULT) > 0 ? h5::readText(scene, "text")
                                                               : h5::readStringAttribute(scene, "text");
        auto snaps = h5::openGroup(f, "snapshots");
        mSnapshots = children(snaps);
        if (mSnapshots.empty()) throw AnalysisError(p + ": a pellet output without snapshots");
        auto walls = h5::openGroup(f, "walls");
        const auto count = h5::readAttribute<std::uint64_t>(walls, "count");
        for (std::uint64_t k = 0; k < count; ++k) {
            auto g = h5::openGroup(walls, std::to_string(k));
            WallInfo w;
            w.type = h5::readStringAttribute(g, "type");
            if (w.type == "plane") {
                w.point = h5::readVec3Attribute(g, "point");
                w.normal = h5::readVec3Attribute(g, "normal");
            } else if (w.type == "cylinder") {
                w.axisPoint = h5::readVec3Attribute(g, "axis_point");
                w.axis = h5::readVec3Attribute(g, "axis");
                w.radius = h5::readAttribute<double>(g, "radius");
            }
            mWalls.push_back(w);
        }
        auto ts = h5::openGroup(f, "timeseries");
        mSeries.time = h5::read<double>(ts, "time");
        const std::size_t nw = mWalls.size(), n = mSeries.time.size();
        if (nw > 0) {
            const auto wn = h5::read<double>(ts, "wall_normal_force", 3 * nw);
            const auto wt = h5::read<double>(ts, "wall_tangential_force", 3 * nw);
            const auto wm = h5::read<double>(ts, "wall_normal_magnitude", nw);
            if (wn.size() != 3 * nw * n || wm.size() != nw * n)
                throw AnalysisError(p + ": time series of different lengths");
            for (std::size_t k = 0; k < n; ++k) {
                mSeries.normal.emplace_back();
                mSeries.tangential.emplace_back();
                mSeries.normalMagnitude.emplace_back();
                for (std::size_t w = 0; w < nw; ++w) {
                    const std::size_t o = (k * nw + w) * 3;
                    mSeries.normal.back().push_back({wn[o], wn[o + 1], wn[o + 2]});
                    mSeries.tangential.back().push_back({wt[o], wt[o + 1], wt[o + 2]});
                    mSeries.normalMagnitude.back().push_back(wm[k * nw + w]);
                }
            }
        }
    } catch (const AnalysisError&) {
        throw;
    } catch (const std::runtime_error& e) {
        throw AnalysisError(p + ": a damaged pellet output (" + e.what() + ")");
    }
}

OutputFile::~OutputFile() = default;
OutputFile::OutputFile(OutputFile&&) noexcept = default;

Snapshot OutputFile::snapshot(std::size_t k) const
{
    try {
        auto g = h5::openGroup(h5::openGroup(mHandle->file, "snapshots"), mSnapshots.at(k));
        Snapshot s;
        s.time = h5::readAttribute<double>(g, "time");
        s.step = h5::readAttribute<std::uint64_t>(g, "step");
        s.id = h5::read<std::uint32_t>(g, "id");
        s.position = h5::readVec3(g, "position");
        s.velocity = h5::readVec3(g, "velocity");
        s.radius = h5::read<double>(g, "radius");
        s.mass = h5::read<double>(g, "mass");
        const std::size_t n = s.id.size();
        if (s.position.size() != n || s.velocity.size() != n || s.radius.size() != n || s.mass.size() != n)
            throw AnalysisError(mPath.string() + ": snapshot " + mSnapshots[k] + " has columns of different lengths");
        return s;
    } catch (const AnalysisError&) {
        throw;
    } catch (const std::exception& e) {
        throw AnalysisError(mPath.string() + ": snapshot " + std::to_string(k) + " is damaged (" + e.what() + ")");
    }
}

Contacts OutputFile::contacts(std::size_t k) const
{
    Contacts c;
    try {
        auto g = h5::openGroup(h5::openGroup(mHandle->file, "snapshots"), mSnapshots.at(k));
        if (!h5::exists(g, "contacts")) return c;
        auto pp = h5::openGroup(g, "contacts");
        c.idA = h5::read<std::uint32_t>(pp, "id_a");
        c.idB = h5::read<std::uint32_t>(pp, "id_b");
        c.force = h5::readVec3(pp, "force");
        auto pw = h5::openGroup(g, "wall_contacts");
        c.wallId = h5::read<std::uint32_t>(pw, "id");
        c.wall = h5::read<std::uint32_t>(pw, "wall");
        c.wallForce = h5::readVec3(pw, "force");
        if (c.idB.size() != c.idA.size() || c.force.size() != c.idA.size() || c.wall.size() != c.wallId.size() ||
            c.wallForce.size() != c.wallId.size())
            throw AnalysisError(mPath.string() + ": contact lists of different lengths");
    } catch (const AnalysisError&) {
        throw;
    } catch (const std::exception& e) {
        throw AnalysisError(mPath.string() + ": the contacts of snapshot " + std::to_string(k) + " are damaged (" +
                            e.what() + ")");
    }
    return c;
}

std::vector<double> OutputFile::series(const std::string& name) const
{
    try {
        auto ts = h5::openGroup(mHandle->file, "timeseries");
        if (H5Lexists(ts, name.c_str(), H5P_DEFAULT) <= 0) return {};
        auto v = h5::read<double>(ts, name);
        if (v.size() != mSeries.time.size())
            throw AnalysisError(mPath.string() + ": time series " + name + " has " + std::to_string(v.size()) +
                                " samples for " + std::to_string(mSeries.time.size()) + " times");
        return v;
    } catch (const AnalysisError&) {
        throw;
    } catch (const std::exception& e) {
        throw AnalysisError(mPath.string() + ": time series " + name + " is damaged (" + e.what() + ")");
    }
}

bool OutputFile::fluidFields(std::size_t k, FluidSnapshot& out) const
{
    try {
        const hid_t f = mHandle->file;
        auto g = h5::openGroup(h5::openGroup(f, "snapshots"), mSnapshots.at(k));
        if (H5Lexists(g, "fields/fluid", H5P_DEFAULT) <= 0 || !h5::exists(f, "fields")) return false;
        if (mHandle->fluidPoints.empty()) {
            auto fixed = h5::openGroup(h5::openGroup(f, "fields"), "fluid");
            mHandle->fluidPoints = h5::readVec3(fixed, "points");
            mHandle->fluidVolumes = h5::read<double>(fixed, "point_volume");
        }
        auto at = h5::openGroup(h5::openGroup(g, "fields"), "fluid");
        out.point = mHandle->fluidPoints;
        out.volume = mHandle->fluidVolumes;
        out.voidFraction = h5::read<double>(at, "void_fraction");
        out.velocity = h5::readVec3(at, "velocity");
        const std::size_t n = out.point.size();
        if (out.volume.size() != n || out.voidFraction.size() != n || out.velocity.size() != n)
            throw AnalysisError(mPath.string() + ": the fluid fields of snapshot " + mSnapshots[k] +
                                " have columns of different lengths");
        return true;
    } catch (const AnalysisError&) {
        throw;
    } catch (const std::exception& e) {
        throw AnalysisError(mPath.string() + ": the fluid fields of snapshot " + std::to_string(k) + " are damaged (" +
                            e.what() + ")");
    }
}

} // namespace pellet::analysis
