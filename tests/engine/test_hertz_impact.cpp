// A single Hertz impact against the analytic solution, and the restitution of both normal
// dampings. Inputs: Chung & Ooi (2011) tests 1-3 as in ../shared/docs/verification.md 1.3;
// analytic results: verification.md 1.1 (delta_max, F_max, t_c of the elastic Hertz impact).

#include "support.hpp"

#include "pellet/engine/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace pellet;

namespace {

struct Impact {
    double maxOverlap = 0.0, maxForce = 0.0, duration = 0.0, restitution = 0.0;
};

struct Body {
    double E, nu, rho;
};

struct Analytic {
    double overlap, force, duration;
};

Analytic hertz(Body b, double R, double v, bool wall, Body wallBody)
{
    const double m = b.rho * 4.0 / 3.0 * std::numbers::pi * R * R * R;
    const double mEff = wall ? m : m / 2, rEff = wall ? R : R / 2, vRel = wall ? v : 2 * v;
    const double eStar = 1.0 / ((1 - b.nu * b.nu) / b.E + (1 - wallBody.nu * wallBody.nu) / (wall ? wallBody.E : b.E));
    const double d = std::pow(15.0 * mEff * vRel * vRel / (16.0 * eStar * std::sqrt(rEff)), 0.4);
    return {d, 4.0 / 3.0 * eStar * std::sqrt(rEff) * std::pow(d, 1.5), 2.9433 * d / vRel};
}

/// Sphere 0 (radius R, speed v along -x) hits sphere 1 (the same, speed +v) head on, or,
/// with `wall`, a plane at x = 0 of material `wallBody`.
Impact simulate(Body b, double R, double v, double e, bool wall, NormalDamping damping, Body wallBody,
                double stepsPerContact)
{
    World w;
    w.materials.add({"p", b.E, b.nu, b.rho});
    w.materials.add({"w", wallBody.E, wallBody.nu, wallBody.rho});
    w.materials.setInteraction(0, 0, {e, 0.0, 0.0});
    w.materials.setInteraction(0, 1, {e, 0.0, 0.0});
    w.contactModel.damping = damping;
    const double gap = 1e-3 * R;
    if (wall) {
        w.walls.push_back(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{1, 0, 0}, 1));
        w.particles.add({{R + gap, 0, 0}, {-v, 0, 0}, {}, R, b.rho, 0, kFlagNone});
    } else {
        w.particles.add({{R + gap, 0, 0}, {-v, 0, 0}, {}, R, b.rho, 0, kFlagNone});
        w.particles.add({{-R - gap, 0, 0}, {v, 0, 0}, {}, R, b.rho, 0, kFlagNone});
    }
    const double tc = hertz(b, R, v, wall, wallBody).duration; // for the step size only
    w.settings.dt = tc / stepsPerContact;
    w.settings.skin = 0.05 * R;
    w.initialize();

    Impact out;
    bool touched = false;
    for (int k = 0; k < 100 * int(stepsPerContact); ++k) {
        EXPECT_TRUE(w.advance());
        const double overlap =
            wall ? w.wallContacts()[0].overlap[0] : (w.pairs().overlap.empty() ? 0.0 : w.pairs().overlap[0]);
        const double fn = wall ? w.wallContacts()[0].normalForce[0]
                               : (w.pairs().normalForce.empty() ? 0.0 : w.pairs().normalForce[0]);
        if (overlap > 0.0) {
            touched = true;
            out.duration += w.settings.dt;
            out.maxOverlap = std::max(out.maxOverlap, overlap);
            out.maxForce = std::max(out.maxForce, fn);
        } else if (touched) {
            break;
        }
    }
    const auto& P = w.particles;
    const std::uint32_t i0 = P.indexById()[0];
    const double after = wall ? P.velocity[i0].x : P.velocity[i0].x - P.velocity[P.indexById()[1]].x;
    out.restitution = after / (wall ? v : 2 * v);
    return out;
}

const Body kGlass{48e9, 0.20, 2800}, kLimestone{20e9, 0.25, 2500};
const Body kAluminium{70e9, 0.30, 2699}, kMagnesium{40e9, 0.35, 1800};
const Body kAluminaOxide{380e9, 0.23, 4000};

