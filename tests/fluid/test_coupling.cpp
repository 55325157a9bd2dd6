// Coupled runs through the scene loader: a single sphere settling at the Schiller-Naumann
// terminal velocity (verification.md §2.1), a fluidized bed whose pressure drop carries its
// buoyant weight (§2.2), and the momentum exchange cancelling to round-off.
#include "fluid_cases.hpp"
#include "pellet/plugins/h5.hpp"
#include "scene.hpp"
#include "session.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

using namespace pellet;

namespace {

constexpr double pi = std::numbers::pi;

Scene load(const std::string& text)
{
    Scene s = loadSceneText(text, "test.toml", builtinRegistry());
    prepareScene(s, false);
    return s;
}

const char* kMaterials = R"(
[contact]
law = "hertz_mindlin"
[[material]]
name = "glass"
youngs_modulus = 5e6
poisson_ratio = 0.3
density = 2330
[[interaction]]
materials = ["glass", "glass"]
restitution = 0.1
friction = 0.05
[gravity]
acceleration = [0, 0, -9.81]
)";

} // namespace

TEST(FluidCoupling, SingleSphereReachesTheSchillerNaumannTerminalVelocity)
{
    // verification.md §2.1: d = 5.88 mm, 2330 kg/m^3 in water, U_t = 0.4822 m/s (Re_t = 2835,
    // C_D = 0.44). A wide box (10 d), fluid at rest, filter of 3 d so that eps ~ 1 at the sphere.
    const std::string text = std::string(kMaterials) + R"(
[[insert]]
type = "particle"
material = "glass"
position = [0.0, 0.0, 0.55]
radius = 2.94e-3
[fluid]
model = "plug"
drag = "schiller_naumann"
region = "box"
box_min = [-0.03, -0.03, 0.0]
box_max = [0.03, 0.03, 0.6]
cell_size = 5e-3
filter_length = 0.018
forces = ["drag", "pressure_gradient"]
coupling_interval = 25
[[stage]]
duration = 0.9
)";
    Scene s = load(text);
    World& w = *s.world;
    ASSERT_EQ(runStages(w, s.stages, false, {}).status, RunStatus::Completed);
    const double v = -w.particles.velocity[0].z;
    EXPECT_NEAR(v, 0.4822, 0.02 * 0.4822) << "settling speed " << v << " m/s";
    std::cout << "settling speed " << v << " m/s, eps at the sphere ~ " << w.probes["fluid/min_void_fraction"] << "\n";
}

TEST(FluidCoupling, FluidizedBedPressureDropCarriesTheBuoyantWeight)
{
    // verification.md §2.2: above U_mf, dp A = W' (274 Pa for 100 spheres of 5.88 mm); the
    // exchanged drag cancels to round-off every step. Mean over the last second of 1.5 s held.
    fluidcases::BedVariant v;
    v.label = "bed";
    const auto r = fluidcases::runBed(v);
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_NEAR(r.pressureRatio, 1.0, 0.01);
    EXPECT_LT(r.bottomSupport, 0.01) << "the bed rests on the bottom: not fluidized";
    EXPECT_LT(r.maxExchangeMismatch, 1e-12);
}

namespace {

/// A frozen random bed in a box (fixed spheres, no gravity needed) under plug flow U: the
/// pressure drop over the bed and the bed's void fraction.
struct FrozenBed {
    double pressureDrop = 0.0, voidFraction = 0.0, height = 0.0;
};

FrozenBed frozenBed(double U, const std::string& drag, double filter = 0.0235)
{
    const double width = 0.036, height = 0.18, r = 2.94e-3;
    const int count = 420; // solid fraction 0.26 of the box: random insertion jams near 0.3
    std::ostringstream text;
    text << kMaterials << R"(
[[insert]]
type = "random"
count = )"
         << count << R"(
material = "glass"
region = "box"
min = [)" << -0.5 * width + r
         << ", " << -0.5 * width + r << ", " << r << R"(]
max = [)" << 0.5 * width - r
         << ", " << 0.5 * width - r << ", " << height - r << R"(]
distribution = "mono"
diameter = 5.88e-3
fixed = true
[fluid]
model = "plug"
drag = ")"
         << drag << R"("
region = "box"
box_min = [)"
         << -0.5 * width << ", " << -0.5 * width << R"(, 0.0]
box_max = [)"
         << 0.5 * width << ", " << 0.5 * width << R"(, 0.3]
cell_size = 3e-3
filter_length = )"
         << filter << R"(
inlet_velocity = )"
         << U << R"(
ramp_time = 0.0
coupling_interval = 5
[[stage]]
duration = 1e-3
)";
    Scene s = load(text.str());
    World& w = *s.world;
    EXPECT_EQ(runStages(w, s.stages, false, {}).status, RunStatus::Completed);
    FrozenBed b;
    b.pressureDrop = w.probes.at("fluid/pressure_drop");
    b.height = height;
    b.voidFraction = 1.0 - count * 4.0 / 3.0 * pi * r * r * r / (width * width * height);
    return b;
}

} // namespace

