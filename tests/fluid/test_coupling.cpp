// Coupled runs through the scene loader: a single sphere settling at the Schiller-Naumann
// terminal velocity (Schiller & Naumann 1933), a fluidized bed whose pressure drop carries its
// buoyant weight (§2.2), and the momentum exchange cancelling to round-off.
#include "fluid_cases.hpp"
#include "fluid_scenes.hpp"
#include "pellet/fluid/drag.hpp"
#include "pellet/fluid/view.hpp"
#include "pellet/plugins/h5.hpp"
#include "scene.hpp"
#include "session.hpp"
#include "support.hpp"

#include <tbb/global_control.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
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

const std::string kMaterials = test::kGlassInContact + R"(
[gravity]
acceleration = [0, 0, -9.81]
)";

/// count spheres of 5.88 mm poured into the bottom 5 cm of the reference pipe, with its walls.
std::string glassInPipe(int count)
{
    return R"(
[[insert]]
type = "random"
count = )" +
           std::to_string(count) +
           R"(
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
)";
}

} // namespace

TEST(FluidCoupling, SingleSphereReachesTheSchillerNaumannTerminalVelocity)
{
    // Schiller-Naumann terminal velocity: d = 5.88 mm, 2330 kg/m^3 in water, U_t = 0.4822 m/s (Re_t = 2835,
    // C_D = 0.44). A wide box (10 d), fluid at rest, filter of 3 d so that eps ~ 1 at the sphere.
    const std::string text = kMaterials + test::oneSphere(0.55, 2.94e-3, false) + R"(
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
    std::cout << "settling speed " << v << " m/s, eps at the sphere ~ " << w.probes.at("fluid/min_void_fraction")
              << "\n";
}

TEST(FluidCoupling, FluidizedBedPressureDropCarriesTheBuoyantWeight)
{
    // Above U_mf, dp A = W' (274 Pa for 100 spheres of 5.88 mm); the
    // exchanged drag cancels to round-off every step. Mean over the last second of 1.5 s held.
    fluidcases::BedVariant v;
    v.label = "bed";
    const auto r = fluidcases::runBed(v);
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_NEAR(r.pressureRatio, 1.0, 0.01);
    EXPECT_LT(r.bottomSupport, 0.01) << "the bed rests on the bottom: not fluidized";
    EXPECT_LT(r.maxExchangeMismatch, 1e-12);
}

TEST(FluidCoupling, OverlappedFluidStepsKeepTheBalanceAndDoNotDependOnTheThreads)
{
    // overlap: each fluid step is solved while the DEM advances the next interval, so the
    // particles see fields one interval older; the momentum balance (§2.2) and the exchange's
    // cancellation must survive that, and the result must be the same whether a second core
    // solves the step or the one core does it in turn.
    fluidcases::BedVariant v;
    v.label = "bed_overlap";
    v.forceUpdate = "fluid_step";
    v.overlap = true;
    auto runWith = [&](std::size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        return fluidcases::runBed(v);
    };
    const auto one = runWith(1), two = runWith(2);
    ASSERT_TRUE(one.completed) << one.failure;
    EXPECT_NEAR(one.pressureRatio, 1.0, 0.01);
    EXPECT_LT(one.bottomSupport, 0.01) << "the bed rests on the bottom: not fluidized";
    EXPECT_LT(one.maxExchangeMismatch, 1e-12);
    EXPECT_EQ(one.stateHash, two.stateHash);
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
    // Ergun (1952): dp/L = 150 mu (1-eps)^2 U/(eps^3 d^2) + 1.75 rho (1-eps) U^2/(eps^3 d),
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
    // Minimum fluidization: U_mf about 0.045-0.06 m/s for 5.88 mm (Wen-Yu 0.0505; Ergun with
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
    const std::string text = kMaterials + R"(
[scene]
name = "fields"
)" + glassInPipe(30) + test::plugInPipe(0.1) +
                             R"(cell_size = 2.94e-3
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

