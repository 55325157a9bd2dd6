// `pellet sweep`: the sweep file's cases (crossed and zipped axes, ranges, derived keys,
// seeds), its bad input, and whole sweeps: results, failures recorded, resumption.

#include "support.hpp"
#include "sweep_plan.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace {

using pellet::SweepPlan;

/// A sweep file beside the repository's pipe scene, so that its `scene` resolves.
SweepPlan plan(const std::string& body)
{
    const auto file = pellet::test::sourceDir() / "scenarios/study/sweeps/test.toml";
    return pellet::loadSweepText("[sweep]\nscene = \"../../cases/pipe_settle.toml\"\n" + body, file);
}

std::string valueOf(const pellet::SweepCase& c, const std::string& key)
{
    for (const auto& [k, v] : c.overrides)
        if (k == key) return v;
    return "(unset)";
}

struct Result {
    int code;
    std::string out;
};

Result runPellet(const std::string& args)
{
    std::FILE* p = popen((std::string(PELLET_BINARY) + " " + args + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::vector<std::string> lines(const std::filesystem::path& p)
{
    std::ifstream in(p);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

} // namespace

TEST(Sweep, AxesAreCrossedBetweenGroupsAndZippedWithinOne)
{
    const SweepPlan p = plan(R"(seeds = 2
first_seed = 7
[[axis]]
name = "U"
key = "fluid.inlet_velocity"
values = [0.1, 0.2, 0.3]
[[axis]]
key = "insert.0.count"
from = 100
to = 300
count = 3
integer = true
group = "U"
[[axis]]
name = "law"
key = "fluid.drag"
values = ["wen_yu", "gidaspow"]
)");
    ASSERT_EQ(p.cases.size(), 3u * 2u * 2u); // U zipped with the count, crossed with the law, 2 seeds
    EXPECT_EQ((std::vector<std::string>{"U", "insert.0.count", "law", "seed"}), p.columns);
    // The first group outermost, the seeds innermost.
    const auto& c = p.cases[5]; // U #1 (with count #1), law #0, seed #1
    EXPECT_EQ(c.id, "case-0005");
    EXPECT_EQ(valueOf(c, "fluid.inlet_velocity"), "0.2");
    EXPECT_EQ(valueOf(c, "insert.0.count"), "200");
    EXPECT_EQ(valueOf(c, "fluid.drag"), "\"wen_yu\"");
    EXPECT_EQ(valueOf(c, "scene.seed"), "8");
    EXPECT_EQ((std::vector<std::string>{"0.2", "200", "wen_yu", "8"}), c.values);
}

TEST(Sweep, LogRangesAndDerivedKeys)
{
    const SweepPlan p = plan(R"([[axis]]
name = "mu"
key = "interaction.0.friction"
from = 0.01
to = 1
count = 3
scale = "log"
[[axis]]
name = "s"
values = [0.0, 0.5]
[[derived]]
key = "insert.0.diameters"
value = "[{4e-3 * (1 - s)}, {4e-3 * (1 + s)}]"
[[derived]]
key = "interaction.1.friction"
value = "{2 * mu ^ 2 + seed}"
)");
    ASSERT_EQ(p.cases.size(), 6u);
    EXPECT_EQ(valueOf(p.cases[2], "interaction.0.friction"), "0.1"); // sqrt(0.01 * 1)
    EXPECT_EQ(valueOf(p.cases[3], "insert.0.diameters"), "[0.002, 0.006]");
    EXPECT_EQ(valueOf(p.cases[4], "interaction.1.friction"), "3"); // 2 * 1^2 + seed 1
    EXPECT_DOUBLE_EQ(pellet::evaluate("-(2 + 3) * 2 ^ 3 ^ 2 / x + sqrt(16)", {{"x", 512.0}}), -5.0 + 4.0);
    EXPECT_THROW(pellet::evaluate("2 * y", {{"x", 1.0}}), std::invalid_argument);
    EXPECT_THROW(pellet::evaluate("2 +", {}), std::invalid_argument);
}

TEST(Sweep, BadSweepFilesNameTheKey)
{
    auto message = [](const std::string& body) {
        try {
            plan(body);
        } catch (const pellet::SceneError& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_NE(message("sedds = 3\n").find("key 'sedds': unknown key (did you mean 'seeds'?)"), std::string::npos);
    EXPECT_NE(message("[[axis]]\nkey = \"a.b\"\nvalues = [1, 2]\n[[axis]]\nkey = \"c.d\"\nvalues = [1]\ngroup = "
                      "\"a.b\"\n")
                  .find("needs its 2 values, not 1"),
              std::string::npos);
    EXPECT_NE(message("[[axis]]\nkey = \"a.b\"\nfrom = 0\nto = 1\nscale = \"log\"\n").find("from > 0"),
              std::string::npos);
    EXPECT_NE(message("[[axis]]\nname = \"s\"\nvalues = [1]\n[[derived]]\nkey = \"a.b\"\nvalue = \"{2 * t}\"\n")
                  .find("'t' is not a numeric axis (known: s, seed)"),
              std::string::npos);
    EXPECT_NE(message("[[axis]]\nkey = \"a.b\"\nvalues = []\n").find("expected a non-empty list"), std::string::npos);
    EXPECT_NE(message("[sweeps]\n").find("unknown table"), std::string::npos);
    EXPECT_THROW(pellet::loadSweepText("[sweep]\nscene = \"missing.toml\"\n", "x.toml"), pellet::SceneError);
}

TEST(Sweep, RunsEveryCaseRecordsFailuresAndResumes)
{
    pellet::test::TempDir dir("sweep");
    const auto file = dir.path / "sweep.toml";
    const auto scene = pellet::test::sourceDir() / "scenarios/cases/pipe_settle.toml";
    // dt = 1e-2 s with accept_large_dt: a falling sphere passes through the bottom (exit 3).
    std::ofstream(file) << "[sweep]\nscene = \"" << scene.string() << "\"\n"
                        << "set = [\"stage.settle.duration=0.3\", \"stage.settle.min_duration=0.3\", "
                           "\"insert.0.count=15\", \"insert.0.z_max=0.03\", \"time.accept_large_dt=true\"]\n"
                           "[analyze]\nwindow = 0.1\n"
                           "[[axis]]\nkey = \"time.dt\"\nvalues = [2e-5, 1e-2, 1e-5]\n";
    const std::string args = "sweep " + file.string() + " --out " + (dir.path / "out").string() + " --jobs 2";
    const Result first = runPellet(args);
    EXPECT_EQ(first.code, 3) << first.out; // one case failed, the others' results are written
    auto rows = lines(dir.path / "out/results.csv");
    ASSERT_EQ(rows.size(), 4u) << first.out;
    EXPECT_EQ(rows[0].rfind("case,time.dt,seed,status,exit_code,wall_s,message,H,", 0), 0u) << rows[0];
    EXPECT_NE(rows[1].find(",done,0,"), std::string::npos) << rows[1];
    EXPECT_NE(rows[2].find(",failed,3,"), std::string::npos) << rows[2];
    EXPECT_NE(rows[2].find("passing through"), std::string::npos) << rows[2];
    EXPECT_NE(rows[3].find(",done,0,"), std::string::npos) << rows[3];
    // The bed height of a done case, in its column: 15 spheres of 5.88 mm settled in the 25.4 mm
    // pipe fill a little more than one layer (about 12 in a dense one).
    std::istringstream row(rows[1]);
    std::vector<std::string> f;
    for (std::string c; std::getline(row, c, ',');) f.push_back(c);
    ASSERT_GT(f.size(), 7u);
    const double height = std::stod(f[7]);
    EXPECT_GT(height, 5.88e-3);
    EXPECT_LT(height, 2.0 * 5.88e-3);

    // Again: the done cases are kept as they are, the failed one is run again (and fails again).
    const auto done = rows[1];
    const Result second = runPellet(args);
    EXPECT_EQ(second.code, 3) << second.out;
    EXPECT_NE(second.out.find("2 already done, 1 to run"), std::string::npos) << second.out;
    rows = lines(dir.path / "out/results.csv");
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[1], done);

    // A case's override that the scene refuses stops the sweep before anything runs.
    std::ofstream(file, std::ios::app) << "[[axis]]\nkey = \"insert.0.count\"\nvalues = [10, -1]\n";
    const Result bad = runPellet(args);
    EXPECT_EQ(bad.code, 2) << bad.out;
    EXPECT_NE(bad.out.find("key 'count' (from --set)"), std::string::npos) << bad.out;
    EXPECT_NE(bad.out.find("case-0001"), std::string::npos) << bad.out;
}
