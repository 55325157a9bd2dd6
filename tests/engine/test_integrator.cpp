// The integrator's guard: a state that stops being finite ends the step with a diagnosis,
// whichever column went bad and wherever the particle sits in the store.

#include "support.hpp"

#include "pellet/engine/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace pellet;

namespace {

/// Two free spheres apart in a gas, one of whose state component is then spoiled.
void twoSpheres(World& w)
{
    test::oneMaterial(w, 1e7, 0.3, 2500, 0.5, 0.5);
    w.particles.add({{0, 0, 0}, {0.1, 0, 0}, {}, 1e-3, 2500, 0, kFlagNone});
    w.particles.add({{0.01, 0, 0}, {0, 0.1, 0}, {0, 0, 1}, 1e-3, 2500, 0, kFlagNone});
    w.settings.skin = 0.2e-3;
    w.settings.dt = 1e-6;
    w.initialize();
}

} // namespace

TEST(Integrator, AFiniteStateAdvances)
{
    World w;
    twoSpheres(w);
    for (int k = 0; k < 10; ++k) ASSERT_TRUE(w.advance());
    EXPECT_FALSE(w.failure());
    EXPECT_NEAR(w.particles.position[0].x, 10 * 1e-6 * 0.1, 1e-15);
}

TEST(Integrator, ANonFiniteStateStopsWithADiagnosis)
{
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    for (std::size_t which = 0; which < 2; ++which)
        for (int column = 0; column < 3; ++column)
            for (const double bad : {nan, inf, -inf}) {
                World w;
                twoSpheres(w);
                ASSERT_TRUE(w.advance());
                Vec3& v = column == 0   ? w.particles.velocity[which]
                          : column == 1 ? w.particles.omega[which]
                                        : w.particles.position[which];
                v.y = bad;
                EXPECT_FALSE(w.advance()) << "particle " << which << ", column " << column << ", value " << bad;
                ASSERT_TRUE(w.failure());
                EXPECT_NE(w.failure()->find("non-finite"), std::string::npos) << *w.failure();
            }
}
