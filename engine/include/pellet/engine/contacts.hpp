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

/// Contacts of the particles with one wall, one slot per candidate: the particles that may
/// touch the wall before the next list build (within r + skin of it at the build, or touching
/// it then), in ascending index order, or every particle once the wall has moved since the
/// build. A slot's state carries over by particle when the slots change. Only the particles
/// near a wall cost memory (a column per particle was 120 B a particle and wall).
struct WallContactColumn {
    std::vector<std::uint32_t> particle; ///< the particle of each slot, ascending
    std::vector<ContactHistory> history;
    std::vector<Vec3> force;         ///< on the particle [N]
    std::vector<double> overlap;     ///< <= 0 when not touching
    std::vector<double> normalForce; ///< signed F_n [N]
    std::vector<Vec3> normal;        ///< unit normal from the wall to the particle
    Vec3 displacementAtBuild;        ///< the wall's displacement when the slots were chosen
    bool everyParticle = false;      ///< a slot for each particle (the wall moved since the build)

    std::size_t size() const { return particle.size(); }
    /// Appends a slot for particle i (above the last one's) with its history and the overlap of
    /// its last evaluation; the force, normal force and normal are the next evaluation's to
    /// fill, which comes before anything reads them.
    void add(std::uint32_t i, const ContactHistory& h = {}, double lastOverlap = 0.0)
    {
        particle.push_back(i);
        history.push_back(h);
        force.push_back({});
        overlap.push_back(lastOverlap);
        normalForce.push_back(0.0);
        normal.push_back({});
    }
    /// New slots for the particles 0..n-1 that `wanted` selects and for those touching the
    /// wall now, whose state carries over (an open contact's state is zero).
    template <class Wanted> void reslot(std::size_t n, Wanted&& wanted);
    /// Follows a reordering of the particles (new index k was newToOld[k]).
    void permute(std::span<const std::uint32_t> newToOld);
};

template <class Wanted> void WallContactColumn::reslot(std::size_t n, Wanted&& wanted)
{
    constexpr std::uint32_t kNone = UINT32_MAX;
    std::vector<std::uint32_t> slotOf(n, kNone);
    for (std::size_t s = 0; s < particle.size(); ++s) slotOf[particle[s]] = std::uint32_t(s);
    WallContactColumn next;
    next.displacementAtBuild = displacementAtBuild;
    for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t s = slotOf[i];
        if (s != kNone && overlap[s] != 0.0)
            next.add(i, history[s], overlap[s]);
        else if (wanted(i))
            next.add(i);
    }
    *this = std::move(next);
}

/// The load one wall receives from the particles (the reaction to the forces it applies).
struct WallLoad {
    Vec3 normal;                  ///< sum of the normal parts [N]
    Vec3 tangential;              ///< sum of the tangential parts [N]
    double normalMagnitude = 0.0; ///< sum of |F_n| [N] (for a cylinder, the total radial push)
    std::uint32_t contacts = 0;
    Vec3 total() const { return normal + tangential; }
};

} // namespace pellet
