// The study's scenes (scenarios/study/), shortened: what each must show in a few seconds of flow.
#include "pellet/plugins/h5.hpp"
#include "session.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>

using namespace pellet;

namespace {

constexpr double pi = std::numbers::pi;

/// The text of scenarios/study/<file>.
std::string studyScene(const std::string& file)
{
    std::ifstream in(test::sourceDir() / "scenarios/study" / file);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Replaces the first `from` in text by `to`; false if text has none.
bool replaceOnce(std::string& text, const std::string& from, const std::string& to)
{
    const auto at = text.find(from);
    if (at == std::string::npos) return false;
    text.replace(at, from.size(), to);
    return true;
}

} // namespace

TEST(StudyScenes, AShortenedValidationStaysWithinFivePercentOfItsOwnSixtySecondMean)
{
    // scenarios/study/validation.toml with a 12 s hold instead of 60 s: the mean of max(z + r)
    // from the end of the ramp plus 2 s. Its full run (the main job, docs/study.md) holds
    // 4.84 cm over the 60 s hold; four insertion seeds give 4.83-4.86 cm, H(t) fluctuates by 0.07 cm.
    test::TempDir dir("validation");
    std::string text = studyScene("validation.toml");
    ASSERT_TRUE(replaceOnce(text, "duration = 60.0", "duration = 12.0"));
    const auto scene = dir.path / "validation.toml";
    std::ofstream(scene) << text;
    RunOptions opt;
    opt.outputPath = dir.path / "validation.h5";
    const Session run = runScene(scene, opt);
    ASSERT_EQ(run.outcome.status, RunStatus::Completed) << run.outcome.message;
    const auto file = h5::openFile(opt.outputPath->string());
    const auto series = h5::openGroup(file, "timeseries");
    const auto t = h5::read<double>(series, "time"), top = h5::read<double>(series, "top");
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] >= 3.8) sum += top[k], ++n;
    ASSERT_GT(n, 500u);
    EXPECT_NEAR(sum / double(n), 0.0484, 0.05 * 0.0484);
    std::cout << "mean H over the shortened hold: " << 100 * sum / double(n) << " cm\n";
}

namespace {

/// scenarios/study/shell_prepared.toml with the particle file of N spheres, inlet velocity U and
/// a hold of `hold` seconds, run in dir; the session at its end.
Session runPreparedShell(const test::TempDir& dir, int n, double u, double hold)
{
    std::string text = studyScene("shell_prepared.toml");
    const auto replace = [&](const std::string& from, const std::string& to) {
        EXPECT_TRUE(replaceOnce(text, from, to)) << from;
    };
    const auto csv = test::sourceDir() / ("scenarios/study/prepared/shell_N" + std::to_string(n) + ".csv");
    std::string quoted = "\""; // appended piecewise: gcc 12 warns (-Wrestrict) on "\"" + s + "\""
    quoted += csv.string();
    quoted += '"';
    replace("\"prepared/shell_N300.csv\"", quoted);
    replace("inlet_velocity = 0.132", "inlet_velocity = " + std::to_string(u));
    replace("duration = 60.0", "duration = " + std::to_string(hold));
    const auto scene = dir.path / "shell.toml";
    std::ofstream(scene) << text;
    RunOptions opt;
    opt.outputPath = dir.path / "shell.h5";
    return runScene(scene, opt);
}

double highestTop(const World& w)
{
    double top = 0.0;
    for (std::size_t i = 0; i < w.particles.size(); ++i)
        top = std::max(top, w.particles.position[i].z + w.particles.radius[i]);
    return top;
}

} // namespace

TEST(StudyScenes, APreparedShellHoldsAtTheStudysVelocityAndAShortOneIsLiftedFaster)
{
    // docs/study.md, "Prepared shells": a hexagonal wall lattice of 300 spheres (30 rings, top at
    // 15.11 cm) stays at rest at U = 0.132 m/s, the fluid taking the open core and carrying only
    // part of the buoyant weight (0.350 W' over the 60-s hold, sweeps/shell_melting.toml; a shell
    // at rest has reached that share by the end of the ramp); 100 spheres (10 rings, 5.11 cm) are
    // lifted and fluidized at 0.2 m/s (7.8 cm over the hold). 8 s holds.
    test::TempDir dir("shell");
    {
        const Session tall = runPreparedShell(dir, 300, 0.132, 8.0);
        ASSERT_EQ(tall.outcome.status, RunStatus::Completed) << tall.outcome.message;
        const World& w = *tall.scene.world;
        EXPECT_NEAR(highestTop(w), 0.1511, 0.001) << "the lattice moved";
        double fastest = 0.0, weight = 0.0;
        for (std::size_t i = 0; i < w.particles.size(); ++i) {
            fastest = std::max(fastest, norm(w.particles.velocity[i]));
            weight += w.particles.mass[i] * 9.81 * (1.0 - 1000.0 / 2330.0);
        }
        EXPECT_LT(fastest, 1e-3) << "a shell at rest";
        const double carried = w.probes.at("fluid/pressure_drop") * pi * 0.0127 * 0.0127 / weight;
        EXPECT_NEAR(carried, 0.350, 0.02) << "the fluid's share of a shell at rest";
        std::cout << "the fluid carries " << carried << " of the prepared shell's buoyant weight\n";
    }
    const Session shortShell = runPreparedShell(dir, 100, 0.2, 8.0);
    ASSERT_EQ(shortShell.outcome.status, RunStatus::Completed) << shortShell.outcome.message;
    EXPECT_GT(highestTop(*shortShell.scene.world), 0.0611) << "not lifted 1 cm above its 5.11 cm";
}

TEST(StudyScenes, TheCfdemModeSettlesWithoutTheFluidRunningAway)
{
    // scenarios/study/validation_cfdem.toml (CFDEM's big particle at alphaMin 0.1 on cells of
    // d/3: a sphere is a stair-step body of cells at eps = 0.1 among cells at 1) for its first
    // 0.15 s of settling. With one fixed predictor step the fluid ran away within 0.1 s (the
    // advection's Courant number about 5 in those cells); the scene's adaptive predictor holds it.
    test::TempDir dir("cfdem");
    std::string text = studyScene("validation_cfdem.toml");
    const auto settle = text.find("duration = 1.0");
    ASSERT_NE(settle, std::string::npos);
    text = text.substr(0, settle) + "duration = 0.15\n";
    const auto scene = dir.path / "cfdem.toml";
    std::ofstream(scene) << text;
    RunOptions opt;
    opt.outputPath = dir.path / "cfdem.h5"; // the scene's [output] would write into the working folder
    const Session run = runScene(scene, opt);
    ASSERT_EQ(run.outcome.status, RunStatus::Completed) << run.outcome.message;
    const World& w = *run.scene.world;
    double fastest = 0.0;
    for (const Vec3& v : w.particles.velocity) fastest = std::max(fastest, norm(v));
    EXPECT_LT(fastest, 9.81 * 0.15);                      // falling from rest, slowed by the fluid
    EXPECT_GT(w.probes.at("fluid/clipped_cells"), 500.0); // the stair-step bodies, as in CFDEM
    EXPECT_GT(w.probes.at("fluid/dropped_volume"), 5e-7); // about 13 % of the 1.06e-5 m^3
}