namespace {

/// The superficial slip U_s at which a homogeneous bed of void fraction eps is in equilibrium
/// under the law (docs/fluid.md, "The periodic homogeneous bed"): 3 pi mu d Fhat(eps, rho d U_s / mu) U_s = eps W'
/// in models A and B; = eps W' / (2 - eps) in model Bfull, whose particles feel both the drag over
/// eps and the pressure gradient that the drag of all of them sets up (docs/fluid.md, "Model A and model B").
double equilibriumSlip(const fluid::DragLaw& law, double eps, bool bfull = false)
{
    const double d = 5.88e-3, mu = 1e-3, rho = 1000.0;
    const double weight = (2330.0 - rho) * 9.81 * pi / 6.0 * d * d * d;
    auto excess = [&](double U) {
        const double re = rho * d * U / mu;
        double fhat = 0.0;
        const pellet_drag_batch batch{1, &eps, &re, &d, rho, mu, &fhat, nullptr};
        law.evaluate(&batch);
        return 3.0 * pi * mu * d * fhat * U - eps * weight / (bfull ? 2.0 - eps : 1.0);
    };
    double lo = 1e-6, hi = 5.0;
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (excess(mid) > 0.0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
}

/// The void fraction at which the law puts a homogeneous bed with this superficial slip.
double impliedVoidFraction(const fluid::DragLaw& law, double slip, bool bfull)
{
    double lo = 0.4, hi = 0.95;
    for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (equilibriumSlip(law, mid, bfull) < slip ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

/// count spheres of diameter d spread evenly over an 8 x 8 x 16 lattice filling the box
/// [-w/2, w/2]^2 x [0, h], each jittered by up to 0.05 mm (so the bed does not start ordered).
void writeJitteredLattice(const std::filesystem::path& csvPath, int count, double width, double height, double d)
{
    const int nx = 8, nz = 2 * nx, sites = nx * nx * nz;
    ASSERT_LE(count, sites);
    std::ofstream csv(csvPath);
    csv << "id,x,y,z,radius,vx,vy,vz\n";
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> jitter(-0.05e-3, 0.05e-3);
    for (int k = 0; k < count; ++k) {
        const int site = int(std::int64_t(k) * sites / count);
        const int i = site % nx, j = (site / nx) % nx, l = site / (nx * nx);
        csv << k << "," << -0.5 * width + (i + 0.5) * width / nx + jitter(rng) << ","
            << -0.5 * width + (j + 0.5) * width / nx + jitter(rng) << "," << (l + 0.5) * height / nz + jitter(rng)
            << "," << 0.5 * d << ",0,0,0\n";
    }
}

/// The periodic 48 x 48 x 96 mm box of bed.csv in the plug model: a 1-s stage, then a 2-s one.
std::string periodicBedScene(const std::string& law, double filter, const std::string& modelType)
{
    std::ostringstream text;
    text << kMaterials << R"(
[periodic]
min = [-0.024, -0.024, 0.0]
max = [0.024, 0.024, 0.096]
[[insert]]
type = "file"
path = "bed.csv"
material = "glass"
[fluid]
model = "plug"
drag = ")"
         << law << R"("
region = "box"
box_min = [-0.024, -0.024, 0.0]
box_max = [0.024, 0.024, 0.096]
cell_size = 3e-3
filter_length = )"
         << filter << R"(
inlet_velocity = 0.132
ramp_time = 0.0
deposit = "divided"
force_update = "fluid_step"
model_type = ")"
         << modelType << R"("
[[stage]]
duration = 1.0
[[stage]]
duration = 2.0
)";
    return text.str();
}

/// The particles' mean vertical velocity, sampled every 100 steps over the next `duration`.
double meanVerticalVelocity(World& w, double duration)
{
    double sum = 0.0;
    long samples = 0;
    const double end = w.time + duration;
    while (w.time < end - 0.5 * w.settings.dt) {
        if (!w.advance()) {
            ADD_FAILURE() << *w.failure();
            return NAN;
        }
        if (w.step % 100 != 0) continue;
        double vz = 0.0;
        for (const auto& v : w.particles.velocity) vz += v.z;
        sum += vz / double(w.particles.size()), ++samples;
    }
    return sum / double(samples);
}

} // namespace

// docs/fluid.md, "The periodic homogeneous bed": a periodic, wall-free bed at the void fraction a drag law implies for
// U = 0.132 m/s carries itself at that U: its mean particle velocity stays near zero. The bed's
// measured superficial slip U - eps <v_z> is turned back into the void fraction the law would put
// it at, which must be the table's within 2 %. A box of 8 x 8 x 16 diameters, cells of about d/2,
// the plug model, the particles on a jittered lattice at the start; mean over the last 2 of 3 s.
// The filter is 4 d wide, so that a sphere sees the bed's void fraction, not its own volume: with
// the default b = d every bed rises (docs/fluid.md, "What sets the bed height").
TEST(FluidCoupling, PeriodicHomogeneousBedSitsAtTheDragLawsEquilibrium)
{
    // Every built-in law but Schiller-Naumann, whose 0.422 is below random packing (§2.5). Ergun
    // alone has Gidaspow's root (Gidaspow is Ergun below 0.8). Tenneti's bed does not stay
    // homogeneous with the 4 d filter (its spheres gather at eps 0.53 +- 0.07 in the 0.553 box and
    // it implies 0.529, docs/fluid.md); a filter as wide as the box (0.05 m), with which every
    // sphere sees the bed's void fraction, keeps it homogeneous.
    // Richardson-Zaki's eps is (U / U_t)^(1/2.39) with U_t = 0.5107 m/s (docs/fluid.md), in
    // model A and in model B (the plug model's layer balance without eps, the particles the
    // Archimedes force and the drag over eps): a homogeneous bed sits at the same eps in both.
    // Like Tenneti's, its bed gathers with the 4 d filter (implies 0.547) and is held
    // homogeneous by the box-wide one.
    struct Law {
        const char* name;
        double eps;    ///< docs/fluid.md, "The periodic homogeneous bed"
        double filter; ///< [m]
        const char* modelType = "A";
    };
    const Law laws[] = {{"gidaspow", 0.742, 0.0235},
                        {"ergun", 0.742, 0.0235},
                        {"wen_yu", 0.584, 0.0235},
                        {"di_felice", 0.609, 0.0235},
                        {"rong", 0.635, 0.0235},
                        {"koch_hill", 0.603, 0.0235},
                        {"beetstra", 0.624, 0.0235},
                        {"tang", 0.534, 0.0235},
                        {"tenneti", 0.553, 0.05},
                        {"richardson_zaki", 0.5677, 0.05},
                        {"richardson_zaki", 0.5677, 0.05, "B"},
                        {"richardson_zaki", 0.0, 0.05, "Bfull"}}; // eps: from equilibriumSlip
    const double width = 0.048, height = 0.096, d = 5.88e-3, U = 0.132;
    for (auto [name, table, filter, modelType] : laws) {
        const fluid::DragLaw& law = *fluid::findDragLaw(name);
        const bool bfull = std::string(modelType) == "Bfull";
        if (table == 0.0) table = impliedVoidFraction(law, U, bfull); // where the law carries the bed at U
        EXPECT_NEAR(equilibriumSlip(law, table, bfull), U, 0.01 * U)
            << name << ": the law against its homogeneous equilibrium";
        // N spheres for the table's eps on a jittered lattice.
        const int count = int(std::lround((1.0 - table) * width * width * height / (pi / 6.0 * d * d * d)));
        const double eps = 1.0 - count * pi / 6.0 * d * d * d / (width * width * height);
        test::TempDir dir("periodic-bed");
        writeJitteredLattice(dir.path / "bed.csv", count, width, height, d);
        Scene s = loadSceneText(periodicBedScene(name, filter, modelType), dir.path / "bed.toml", builtinRegistry());
        prepareScene(s, false);
        World& w = *s.world;
        std::vector<Stage> settle{s.stages[0]};
        ASSERT_EQ(runStages(w, settle, false, {}).status, RunStatus::Completed) << name;
        const double meanVz = meanVerticalVelocity(w, 2.0), slip = U - eps * meanVz;
        const double implied = impliedVoidFraction(law, slip, bfull);
        std::cout << name << " (model " << modelType << "): eps " << eps << ", <v_z> " << meanVz << " m/s, slip "
                  << slip << " m/s, implied eps " << implied << " (table " << table << ")\n";
        EXPECT_NEAR(implied, table, 0.02 * table) << name << " model " << modelType;
    }
}

// A fluidized run restarted from its checkpoint continues bitwise (docs/fluid.md, "Restarts"):
// the checkpoint falls between two fluid steps, so it carries the held forces, the implicit
// drag's impulse of the interval, the fields, the drag fluctuation's process, and with `overlap` a
// solved step not yet installed.
TEST(FluidCoupling, ARestartFromTheCheckpointContinuesBitwise)
{
    // Cells of d: the filter is direct (sections of 15 cells); of 1.3 mm: by conjugate gradients
    // (sections of about 300 cells), whose warm starts the checkpoint carries.
    struct Case {
        std::string model, keys, cell = "5.88e-3";
    };
    const std::vector<Case> cases = {{"plug", ""},
                                     {"axial", ""},
                                     {"volume_averaged", ""},
                                     {"volume_averaged", "turbulence = \"k_epsilon\"\n"},
                                     {"volume_averaged", "drag_fluctuation = 0.3\n"},
                                     {"plug", "", "1.3e-3"}};
    for (const auto& [model, keys, cell] : cases)
        for (const bool overlap : {false, true}) {
            const std::string name =
                model + (keys.empty() ? "" : " with " + keys) + ", cells of " + cell + (overlap ? ", overlapped" : "");
            test::TempDir dir("fluid-restart");
            const std::string text = kMaterials + R"(
[scene]
name = "restart"
)" + glassInPipe(40) + R"(
[fluid]
region = "cylinder"
radius = 0.0127
bottom = 0.0
top = 0.1
cell_size = )" + cell + R"(
model = ")" + model + "\"\n" + keys + R"(
inlet_velocity = 0.1
ramp_time = 0.02
coupling_interval = 7
force_update = "fluid_step"
overlap = )" + (overlap ? "true" : "false") +
                                     R"(
[checkpoint]
interval = 0.031
[[stage]]
duration = 0.05
)";
            const auto scene = dir.path / "restart.toml";
            std::ofstream(scene) << text;
            RunOptions opt;
            opt.outputPath = dir.path / "straight.h5";
            Session straight = runScene(scene, opt);
            ASSERT_EQ(straight.outcome.status, RunStatus::Completed) << name << ": " << straight.outcome.message;
            const auto ck = dir.path / "straight.checkpoint.h5";
            ASSERT_TRUE(std::filesystem::exists(ck)) << name;

