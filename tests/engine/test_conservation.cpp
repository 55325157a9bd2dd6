// Conservation laws: without walls and gravity, contacts conserve momentum and angular
// momentum to round-off (forces are equal and opposite, torques use branch lengths that add up
// to the distance of the centres); an elastic frictionless gas keeps its energy.

#include "support.hpp"

#include "pellet/engine/world.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace pellet;

namespace {

/// A cloud of polydisperse spheres converging on its centre, with spin.
void collidingCloud(World& w, std::size_t n, std::uint32_t seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t k = 0; k < n; ++k) {
        Vec3 x{0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng)};
        w.particles.add({x,
                         x * -100.0 + Vec3{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)},
                         {50 * u(rng), 50 * u(rng), 50 * u(rng)},
                         1e-3 * (1.5 + u(rng)),
                         2500,
                         0,
                         kFlagNone});
    }
}

double scaleOfMomentum(const World& w)
{
    double s = 0.0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) s += w.particles.mass[i] * norm(w.particles.velocity[i]);
    return s;
}

} // namespace

TEST(Conservation, MomentumAndAngularMomentumToRoundOff)
{
    for (bool rolling : {false, true}) {
        World w;
        test::oneMaterial(w, 1e7, 0.3, 2500, 0.5, 0.5, 0.1);
        w.contactModel.rolling = rolling ? RollingLaw::SpringDashpot : RollingLaw::None;
        collidingCloud(w, 300, 7);
        w.settings.dt = 2e-6;
        w.settings.skin = 2e-4;
        w.initialize();
        const Vec3 p0 = w.momentum(), l0 = w.angularMomentum();
        const double pScale = scaleOfMomentum(w);
        double lScale = 0.0;
        for (std::size_t i = 0; i < w.particles.size(); ++i)
            lScale += w.particles.mass[i] * norm(w.particles.position[i]) * norm(w.particles.velocity[i]);
        std::size_t mostContacts = 0;
        for (int k = 0; k < 10000; ++k) {
            ASSERT_TRUE(w.advance());
            mostContacts = std::max(mostContacts, w.touchingPairs());
        }
        EXPECT_GT(mostContacts, 50u); // the cloud did collide
        // Round-off: a few ulps per contact per step, summed; 1e-12 of the scale is ~1e4 ulps.
        EXPECT_LT(norm(w.momentum() - p0), 1e-12 * pScale);
        EXPECT_LT(norm(w.angularMomentum() - l0), 1e-12 * lScale);
    }
}

TEST(Conservation, ElasticFrictionlessGasKeepsItsEnergy)
{
    World w;
    test::oneMaterial(w, 1e7, 0.3, 2500, 1.0, 0.0);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double L = 0.03, r = 1e-3;
    // 6 walls: a closed box.
    for (int a = 0; a < 3; ++a) {
        Vec3 n{};
        n[a] = 1.0;
        w.walls.push_back(std::make_unique<PlaneWall>(Vec3{}, n, 0));
        Vec3 p{};
        p[a] = L;
        w.walls.push_back(std::make_unique<PlaneWall>(p, -n, 0));
    }
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k)
                w.particles.add({{(i + 0.5) * L / 5, (j + 0.5) * L / 5, (k + 0.5) * L / 5},
                                 {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5},
                                 {},
                                 r,
                                 2500,
                                 0,
                                 kFlagNone});
    // Hertz contact time at 1 m/s is about 47 us for these spheres: 100 steps per contact.
    w.settings.dt = 4.7e-7;
    w.settings.skin = 2e-4;
    w.initialize();
    const double e0 = w.kineticEnergy();
    double worst = 0.0;
    std::size_t contactsSeen = 0;
    for (int k = 0; k < 40000; ++k) {
        ASSERT_TRUE(w.advance());
        contactsSeen += w.touchingPairs();
        std::size_t wallContacts = 0;
        for (const auto& l : w.wallLoads()) wallContacts += l.contacts;
        if (w.touchingPairs() == 0 && wallContacts == 0) worst = std::max(worst, std::abs(w.kineticEnergy() - e0) / e0);
    }
    EXPECT_GT(contactsSeen, 1000u);
    // Energy measured between collisions (no elastic energy stored); 1e-4 is issue 3's bound.
    EXPECT_LT(worst, 1e-4);
}
