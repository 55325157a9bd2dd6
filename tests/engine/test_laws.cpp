// Tangential and rolling laws against exact rigid-body results (verification.md 1.6):
// a sphere launched sliding on a plane rolls after t = 2 v0 / (7 mu g) at 5/7 of its speed,
// whatever the tangential stiffness and the time step; with constant-torque rolling
// resistance a rolling sphere stops after s = v0^2 / (2 (5/7) mu_r g).

#include "support.hpp"

#include "pellet/engine/world.hpp"

#include <gtest/gtest.h>

using namespace pellet;

namespace {

constexpr double kG = 9.81;

class Gravity final : public Plugin {
public:
    std::string_view name() const override { return "gravity"; }
    ForcePhase forcePhase() const override { return ForcePhase::Body; }
    void addForces(World& w) override
    {
        for (std::size_t i = 0; i < w.particles.size(); ++i) w.particles.force[i].z -= kG * w.particles.mass[i];
    }
};

struct Launch {
    World w;
    Launch(double nu, double dt, double mu, double muRoll, Vec3 v0, Vec3 w0, RollingLaw rolling)
    {
        const double R = 2.94e-3;
        test::oneMaterial(w, 1e7, nu, 2330, 0.5, mu, muRoll);
        w.contactModel.rolling = rolling;
        w.walls.push_back(std::make_unique<PlaneWall>(Vec3{}, Vec3{0, 0, 1}, 0));
        // Start at static equilibrium overlap, so no bounce: delta = (m g / (4/3 E* sqrt R))^(2/3).
        const double m = 2330 * 4.0 / 3.0 * 3.141592653589793 * R * R * R;
        const double eStar = 1.0 / (2 * (1 - nu * nu) / 1e7);
        const double delta = std::pow(m * kG / (4.0 / 3.0 * eStar * std::sqrt(R)), 2.0 / 3.0);
        w.particles.add({{0, 0, R - delta}, v0, w0, R, 2330, 0, kFlagNone});
        w.plugins.push_back(std::make_unique<Gravity>());
        w.settings.dt = dt;
        w.settings.skin = 1e-4;
        w.initialize();
    }
};

} // namespace

TEST(Laws, SlidingSphereRollsAtFiveSeventhsOfItsSpeed)
{
    const double v0 = 1.0, mu = 0.1;
    const double tRoll = 2 * v0 / (7 * mu * kG);
    // Two tangential stiffnesses (through nu: k_t/k_n = 2(1-nu)/(2-nu)) and two time steps.
    for (auto [nu, dt] : {std::pair{0.3, 1e-5}, std::pair{0.3, 4e-6}, std::pair{0.45, 1e-5}}) {
        Launch l(nu, dt, mu, 0.0, {v0, 0, 0}, {}, RollingLaw::None);
        const double R = l.w.particles.radius[0];
        double rolledAt = -1.0;
        while (l.w.time < 1.5 * tRoll) {
            ASSERT_TRUE(l.w.advance());
            const double slip = l.w.particles.velocity[0].x - R * l.w.particles.omega[0].y;
            if (rolledAt < 0 && slip < 1e-3 * v0) rolledAt = l.w.time;
        }
        EXPECT_NEAR(l.w.particles.velocity[0].x / v0, 5.0 / 7.0, 0.01 * 5.0 / 7.0) << "nu " << nu << " dt " << dt;
        EXPECT_NEAR(rolledAt / tRoll, 1.0, 0.01) << "nu " << nu << " dt " << dt;
    }
}

TEST(Laws, ConstantTorqueRollingResistanceStopsAtTheAnalyticDistance)
{
    const double v0 = 0.1, muRoll = 0.02;
    const double distance = v0 * v0 / (2 * (5.0 / 7.0) * muRoll * kG);
    const double R = 2.94e-3;
    Launch l(0.3, 1e-5, 0.5, muRoll, {v0, 0, 0}, {0, v0 / R, 0}, RollingLaw::ConstantTorque);
    const double x0 = l.w.particles.position[0].x;
    const double tStop = v0 / ((5.0 / 7.0) * muRoll * kG);
    while (l.w.time < 1.3 * tStop) ASSERT_TRUE(l.w.advance());
    EXPECT_LT(std::abs(l.w.particles.velocity[0].x), 1e-4 * v0); // at rest, no creep or chatter
    // 1 %: the contact's elastic compliance and the bounded torque near rest.
    EXPECT_NEAR((l.w.particles.position[0].x - x0) / distance, 1.0, 0.01);
}
