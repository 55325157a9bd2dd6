#pragma once
/// @file contacts.hpp
/// The Verlet list of candidate pairs and the contact state kept on it.
///
/// Pairs are stored once (half list), grouped by their first particle i (CSR: pairs of i are
/// offset[i] .. offset[i+1], partner j > i by index). Each step the contact kernel evaluates
/// the pairs of each first member in parallel, sums them onto that particle in list order and
/// stores the force and the second member's torque per pair; a second parallel pass sums, for
/// each particle, its pairs as second member (through the transposed index), always in the
/// same order. No particle is
/// written by two threads and the sum order never depends on scheduling, so the result is
/// bitwise identical for any thread count, without atomics.
///
/// The history of a contact (tangential and rolling springs) lives on its pair. When the list
/// is rebuilt, or the particles are reordered, it is carried over by the stable ids of the two
/// particles (canonical orientation: lower id first, so a pair that swaps its members gets its
/// history negated).

#include "pellet/engine/contact_model.hpp"
#include "pellet/engine/particle_store.hpp"

#include <cstdint>
#include <vector>

namespace pellet {

/// Contact history of a touching pair, keyed by stable ids (idA < idB), as kept across
/// rebuilds and written to checkpoints.
struct SavedContact {
    ParticleId idA, idB;
    ContactHistory history; ///< oriented as "A relative to B"
};

struct PairList {
    // Topology (rebuilt when the skin is exceeded).
    std::vector<std::uint32_t> offset;    ///< N + 1
    std::vector<std::uint32_t> partner;   ///< j of each pair
    std::vector<std::uint32_t> first;     ///< i of each pair (the kernel scans pairs, not particles)
    std::vector<std::uint32_t> revOffset; ///< N + 1: pairs in which a particle is the second member
    std::vector<std::uint32_t> revPair;   ///< pair indices, ordered
    std::vector<Vec3> referencePosition;  ///< positions at the last build
    // State carried by each pair.
    std::vector<ContactHistory> history;
    // Results of the last force evaluation.
    std::vector<Vec3> force;         ///< on the first member [N]
    std::vector<Vec3> torqueSecond;  ///< on the second member [N m] (the first's is summed at once)
    std::vector<double> overlap;     ///< delta [m]; <= 0 when not touching
    std::vector<double> normalForce; ///< signed F_n [N], 0 when not touching

    std::size_t pairCount() const { return partner.size(); }
};

/// Contacts of the particles with one wall: one entry per particle (most are empty).
struct WallContactColumn {
    std::vector<ContactHistory> history;
    std::vector<Vec3> force;         ///< on the particle [N]
    std::vector<double> overlap;     ///< <= 0 when not touching
    std::vector<double> normalForce; ///< signed F_n [N]
    std::vector<Vec3> normal;        ///< unit normal from the wall to the particle
    /// Particles that may touch the wall before the next list build (within r + skin of it at the
    /// build), and the wall's displacement then: a wall that has moved since is checked against all.
    std::vector<std::uint32_t> candidates;
    Vec3 displacementAtBuild;

    void resize(std::size_t n);
    void permute(std::span<const std::uint32_t> newToOld);
};

/// The load one wall receives from the particles (the reaction to the forces it applies).
struct WallLoad {
    Vec3 normal;                  ///< sum of the normal parts [N]
    Vec3 tangential;              ///< sum of the tangential parts [N]
    double normalMagnitude = 0.0; ///< sum of |F_n| [N] (for a cylinder, the total radial push)
    std::uint32_t contacts = 0;
    Vec3 total() const { return normal + tangential; }
};

} // namespace pellet
