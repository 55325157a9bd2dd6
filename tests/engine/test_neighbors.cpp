// The Verlet list against a brute-force all-pairs search on random polydisperse packings
// (size ratio 10), after rebuilds and reordering along the Morton curve.

#include "support.hpp"

#include "pellet/engine/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

using namespace pellet;

namespace {

using PairSet = std::set<std::pair<ParticleId, ParticleId>>;

PairSet listed(const World& w)
{
    PairSet s;
    const auto& L = w.pairs();
    const auto& id = w.particles.id;
    for (std::size_t i = 0; i + 1 < L.offset.size(); ++i)
        for (auto p = L.offset[i]; p < L.offset[i + 1]; ++p) s.insert(std::minmax(id[i], id[L.partner[p]]));
    return s;
}

PairSet bruteForce(const World& w, const std::vector<Vec3>& x, double extra)
{
    PairSet s;
    const auto& P = w.particles;
    for (std::size_t i = 0; i < P.size(); ++i)
        for (std::size_t j = i + 1; j < P.size(); ++j) {
            const double cut = P.radius[i] + P.radius[j] + extra;
            if (norm2(x[i] - x[j]) < cut * cut) s.insert(std::minmax(P.id[i], P.id[j]));
        }
    return s;
}

PairSet touching(const World& w)
{
    PairSet s;
    const auto& L = w.pairs();
    for (std::size_t i = 0; i + 1 < L.offset.size(); ++i)
        for (auto p = L.offset[i]; p < L.offset[i + 1]; ++p)
            if (L.overlap[p] > 0.0) s.insert(std::minmax(w.particles.id[i], w.particles.id[L.partner[p]]));
    return s;
}

/// A random polydisperse gas: radii log-uniform over a factor `ratio`, no overlaps.
void randomGas(World& w, std::size_t n, double ratio, std::uint32_t seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double rmin = 1e-3, box = 0.16; // solid fraction about 0.1
    for (std::size_t k = 0; k < n; ++k) {
        const double r = rmin * std::pow(ratio, u(rng));
        Vec3 x;
        bool free = false;
        while (!free) {
            x = {box * u(rng), box * u(rng), box * u(rng)};
            free = true;
            for (std::size_t j = 0; j < w.particles.size() && free; ++j)
                free = norm(x - w.particles.position[j]) > r + w.particles.radius[j];
        }
        w.particles.add({x, {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}, {}, r, 2500, 0, kFlagNone});
    }
}

} // namespace

TEST(NeighborList, EqualsBruteForceAfterRebuildsAndReordering)
{
    for (std::uint32_t seed : {1u, 2u, 3u}) {
        World w;
        test::oneMaterial(w, 1e7, 0.3, 2500, 0.5, 0.5);
        randomGas(w, 600, 10.0, seed);
        w.settings.skin = 0.4e-3;
        w.settings.reorderInterval = 1; // reorder at every build
        w.settings.dt = 2e-5;
        w.initialize();
        ASSERT_EQ(listed(w), bruteForce(w, w.pairs().referencePosition, w.settings.skin));
        const auto buildsBefore = w.profile.neighborBuilds;
        for (int step = 0; step < 400; ++step) {
            ASSERT_TRUE(w.advance());
            // Every touching pair (brute force, current positions) is found and evaluated.
            ASSERT_EQ(touching(w), bruteForce(w, w.particles.position, 0.0)) << "step " << step;
        }
        EXPECT_GT(w.profile.neighborBuilds, buildsBefore + 3); // rebuilt and reordered several times
        EXPECT_EQ(listed(w), bruteForce(w, w.pairs().referencePosition, w.settings.skin));
    }
}

TEST(NeighborList, HistoryOfASlidingContactSurvivesForcedRebuilds)
{
    // A sphere sliding on another under a constant push keeps its tangential spring whether
    // the list is rebuilt often (small skin) or rarely (large skin): same trajectory.
    auto run = [](double skin) {
        World w;
        test::oneMaterial(w, 1e7, 0.3, 2500, 0.5, 0.3);
        const double r = 1e-3;
        w.particles.add({{0, 0, 0}, {}, {}, r, 2500, 0, kFlagFixed});
        w.particles.add({{0, 0, 2 * r - 1e-5}, {0.05, 0, 0}, {}, r, 2500, 0, kFlagNone});
        w.settings.skin = skin;
        w.settings.reorderInterval = 1;
        w.settings.dt = 1e-6;
        w.initialize();
        for (int k = 0; k < 400; ++k) w.advance();
        return std::pair{w.particles.position[w.particles.indexById()[1]], w.profile.neighborBuilds};
    };
    const auto [xFew, buildsFew] = run(5e-4);
    const auto [xMany, buildsMany] = run(1e-7);
    EXPECT_GT(buildsMany, 50u);
    EXPECT_LT(buildsFew, 3u);
    EXPECT_EQ(xFew, xMany); // bitwise: the history is carried, not restarted
}
