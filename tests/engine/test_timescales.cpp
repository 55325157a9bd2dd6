// What `pellet check` reports before a run: the contact figures of every kind of contact the
// scene can have, each at its worst sizes, and the deepest overlaps of the initial placement.

#include "support.hpp"

#include "pellet/engine/placement.hpp"
#include "pellet/engine/timestep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace pellet;

namespace {

constexpr double kE = 1e7, kNu = 0.3, kRho = 2500.0, kV = 1.0;

double mass(double r) { return kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

/// Hertz: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), E* = E / (2 (1 - nu^2)) for two
/// spheres of one material (a wall of it the same); t_c = 2.9433 delta_max / v.
double overlap(double rEff, double mEff)
{
    const double eStar = kE / (2.0 * (1.0 - kNu * kNu));
    return std::pow(15.0 * mEff * kV * kV / (16.0 * eStar * std::sqrt(rEff)), 0.4);
}

} // namespace

TEST(TimeScales, OneSphereOnAWallIsTimedByTheWall)
{
    World w;
    test::oneMaterial(w, kE, kNu, kRho, 0.5, 0.5);
    w.walls.push_back(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 0));
    w.particles.add({{0, 0, 0.01}, {}, {}, 1e-3, kRho, 0, kFlagNone});
    const TimeScales s = timeScales(w, kV);
    ASSERT_EQ(s.pairs.size(), 1u); // no particle-particle contact with one particle
    EXPECT_EQ(s.criticalPair, "m - wall (m)");
    EXPECT_NEAR(s.contactTime, 2.9433 * overlap(1e-3, mass(1e-3)) / kV, 1e-12);
}

TEST(TimeScales, TheOverlapOfMixedSizesIsTheWorstPairs)
{
    // A 4 mm sphere on a 1 mm one overlaps more, relative to the small diameter, than two
    // small ones (the estimate once took the small pair).
    World w;
    test::oneMaterial(w, kE, kNu, kRho, 0.5, 0.5);
    w.particles.add({{0, 0, 0}, {}, {}, 0.5e-3, kRho, 0, kFlagNone});
    w.particles.add({{0.01, 0, 0}, {}, {}, 2e-3, kRho, 0, kFlagNone});
    const TimeScales s = timeScales(w, kV);
    const double rs = 0.5e-3, rl = 2e-3;
    const double mixed = overlap(rs * rl / (rs + rl), mass(rs) * mass(rl) / (mass(rs) + mass(rl))) / (2 * rs);
    const double small = overlap(rs / 2, mass(rs) / 2) / (2 * rs);
    ASSERT_GT(mixed, 1.1 * small);
    EXPECT_NEAR(s.maxOverlapRatio, mixed, 1e-9);
    EXPECT_NEAR(s.contactTime, 2.9433 * overlap(rs / 2, mass(rs) / 2) / kV, 1e-12); // the small pair
}

TEST(Placement, TheDeepestInitialOverlapsAreFound)
{
    World w;
    test::oneMaterial(w, kE, kNu, kRho, 0.5, 0.5);
    w.walls.push_back(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 0));
    w.particles.add({{0, 0, 0.01}, {}, {}, 1e-3, kRho, 0, kFlagNone});
    w.particles.add({{0, 0, 0.01168}, {}, {}, 1e-3, kRho, 0, kFlagNone});    // 0.32 mm: 16 % of d
    w.particles.add({{0.005, 0, 0.0012}, {}, {}, 1e-3, kRho, 0, kFlagNone}); // in contact, apart
    w.particles.add({{0.02, 0, 0.0009}, {}, {}, 1e-3, kRho, 0, kFlagNone});  // 0.1 mm into the floor
    const InitialOverlaps o = initialOverlaps(w);
    EXPECT_NEAR(o.pairRatio, 0.16, 1e-9);
    EXPECT_EQ(std::min(o.pairA, o.pairB), 0u);
    EXPECT_EQ(std::max(o.pairA, o.pairB), 1u);
    EXPECT_NEAR(o.wallRatio, 0.05, 1e-9);
    EXPECT_EQ(o.wallParticle, 3u);
    // The parting speed: the Hertz energy (8/15) E* sqrt(R*) delta^(5/2) as m* v^2 / 2.
    const double eStar = kE / (2.0 * (1.0 - kNu * kNu)), delta = 0.32e-3;
    EXPECT_NEAR(o.pairSpeed,
                std::sqrt(16.0 / 15.0 * eStar * std::sqrt(0.5e-3) * std::pow(delta, 2.5) / (mass(1e-3) / 2)), 1e-9);
    EXPECT_NE(describeOverlaps(w, o, 0.1).find("particles 0 and 1 start overlapping by 16"), std::string::npos);
    EXPECT_EQ(describeOverlaps(w, o, 0.2), "");
}
