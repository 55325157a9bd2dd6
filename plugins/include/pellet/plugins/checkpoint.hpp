#pragma once
/// @file checkpoint.hpp
/// The whole state of a world in one HDF5 file: particle columns in their current order, the
/// neighbour list's reference positions, the contact history of every touching pair and
/// wall, time, step and stage. Restoring it and running on is bitwise identical to a run that
/// was never interrupted (see World::initializeFromCheckpoint).

#include "pellet/engine/world.hpp"

#include <filesystem>

namespace pellet {

/// Writes atomically: to a temporary file that is renamed over `path` when complete, so a
/// killed run keeps its last good checkpoint.
void writeCheckpoint(const World& world, const std::filesystem::path& path);
/// What a checkpoint holds beyond the particle columns: what the neighbour list needs to be
/// rebuilt exactly as it was (World::initializeFromCheckpoint).
struct RestoredState {
    double dt = 0.0;
    std::vector<Vec3> referencePositions;
    std::vector<SavedContact> contacts;
    std::uint64_t neighborBuilds = 0;
};

/// Restores particles, time, step, stage and wall histories into a world built from the same
/// scene (materials, walls, contact model). Throws std::runtime_error with the reason on a bad
/// file. Then set the skin and dt and call
/// world.initializeFromCheckpoint(r.referencePositions, r.contacts, r.neighborBuilds).
RestoredState readCheckpoint(World& world, const std::filesystem::path& path);

} // namespace pellet