            opt.outputPath = dir.path / "resumed.h5";
            opt.restartFrom = ck;
            Session resumed = runScene(scene, opt);
            ASSERT_EQ(resumed.outcome.status, RunStatus::Completed) << name << ": " << resumed.outcome.message;
            const World &a = *straight.scene.world, &b = *resumed.scene.world;
            // The filter's path each case is meant to take (fluid::VoidSettings::directSectionLimit).
            const fluid::FluidView* fluid = nullptr;
            for (const auto& p : a.plugins)
                if (const auto* f = dynamic_cast<const fluid::FluidView*>(p.get())) fluid = f;
            ASSERT_NE(fluid, nullptr) << name;
            EXPECT_EQ(fluid->grid().cellsPerLayer() > 256, cell == "1.3e-3") << name;
            EXPECT_EQ(b.step, a.step) << name;
            EXPECT_GT(a.particles.implicitForce.coefficient(0), 0.0) << name; // the fluid did act
            EXPECT_EQ(b.stateHash(), a.stateHash()) << name;
        }
}

TEST(FluidCoupling, BigParticleSpheresOnTheWallDoNotBlowTheFluidUp)
{
    // The blow-up of the big_particle scheme (tests/data/scenes/big_particle_on_the_wall.toml):
    // 300 spheres settling, no flow yet. Before the point deposits left out the points beyond
    // the wall and relieved packed cells, 185 cells clipped at the first fluid step and the
    // fluid in a cell 1 % open ran away (12 m/s at t = 0.031 s, 1e30 m/s two steps later).
    RunOptions opt;
    const Session s = runScene(test::sourceDir() / "tests/data/scenes/big_particle_on_the_wall.toml", opt);
    ASSERT_EQ(s.outcome.status, RunStatus::Completed) << s.outcome.message;
    const auto& P = s.scene.world->particles;
    double fastest = 0.0;
    for (const Vec3& v : P.velocity) fastest = std::max(fastest, norm(v));
    // Settling for 0.1 s from rest: at most g t = 0.98 m/s (drag only slows them).
    EXPECT_LT(fastest, 0.98);
    EXPECT_EQ(s.scene.world->probes.at("fluid/clipped_cells"), 0.0);
}
