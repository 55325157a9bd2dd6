// The Verlet list against a brute-force all-pairs search on random polydisperse packings
// (size ratio 10), after rebuilds and reordering along the Morton curve.

#include "support.hpp"

#include "pellet/engine/walls.hpp"
#include "pellet/engine/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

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
void randomGas(World& w, std::size_t n, double ratio, std::uint32_t seed, const Periodic& periodic = {})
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
                free = norm(periodic.image(x - w.particles.position[j])) > r + w.particles.radius[j];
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

TEST(NeighborList, HistoryOfASlidingWallContactSurvivesRebuildsAndReorders)
{
    // A sphere sliding along a plane wall keeps its tangential spring with the wall whether the
    // list (and the wall's slots) is rebuilt often or rarely, while fast spheres above it cross
    // cells, so that the Morton reorders move it to other indices: same trajectory, bitwise.
    auto run = [](double skin) {
        World w;
        test::oneMaterial(w, 1e7, 0.3, 2500, 0.5, 0.3);
        const double r = 1e-3;
        for (int k = 0; k < 24; ++k) { // in no spatial order, moving in x and y at 10 m/s
            const double x = 0.003 * double((k * 7) % 24), y = 0.003 * double(k % 5);
            const Vec3 v = k % 2 ? Vec3{10.0, 0, 0} : Vec3{0, -10.0, 0};
            w.particles.add({{x, y, 0.01}, v, {}, r, 2500, 0, kFlagNone});
        }
        const ParticleId slider = w.particles.add({{0.03, 0.01, r - 1e-5}, {0.05, 0, 0}, {}, r, 2500, 0, kFlagNone});
        w.walls.push_back(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, std::uint16_t(0)));
        w.settings.skin = skin;
        w.settings.reorderInterval = 1;
        w.settings.dt = 1e-6;
        w.initialize();
        // Index changes of the slider while its contact with the wall is open before and after.
        auto wallSlot = [&](std::uint32_t i) {
            const WallContactColumn& c = w.wallContacts()[0];
            for (std::size_t s = 0; s < c.size(); ++s)
                if (c.particle[s] == i && c.overlap[s] > 0.0) return true;
            return false;
        };
        std::uint32_t moved = 0, at = w.particles.indexById()[slider];
        for (int k = 0; k < 400; ++k) {
            const bool before = wallSlot(at);
            w.advance();
            const std::uint32_t now = w.particles.indexById()[slider];
            moved += now != at && before && wallSlot(now);
            at = now;
        }
        return std::tuple{w.particles.position[w.particles.indexById()[slider]], w.profile.neighborBuilds, moved};
    };
    const auto [xFew, buildsFew, movedFew] = run(5e-4);
    const auto [xMany, buildsMany, movedMany] = run(1e-7);
    EXPECT_GT(buildsMany, 50u);
    EXPECT_LT(buildsFew, buildsMany / 4);
    EXPECT_GT(movedMany, 0u); // the slider changed index while touching the wall
    EXPECT_NE(xMany.x, 0.03); // and slid
    EXPECT_EQ(xFew, xMany);   // bitwise: the wall's history is carried, not restarted
}

// Periodic boundaries: the list is the brute-force minimum-image one in a box that repeats
// along all three axes, and a head-on collision across a face exchanges the two velocities
// (equal elastic spheres) with the momentum kept to round-off.
TEST(NeighborList, PeriodicBoxFindsEveryPairThroughTheFaces)
{
    World w;
    test::oneMaterial(w, 1e7, 0.3, 2500, 0.5, 0.5);
    w.settings.periodic = {{true, true, true}, {0.0, 0.0, 0.0}, {0.16, 0.16, 0.16}};
    randomGas(w, 600, 10.0, 4, w.settings.periodic);
    w.settings.skin = 0.4e-3;
    w.settings.reorderInterval = 1;
    w.settings.dt = 2e-5;
    w.initialize();
    const Periodic& box = w.settings.periodic;
    auto imaged = [&](const std::vector<Vec3>& x, double extra) {
        PairSet s;
        const auto& P = w.particles;
        for (std::size_t i = 0; i < P.size(); ++i)
            for (std::size_t j = i + 1; j < P.size(); ++j) {
                const double cut = P.radius[i] + P.radius[j] + extra;
                if (norm2(box.image(x[i] - x[j])) < cut * cut) s.insert(std::minmax(P.id[i], P.id[j]));
            }
        return s;
    };
    const PairSet first = imaged(w.pairs().referencePosition, w.settings.skin);
    EXPECT_EQ(listed(w), first);
    EXPECT_GT(first.size(), bruteForce(w, w.pairs().referencePosition, w.settings.skin).size()); // some through faces
    for (int step = 0; step < 400; ++step) {
        ASSERT_TRUE(w.advance());
        ASSERT_EQ(touching(w), imaged(w.particles.position, 0.0)) << "step " << step;
    }
    for (const Vec3& x : w.pairs().referencePosition)
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(x[k] >= 0.0 && x[k] < 0.16); // wrapped at the builds
}

TEST(NeighborList, PeriodicCollisionThroughAFaceExchangesTheVelocities)
{
    World w;
    test::oneMaterial(w, 1e7, 0.3, 2500, 1.0, 0.0); // restitution 1, no friction
    const double r = 1e-3, L = 0.01, v = 0.1;
    w.particles.add({{L - 1.5 * r, 0.005, 0.005}, {v, 0, 0}, {}, r, 2500, 0, kFlagNone});
    w.particles.add({{1.5 * r, 0.005, 0.005}, {-v, 0, 0}, {}, r, 2500, 0, kFlagNone});
    w.settings.skin = 0.2e-3;
    w.settings.dt = 2e-7;
    w.settings.periodic = {{true, false, false}, {0.0, 0.0, 0.0}, {L, 0.01, 0.01}};
    w.initialize();
    for (int k = 0; k < 40000; ++k) ASSERT_TRUE(w.advance()); // 1 mm apart at 0.2 m/s: contact at 5 ms
    const auto& index = w.particles.indexById();
    const Vec3 a = w.particles.velocity[index[0]], b = w.particles.velocity[index[1]];
    EXPECT_NEAR(a.x + b.x, 0.0, 1e-15);
    EXPECT_NEAR(a.x, -v, 1e-3 * v); // the collision happened across x = L and reversed them
    EXPECT_NEAR(b.x, v, 1e-3 * v);
}

TEST(Walls, ACylinderTouchesOnlyWithAPositiveOverlap)
{
    // At the cylinder's reach (R - r from the axis) the squared distance can exceed reach^2 by
    // an ulp while its square root rounds to reach: a "contact" of zero overlap then has no
    // stiffness, keeps a tangential spring and is never cleared as opening (it happened in the
    // reference bed: R = 12.7 mm, its 5.88 mm spheres). Spheres at the reach, moved sideways
    // by fractions of sqrt(ulp(reach^2)), must touch with delta > 0 or not at all.
    const double R = 0.0127, r = 2.94e-3, reach = R - r;
    const CylinderWall wall({0, 0, 0}, {0, 0, 1}, R, 0);
    const double step = 0.02 * std::sqrt(std::nextafter(reach * reach, 1.0) - reach * reach);
    int touching = 0;
    for (int m = 1; m <= 400; ++m) {
        double delta = -1.0;
        Vec3 n;
        if (!wall.touch({reach, step * m, 0.01}, r, delta, n)) continue;
        ++touching;
        ASSERT_GT(delta, 0.0) << "sideways by " << m << " steps";
    }
    EXPECT_GT(touching, 0); // the scan does reach contacts
}
