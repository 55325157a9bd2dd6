#pragma once
/// @file world.hpp
/// The world: particles, materials, walls, the contact model and its state, the active
/// plugins, and one time step (see docs/ARCHITECTURE.md, "One time step").

#include "pellet/engine/contact_model.hpp"
#include "pellet/engine/contacts.hpp"
#include "pellet/engine/material.hpp"
#include "pellet/engine/particle_store.hpp"
#include "pellet/engine/periodic.hpp"
#include "pellet/engine/plugin.hpp"
#include "pellet/engine/probes.hpp"
#include "pellet/engine/walls.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pellet {

struct EngineSettings {
    double dt = 0.0;          ///< time step [s]
    double skin = 0.0;        ///< Verlet skin [m]
    int reorderInterval = 20; ///< reorder along a Morton curve every this many list builds (0: never)
    Periodic periodic;        ///< periodic axes of the box (none by default)
};

/// Wall-clock time spent in each phase of the step, in ticks of the cheapest steady clock (the
/// CPU's time-stamp counter: about 10 ns a read here against 25 ns for steady_clock, which at
/// eight reads a step was 7 % of a 100-particle step).
struct Profile {
    /// Plugins: body forces, the fluid's forces and solve; Output: plugins that write files.
    enum Phase { Neighbors, Contacts, Walls, Integrate, Plugins, Output, Count };
    std::array<std::uint64_t, Count> ticks{};
    double seconds(int phase) const { return double(ticks[std::size_t(phase)]) * secondsPerTick(); }
    static std::uint64_t now();
    static double secondsPerTick(); ///< calibrated once per process against steady_clock
    std::uint64_t neighborBuilds = 0;
    static const char* phaseName(int p);
};

/// Where the run is in its list of stages (saved in checkpoints).
struct RunState {
    std::size_t stage = 0;
    std::uint64_t stageStartStep = 0; ///< step at which the current stage began
};

/// What a run adds per particle to the process as loaded, an upper bound (pellet check's memory
/// estimate and the insertions' refusal of counts the machine cannot hold): the store's columns
/// (ParticleStore::bytesPerParticle), its cells' and list's entries (about 41 B), its listed pairs
/// (at most about 4 a particle in a dense bed, about 180 B each), 16 B of wall-load and probe
/// scratch, and with an output a snapshot's share of the contact table (72 B a touching pair).
inline double runBytesPerParticle(const ParticleStore& P, bool withOutput)
{
    return double(P.bytesPerParticle()) + 41.0 + 4.0 * 180.0 + 16.0 + (withOutput ? 4.0 * 72.0 : 0.0);
}

class World {
public:
    World();
    ~World();
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    ParticleStore particles;
    MaterialTable materials;
    std::vector<std::unique_ptr<Wall>> walls;
    ContactModel contactModel;
    EngineSettings settings;
    std::vector<std::unique_ptr<Plugin>> plugins;

    double time = 0.0;
    std::uint64_t step = 0;
    RunState run;
    Profile profile;
    /// Scalars that plugins publish (a fluid's pressure drop, say) and outputs record in their
    /// time series, each declared with its unit.
    Probes probes;
    /// The part of the world a plugin's per-step hooks see.
    StepView stepView() { return {particles, time, step, settings, probes}; }

    /// Prepares the contact tables, builds the neighbour list and computes the forces of the
    /// current state, so that the first step can start. Call after particles are in place.
    void initialize();
    /// Like initialize(), but for a state restored from a checkpoint: the list is rebuilt from
    /// the saved reference positions, the saved contact history is put back on it, and the saved
    /// forces are kept, so the continuation is bitwise identical to an uninterrupted run.
    void initializeFromCheckpoint(std::vector<Vec3> referencePositions, const std::vector<SavedContact>& saved,
                                  std::uint64_t neighborBuilds);
    /// Advances one time step, its phases in this order (world.cpp; docs/ARCHITECTURE.md):
    ///  1. first half kick and drift (integration.cpp), the forces zeroed as they are used up;
    ///  2. the walls move;
    ///  3. the neighbour list rebuilt if a particle moved half the skin (neighbors.cpp);
    ///  4. the forces: plugins before the contacts (body forces), the pair and wall kernels
    ///     (contact_forces.cpp), plugins after them (the fluid's forces);
    ///  5. second half kick (integration.cpp), time and step advanced;
    ///  6. the plugins' afterStep (the fluid step) and record (outputs, checkpoints).
    /// Returns false (and sets failure()) when the step blew up: the state became non-finite, or
    /// a sphere passed through another or a wall (overlap above half the smaller diameter). The
    /// state is then that of the failed step; plugins do not see it.
    bool advance();

    const std::optional<std::string>& failure() const { return mFailure; }
    /// Whether a plugin caused the failure (it threw StepFailure, or its explainFailure() holds
    /// its forces responsible): a shorter DEM step would not help.
    bool failureFromPlugin() const { return mFailureFromPlugin; }

    // Read access to contacts, for outputs and analyses.
    const PairList& pairs() const { return mPairs; }
    const std::vector<WallContactColumn>& wallContacts() const { return mWallContacts; }
    const std::vector<WallLoad>& wallLoads() const { return mWallLoads; }
    std::vector<SavedContact> savedContacts() const;
    /// The tangential/rolling history of each particle with one wall, for a checkpoint's restore
    /// to fill before initializeFromCheckpoint().
    std::vector<ContactHistory>& wallContactHistory(std::size_t wall);

    double kineticEnergy() const; ///< translational + rotational [J]
    Vec3 momentum() const;        ///< [kg m/s]
    Vec3 angularMomentum() const; ///< about the origin, orbital + spin [kg m^2/s]
    std::size_t touchingPairs() const;
    double maxOverlapRatio() const; ///< max over touching pairs and walls of delta / d_min
    /// FNV-1a hash of position, velocity and spin, in stable-id order.
    std::uint64_t stateHash() const;
    /// A sentence on the worst contact, for failure messages and stability tables.
    std::string diagnose() const;

private:
    void prepareContactTables();
    void rebuildNeighbors(bool allowReorder);
    void reorder();
    void buildPairList();
    void restoreHistory(const std::vector<SavedContact>& saved);
    /// Sums the forces and torques of the current state onto zero ones: the first half kick
    /// zeroes them as it uses them up, initialize() before the first evaluation.
    void computeForces();
    /// Both return false when the state stopped being finite.
    bool firstHalfKick(double& maxDisplacement2);
    bool secondHalfKick();
    /// Sets failure() for a state that stopped being finite or a sphere passing through.
    bool stepFailed(bool finite);
    /// Charges the time since the last lap to a phase.
    void lap(Profile::Phase phase)
    {
        const std::uint64_t t = Profile::now();
        profile.ticks[phase] += t - mLapStart;
        mLapStart = t;
    }

    PairList mPairs;
    std::vector<WallContactColumn> mWallContacts;
    std::vector<std::vector<ContactHistory>> mRestoredWallHistory; ///< per particle, until initializeFromCheckpoint
    std::vector<WallLoad> mWallLoads;
    struct Kernels;
    std::unique_ptr<Kernels> mKernels; // the contact coefficient table and dispatch
    std::optional<std::string> mFailure;
    bool mFailureFromPlugin = false;
    std::atomic<bool> mPassedThrough{false}; // set by the contact kernels: the step blew up
    std::uint64_t mLapStart = 0;
};

} // namespace pellet
