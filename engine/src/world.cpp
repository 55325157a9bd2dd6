#include "pellet/engine/world.hpp"

#include "world_kernels.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace pellet {

std::uint64_t Profile::now()
{
#if defined(__x86_64__)
    return __rdtsc(); // invariant on the machines pellet runs on (constant_tsc, nonstop_tsc)
#else
    return std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

double Profile::secondsPerTick()
{
    static const double perTick = [] {
        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        const std::uint64_t k0 = now();
        while (Clock::now() - t0 < std::chrono::milliseconds(2)) {
        }
        const std::uint64_t k1 = now();
        return std::chrono::duration<double>(Clock::now() - t0).count() / double(k1 - k0);
    }();
    return perTick;
}

const char* Profile::phaseName(int p)
{
    static const char* names[] = {"neighbors", "contacts", "walls", "integrate", "plugins", "output"};
    return names[p];
}

void WallContactColumn::permute(std::span<const std::uint32_t> newToOld)
{
    std::vector<std::uint32_t> newOf(newToOld.size());
    for (std::size_t k = 0; k < newToOld.size(); ++k) newOf[newToOld[k]] = std::uint32_t(k);
    for (auto& i : particle) i = newOf[i];
    std::vector<std::uint32_t> order(particle.size()); // the slots in the particles' new order
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return particle[a] < particle[b]; });
    WallContactColumn next;
    next.displacementAtBuild = displacementAtBuild;
    next.everyParticle = everyParticle;
    for (const std::uint32_t s : order) next.add(particle[s], history[s], overlap[s]);
    *this = std::move(next);
}

World::World() : mKernels(std::make_unique<Kernels>()) {}
World::~World() = default;

void World::prepareContactTables()
{
    mKernels->coeff = CoefficientTable(materials, contactModel);
    mWallContacts.assign(walls.size(), {});
    mWallLoads.assign(walls.size(), {});
}

void World::initialize()
{
    prepareContactTables();
    rebuildNeighbors(true);
    std::fill(particles.force.begin(), particles.force.end(), Vec3{});
    std::fill(particles.torque.begin(), particles.torque.end(), Vec3{});
    mLapStart = Profile::now(); // computeForces laps from here
    computeForces();
}

void World::initializeFromCheckpoint(std::vector<Vec3> referencePositions, const std::vector<SavedContact>& saved,
                                     std::uint64_t neighborBuilds)
{
    prepareContactTables();
    // Wall histories were restored by the caller into wallContactHistory(): the contacts that
    // were touching (evaluated: a stiffness) get slots, marked touching so that the list build
    // keeps them and they are cleared when they open.
    for (std::size_t w = 0; w < mRestoredWallHistory.size() && w < mWallContacts.size(); ++w) {
        const auto& restored = mRestoredWallHistory[w];
        if (restored.size() != particles.size()) continue;
        for (std::uint32_t i = 0; i < restored.size(); ++i)
            if (restored[i].stiffness > 0.0) mWallContacts[w].add(i, restored[i], std::numeric_limits<double>::min());
    }
    mRestoredWallHistory.clear();
    mPairs.referencePosition = std::move(referencePositions);
    buildPairList();
    restoreHistory(saved);
    profile.neighborBuilds = neighborBuilds;
}

std::vector<ContactHistory>& World::wallContactHistory(std::size_t wall)
{
    if (mRestoredWallHistory.size() != walls.size()) mRestoredWallHistory.resize(walls.size());
    mRestoredWallHistory[wall].resize(particles.size());
    return mRestoredWallHistory[wall];
}
bool World::stepFailed(bool finite)
{
    mFailure = std::string(finite ? "a particle is passing through another or through a wall (overlap above half "
                                    "the smaller diameter)"
                                  : "the state became non-finite") +
               " at step " + std::to_string(step) + " (t = " + std::to_string(time) + " s): " + diagnose();
    for (const auto& p : plugins)
        if (const auto account = p->explainFailure()) {
            *mFailure += "; " + *account;
            mFailureFromPlugin = true;
        }
    return false;
}

bool World::advance()
{
    mLapStart = Profile::now();
    double maxDisplacement2 = 0.0;
    if (!firstHalfKick(maxDisplacement2)) return stepFailed(false);
    for (auto& wall : walls) wall->move(settings.dt);
    lap(Profile::Integrate);
    const double halfSkin = 0.5 * settings.skin;
    if (maxDisplacement2 > halfSkin * halfSkin) {
        rebuildNeighbors(true);
        lap(Profile::Neighbors);
    }

    try {
        computeForces();
    } catch (const StepFailure& e) {
        mFailure = std::string("step ") + std::to_string(step + 1) + ": " + e.what();
        mFailureFromPlugin = true;
        return false;
    }

    const bool finite = secondHalfKick();
    lap(Profile::Integrate);
    time += settings.dt;
    ++step;
    if (!finite || mPassedThrough) return stepFailed(finite);
    try {
        StepView view = stepView();
        for (auto& p : plugins) {
            p->afterStep(view);
            p->record(*this);
            lap(p->writesOutput() ? Profile::Output : Profile::Plugins);
        }
    } catch (const StepFailure& e) {
        mFailure = "step " + std::to_string(step) + " (t = " + std::to_string(time) + " s): " + e.what();
        mFailureFromPlugin = true;
        return false;
    }
    return true;
}
} // namespace pellet