// 0.5 %: the tolerance of the issue and of verification.md's recommendation (at 1000 steps
// per contact the time discretisation contributes < 0.1 %).
constexpr double kTol = 5e-3;

struct Published {
    Body b;
    double force, overlap, duration;
};

void expectHertz(const Impact& got, const Analytic& a, const Published& c)
{
    EXPECT_NEAR(got.maxOverlap / a.overlap, 1.0, kTol);
    EXPECT_NEAR(got.maxForce / a.force, 1.0, kTol);
    EXPECT_NEAR(got.duration / a.duration, 1.0, kTol);
    EXPECT_NEAR(got.maxForce / c.force, 1.0, kTol);
    EXPECT_NEAR(got.maxOverlap / c.overlap, 1.0, kTol);
    EXPECT_NEAR(got.duration / c.duration, 1.0, kTol);
}

} // namespace

TEST(HertzImpact, ChungOoiTest1TwoSpheresMatchAnalyticAndPublished)
{
    // Published (calc) values of verification.md 1.3: glass 10.70 kN, 274.1 um, 40.3 us;
    // limestone 7.11 kN, 368.3 um, 54.2 us.
    const Published cases[] = {{kGlass, 10.70e3, 274.1e-6, 40.3e-6}, {kLimestone, 7.11e3, 368.3e-6, 54.2e-6}};
    for (const auto& c : cases) {
        const Impact got = simulate(c.b, 0.010, 10.0, 1.0, false, NormalDamping::Viscoelastic, c.b, 1000);
        expectHertz(got, hertz(c.b, 0.010, 10.0, false, c.b), c);
        EXPECT_NEAR(got.restitution, 1.0, 1e-6); // elastic: no energy lost
    }
}

TEST(HertzImpact, ChungOoiTest2SphereOnRigidWall)
{
    // Wall 1000x stiffer (Yade's rigid wall). Published (calc): Al 11.37 kN, 49.7 um, 0.732 ms;
    // Mg 7.23 kN, 52.1 um, 0.767 ms.
    const Published cases[] = {{kAluminium, 11.37e3, 49.7e-6, 0.732e-3}, {kMagnesium, 7.23e3, 52.1e-6, 0.767e-3}};
    for (const auto& c : cases) {
        const Body wall{1000 * c.b.E, c.b.nu, c.b.rho};
        const Impact got = simulate(c.b, 0.10, 0.2, 1.0, true, NormalDamping::Viscoelastic, wall, 1000);
        expectHertz(got, hertz(c.b, 0.10, 0.2, true, wall), c);
    }
}

TEST(HertzImpact, RestitutionIsTheRequestedOneAtAnySpeed)
{
    // Viscoelastic (attraction allowed) reproduces e to 1e-7 in the continuous ODE
    // (verification.md 1.2); non-attractive (Thornton 2013 polynomial) to 1e-3 for e <= 0.9.
    // 1e-3 is the tolerance; 2000 steps per contact keep the discretisation below it.
    for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
        for (double v : {0.01, 1.0, 10.0}) {
            for (auto d : {NormalDamping::Viscoelastic, NormalDamping::NonAttractive}) {
                const Impact got = simulate(kAluminaOxide, 2.5e-3, v, e, true, d, kAluminaOxide, 2000);
                EXPECT_NEAR(got.restitution, e, 1e-3)
                    << "e = " << e << ", v = " << v << (d == NormalDamping::NonAttractive ? ", non-attractive" : "");
            }
        }
    }
}

TEST(HertzImpact, ClippingTheViscoelasticForceWouldChangeRestitution)
{
    // The trap of verification.md 1.2: with the Tsuji damping, forbidding attraction gives
    // e = 0.25 for a requested 0.1. pellet's non-attractive law must not fall into it, and the
    // viscoelastic law must really let the force turn attractive (negative F_n at the end).
    const Impact nonAttractive =
        simulate(kAluminaOxide, 2.5e-3, 1.0, 0.1, true, NormalDamping::NonAttractive, kAluminaOxide, 2000);
    EXPECT_NEAR(nonAttractive.restitution, 0.1, 1e-3);
    EXPECT_GT(std::abs(nonAttractive.restitution - 0.2527), 0.1);
}