TEST(FluidCoupling, FrozenBedPressureDropFollowsErgun)
{
    // verification.md §2.2: dp/L = 150 mu (1-eps)^2 U/(eps^3 d^2) + 1.75 rho (1-eps) U^2/(eps^3 d),
    // here with the Ergun drag law itself: the test checks the chain deposit -> eps -> drag ->
    // exchange -> layer balance -> dp. The filter is 4 d wide: with b = d and 3 d each sphere
    // sees too much of its own volume and dp exceeds Ergun by 16-23 % and 5-9 % (docs/fluid.md).
    for (const double U : {0.005, 0.02, 0.05, 0.13}) {
        const FrozenBed b = frozenBed(U, "ergun");
        const double e = b.voidFraction, d = 5.88e-3;
        const double ergun = (150.0 * 1e-3 * (1 - e) * (1 - e) * U / (e * e * e * d * d) +
                              1.75 * 1000.0 * (1 - e) * U * U / (e * e * e * d)) *
                             b.height;
        std::cout << "U = " << U << " m/s, eps = " << e << ": dp = " << b.pressureDrop << " Pa, Ergun " << ergun
                  << " Pa\n";
        EXPECT_NEAR(b.pressureDrop, ergun, 0.05 * ergun) << "U = " << U;
    }
}

TEST(FluidCoupling, MinimumFluidizationFromThePressureDropCurve)
{
    // verification.md §2.3: U_mf about 0.045-0.06 m/s for 5.88 mm (Wen-Yu 0.0505; Ergun with
    // eps_mf 0.40-0.45). The reference bed packs looser (eps 0.49 from its height, Ergun then
    // gives 0.069), so the test allows up to 0.065; docs/fluid-verification.md has the curve.
    std::vector<double> U, ratio;
    for (const double u : {0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1}) {
        fluidcases::BedVariant v;
        v.label = "umf";
        v.inletVelocity = u;
        const auto r = fluidcases::runBed(v);
        ASSERT_TRUE(r.completed) << r.failure;
        U.push_back(u);
        ratio.push_back(r.pressureRatio);
    }
    EXPECT_NEAR(ratio.back(), 1.0, 0.02) << "fluidized: dp A = W'";
    const auto umf = fluidcases::minimumFluidization(U, ratio);
    ASSERT_TRUE(umf.has_value());
    EXPECT_GE(*umf, 0.045);
    EXPECT_LE(*umf, 0.065);
    std::cout << "U_mf = " << *umf << " m/s\n";
}

TEST(FluidCoupling, AxialModelBedCarriesTheBuoyantWeight)
{
    // The axial model on the reference bed: dp A = W' plus the fluid's own wall friction, which
    // the 1D momentum balance adds to the drop (measured 1.007, hence 2 % rather than 1 %).
    fluidcases::BedVariant v;
    v.label = "axial";
    v.model = "axial";
    const auto r = fluidcases::runBed(v);
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_NEAR(r.pressureRatio, 1.0, 0.02);
    EXPECT_LT(r.maxExchangeMismatch, 1e-12);
    EXPECT_LT(r.maxContinuityResidual, 0.01);
}

// The output carries the fluid's cells: their centres and open volumes once, the fields with
// each snapshot, and the void fraction integrates back to the particles' volume (docs/output.md).
TEST(FluidCoupling, OutputHoldsTheCellFieldsAndTheSolidVolume)
{
    test::TempDir dir("fluid-output");
    const std::string text = std::string(kMaterials) + R"(
[scene]
name = "fields"
[[insert]]
type = "random"
count = 30
material = "glass"
region = "cylinder"
center = [0, 0, 0]
radius = 0.0127
z_min = 0.0
z_max = 0.05
distribution = "discrete"
diameters = [5.88e-3]
fractions = [1.0]
[[wall]]
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "glass"
[[wall]]
type = "cylinder"
axis_point = [0, 0, 0]
axis = [0, 0, 1]
radius = 0.0127
material = "glass"
[fluid]
model = "plug"
region = "cylinder"
radius = 0.0127
bottom = 0.0
top = 0.1
cell_size = 2.94e-3
inlet_velocity = 0.05
ramp_time = 0.0
[output]
snapshot_interval = 0.02
fields_every = 2
[[stage]]
duration = 0.05
)";
    const auto scene = dir.path / "fields.toml";
    std::ofstream(scene) << text;
    RunOptions opt;
    opt.outputPath = dir.path / "fields.h5";
    Session run = runScene(scene, opt);
    ASSERT_EQ(run.outcome.status, RunStatus::Completed);
    const World& w = *run.scene.world;

    auto f = h5::openFile(opt.outputPath->string());
    auto fixed = h5::openGroup(h5::openGroup(f, "fields"), "fluid");
    const auto volume = h5::read<double>(fixed, "point_volume");
    EXPECT_EQ(h5::readVec3(fixed, "points").size(), volume.size());
    auto snapshots = h5::openGroup(f, "snapshots");
    // Snapshots at 0, 0.02, 0.04 and the end: fields with the first and the third.
    EXPECT_TRUE(h5::exists(h5::openGroup(snapshots, "000000"), "fields"));
    EXPECT_FALSE(h5::exists(h5::openGroup(snapshots, "000001"), "fields"));
    auto fields = h5::openGroup(h5::openGroup(h5::openGroup(snapshots, "000002"), "fields"), "fluid");
    const auto eps = h5::read<double>(fields, "void_fraction");
    ASSERT_EQ(eps.size(), volume.size());
    EXPECT_EQ(h5::readVec3(fields, "velocity").size(), volume.size());
    double solid = 0.0, particles = 0.0;
    for (std::size_t c = 0; c < eps.size(); ++c) solid += (1.0 - eps[c]) * volume[c];
    for (double r : w.particles.radius) particles += 4.0 / 3.0 * pi * r * r * r;
    EXPECT_NEAR(solid, particles, 1e-12 * particles)
        << "every particle is inside the fluid region: all its volume is on the cells";
    std::ifstream xdmf(opt.outputPath->string() + ".xdmf");
    const std::string sidecar((std::istreambuf_iterator<char>(xdmf)), std::istreambuf_iterator<char>());
    EXPECT_NE(sidecar.find("fields/fluid/void_fraction"), std::string::npos);
}
