#pragma once
/// @file output_file.hpp
/// Reads a pellet output file (docs/output.md) for the analyses: snapshots, walls, the time
/// series. A file that is not HDF5, not pellet's, or not complete gives an AnalysisError that
/// says which.

#include "pellet/engine/vec3.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace pellet::analysis {

struct AnalysisError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Snapshot {
    double time = 0.0;
    std::uint64_t step = 0;
    std::vector<std::uint32_t> id;
    std::vector<Vec3> position, velocity;
    std::vector<double> radius, mass;
};

/// The contact lists of a snapshot (docs/output.md).
struct Contacts {
    std::vector<std::uint32_t> idA, idB;     ///< particle pairs
    std::vector<Vec3> force;                 ///< on a by b [N]
    std::vector<std::uint32_t> wallId, wall; ///< particle-wall contacts: particle id, wall index
    std::vector<Vec3> wallForce;             ///< on the particle by the wall [N]
};

struct WallInfo {
    std::string type;     ///< "plane" or "cylinder"
    Vec3 point, normal;   ///< plane
    Vec3 axisPoint, axis; ///< cylinder
    double radius = 0.0;  ///< cylinder
};

/// Loads received by each wall over time (docs/output.md): per sample and wall, the normal and
/// tangential parts of the load [N] and the sum of the signed normal forces [N].
struct WallSeries {
    std::vector<double> time;
    std::vector<std::vector<Vec3>> normal, tangential; ///< [sample][wall]
    std::vector<std::vector<double>> normalMagnitude;  ///< [sample][wall]
};

class OutputFile {
public:
    /// Which files open: only a completed run's, or also one that pellet closed after an
    /// interruption or a failure (its status attribute says which), whose snapshots end where
    /// the run stopped. A file pellet could not close (killed) opens neither way.
    enum class Accept { Completed, Closed };
    explicit OutputFile(const std::filesystem::path& path, Accept accept = Accept::Completed);
    ~OutputFile();
    OutputFile(OutputFile&&) noexcept;

    const std::filesystem::path& path() const { return mPath; }
    std::size_t snapshotCount() const { return mSnapshots.size(); }
    Snapshot snapshot(std::size_t k) const;
    /// Empty when the output was written without contact lists.
    Contacts contacts(std::size_t k) const;
    const std::vector<WallInfo>& walls() const { return mWalls; }
    const WallSeries& wallSeries() const { return mSeries; }
    const std::string& sceneText() const { return mSceneText; }
    /// "completed", "interrupted" or "failed".
    const std::string& status() const { return mStatus; }
    /// A column of /timeseries (e.g. "probes/fluid/pressure_drop"), one value per sample of
    /// wallSeries().time; empty when the file has none.
    std::vector<double> series(const std::string& name) const;
    /// The fluid's cells at snapshot k; false when that snapshot carries no fluid fields.
    bool fluidFields(std::size_t k, struct FluidSnapshot& out) const;

private:
    std::filesystem::path mPath;
    std::vector<std::string> mSnapshots;
    std::vector<WallInfo> mWalls;
    WallSeries mSeries;
    std::string mSceneText;
    std::string mStatus = "completed";
    struct Handle;
    std::unique_ptr<Handle> mHandle;
};

} // namespace pellet::analysis
