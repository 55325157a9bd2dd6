// The `pellet` command end to end: exit codes, the generated TOML reference, every case
// under scenarios/cases passes `pellet check`, and a run restarted from its own checkpoint
// plugin ends in the same state as the uninterrupted run.

#include "support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace {

struct Result {
    int code;
    std::string out;
};

/// pellet with args in cwd; with fileSizeKib > 0 under that file-size limit (ulimit -f): every
/// write beyond it fails with EFBIG, as on a full disk.
Result shell(const std::string& args, const std::filesystem::path& cwd = {}, int fileSizeKib = 0)
{
    const std::string pellet = std::string(PELLET_BINARY) + " " + args;
    const std::string cmd =
        (cwd.empty() ? "" : "cd '" + cwd.string() + "' && ") +
        (fileSizeKib > 0 ? "bash -c 'ulimit -f " + std::to_string(fileSizeKib) + "; exec " + pellet + "'" : pellet) +
        " 2>&1";
    std::FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string readAll(const std::filesystem::path& p)
{
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string hashLine(const std::string& out)
{
    const auto at = out.find("state hash");
    return at == std::string::npos ? "" : out.substr(at, out.find('\n', at) - at);
}

} // namespace

TEST(Cli, BadScenesExitWithCodeTwo)
{
    pellet::test::TempDir dir("cli-bad");
    for (const auto& e : std::filesystem::directory_iterator(pellet::test::sourceDir() / "tests/data/bad_scenes")) {
        const Result r = shell("run " + e.path().string() + " --quiet", dir.path);
        EXPECT_EQ(r.code, 2) << e.path().filename() << ": " << r.out;
        EXPECT_NE(r.out.find("error: "), std::string::npos) << r.out;
        EXPECT_TRUE(std::filesystem::is_empty(dir.path)) << e.path().filename() << " left a file behind";
    }
    EXPECT_EQ(shell("run /nonexistent/scene.toml").code, 2);
    // A bad scene leaves no log; an output path that is a folder, even an empty one, is refused
    // and the folder left as it was.
    const auto bad = pellet::test::sourceDir() / "tests/data/bad_scenes/density_nan.toml";
    EXPECT_EQ(shell("run " + bad.string() + " --quiet --log " + (dir.path / "run.jsonl").string()).code, 2);
    EXPECT_TRUE(std::filesystem::is_empty(dir.path)) << "a log was left behind";
    std::filesystem::create_directory(dir.path / "folder.h5");
    const auto good = pellet::test::sourceDir() / "tests/data/scenes/pour_checkpointed.toml";
    const Result folder = shell("run " + good.string() + " --quiet --out " + (dir.path / "folder.h5").string());
    EXPECT_EQ(folder.code, 2) << folder.out;
    EXPECT_NE(folder.out.find("is a folder (--out)"), std::string::npos) << folder.out;
    EXPECT_TRUE(std::filesystem::is_directory(dir.path / "folder.h5"));
    EXPECT_TRUE(std::filesystem::is_empty(dir.path / "folder.h5"));
    std::filesystem::remove(dir.path / "folder.h5");
    std::ofstream(dir.path / "not.h5") << "text";
    const Result a = shell("analyze " + (dir.path / "not.h5").string());
    EXPECT_EQ(a.code, 2);
    EXPECT_NE(a.out.find("not an HDF5 file"), std::string::npos) << a.out;
    EXPECT_EQ(shell("frobnicate").code, 2);
}

TEST(Cli, CheckRefusesWhatTheFluidsSetUpWouldRefuse)
{
    // `pellet check` sets up the plugins that write no files: CFDEM's big particle on cells
    // larger than d/2 is refused there, naming the key, as `pellet run` refuses it.
    const auto scene = pellet::test::sourceDir() / "scenarios/study/validation_cfdem.toml";
    const Result r = shell("check " + scene.string() + " --set fluid.cell_size=0.004");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("[fluid] cell_size"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("at most d/2"), std::string::npos) << r.out;
}

TEST(Cli, ARunTheFluidBlowsUpSaysSoAndSuggestsNoShorterStep)
{
    // CFDEM's big particle with d eps/dt in continuity on 1.1-ms fluid steps: at the eighth fluid
    // step the pressure increment that absorbs a cell's jump of eps throws a sphere into the
    // wall (docs/study.md, "The CFDEM mode's fluid step"). The error names the fluid, the
    // particle and the field; a shorter DEM step would not help, so none is suggested.
    pellet::test::TempDir dir("cli-fluid-blowup");
    const auto scene = (pellet::test::sourceDir() / "scenarios/study/validation_cfdem.toml").string();
    const Result r = shell("run " + scene + " --quiet --threads 2 --out " + (dir.path / "x.h5").string() +
                           " --set fluid.coupling_interval=25 --set fluid.void_fraction_rate=true"
                           " --set stage.ramp.duration=0.01 --set stage.fluidized.duration=0.01");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("the fluid drove it"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("pressure gradient"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("times its weight"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(cell "), std::string::npos) << r.out; // which cell
    EXPECT_EQ(r.out.find("suggested dt"), std::string::npos) << r.out;
}

TEST(Cli, ADragConstantIsCheckedAndBelongsToTheScenesLaw)
{
    // The main job's law is Richardson-Zaki: its exponent may be set within its range; Wen-Yu's
    // exponent is another law's constant.
    const auto scene = (pellet::test::sourceDir() / "scenarios/study/validation.toml").string();
    const Result set = shell("check " + scene + " --set fluid.richardson_zaki_exponent=2.6");
    EXPECT_EQ(set.code, 0) << set.out;
    EXPECT_NE(set.out.find("richardson_zaki (richardson_zaki_exponent = 2.6)"), std::string::npos) << set.out;
    // The fluid's summary line: the step is the coupling interval (50) times dt (4.402e-05 s).
    EXPECT_NE(set.out.find("fluid step         0.002201 s (every 50 DEM steps)"), std::string::npos) << set.out;
    const Result other = shell("check " + scene + " --set fluid.wen_yu_exponent=3");
    EXPECT_EQ(other.code, 2) << other.out;
    EXPECT_NE(other.out.find("key 'wen_yu_exponent'"), std::string::npos) << other.out;
    EXPECT_NE(other.out.find("this scene's law is \"richardson_zaki\""), std::string::npos) << other.out;
    const Result range = shell("check " + scene + " --set fluid.richardson_zaki_exponent=7");
    EXPECT_EQ(range.code, 2) << range.out;
    EXPECT_NE(range.out.find("allowed: [1, 6]"), std::string::npos) << range.out;
    const Result noLibrary = shell("check " + scene + " --set fluid.drag_library_constants=[1.0]");
    EXPECT_EQ(noLibrary.code, 2) << noLibrary.out;
    EXPECT_NE(noLibrary.out.find("this scene has no drag_library"), std::string::npos) << noLibrary.out;
}

TEST(Cli, TomlReferenceIsCurrent)
{
    const Result r = shell("info --markdown");
    ASSERT_EQ(r.code, 0);
    EXPECT_EQ(r.out, readAll(pellet::test::sourceDir() / "docs/toml-reference.md"))
        << "regenerate: build/release/scenarios/pellet info --markdown > docs/toml-reference.md";
    const Result sweep = shell("info --markdown --sweep");
    EXPECT_EQ(sweep.code, 0);
    EXPECT_EQ(sweep.out, readAll(pellet::test::sourceDir() / "docs/sweep-reference.md"))
        << "regenerate: build/release/scenarios/pellet info --markdown --sweep > docs/sweep-reference.md";
}

TEST(Cli, EveryCaseIsValid)
{
    for (const char* folder : {"scenarios/cases", "scenarios/study"})
        for (const auto& e : std::filesystem::recursive_directory_iterator(pellet::test::sourceDir() / folder)) {
            if (e.path().extension() != ".toml") continue;
            const bool sweep = e.path().parent_path().filename() == "sweeps"; // sweep files: every case
            const Result r = shell((sweep ? "sweep --dry-run --out unused " : "check ") + e.path().string());
            EXPECT_EQ(r.code, 0) << e.path() << ": " << r.out;
            EXPECT_NE(r.out.find(sweep ? "estimated CPU time" : "Rayleigh time"), std::string::npos);
        }
}

TEST(Cli, AnalyzeReportsWhatCarriesTheSettledPipe)
{
    // The settled dry pipe at rest (tests/analysis: the bottom and the wall carry its weight to
    // 0.5 %): in the report's support series, one value per time-series sample, the bottom's and
    // the wall's shares add up to 1 at the end; the wall layer has one value per snapshot.
    pellet::test::TempDir dir("cli-analyze");
    const auto output = pellet::test::runSettledPipe(dir);
    ASSERT_EQ(shell("analyze " + output.string()).code, 0);
    const std::string check =
        "/usr/bin/python3 -c \"import json, sys; a = json.load(open(sys.argv[1])); s = a['support']; "
        "n = len(s['time']); ok = n > 10 and len(s['bottom_share']) == n and len(s['wall_share']) == n "
        "and abs(s['bottom_share'][-1] + s['wall_share'][-1] - 1) < 5e-3 "
        "and len(a['wall_layer']['value']) == len(a['bed_height']['time']); sys.exit(0 if ok else 1)\" '" +
        output.string() + ".analysis.json'";
    EXPECT_EQ(std::system(check.c_str()), 0) << check;
}

// `--set` is the file edited: the same state, whether a list's table is named by its index or
// its name; a misspelt key is refused like the file's, named, with nothing written.
TEST(Cli, SetOverridesAKeyAsEditingTheFileWould)
{
    pellet::test::TempDir dir("cli-set");
    const auto scene = pellet::test::sourceDir() / "tests/data/scenes/pour_checkpointed.toml";
    std::string text = readAll(scene);
    const std::string from = "duration = 0.006", to = "duration = 0.003";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), to);
    text.replace(text.find("count = 500"), 11, "count = 200");
    const auto edited = dir.path / "edited.toml";
    std::ofstream(edited) << text;
    const Result byFile = shell("run " + edited.string() + " --out " + (dir.path / "file.h5").string());
    const Result byIndex = shell("run " + scene.string() + " --set stage.0.duration=0.003 --set insert.0.count=200" +
                                 " --out " + (dir.path / "index.h5").string());
    const Result byName = shell("run --set stage.pour.duration=0.003 " + scene.string() +
                                " --set insert.0.count=200 --out " + (dir.path / "name.h5").string());
    ASSERT_EQ(byFile.code, 0) << byFile.out;
    ASSERT_EQ(byIndex.code, 0) << byIndex.out;
    ASSERT_EQ(byName.code, 0) << byName.out;
    ASSERT_FALSE(hashLine(byFile.out).empty());
    EXPECT_EQ(hashLine(byIndex.out), hashLine(byFile.out));
    EXPECT_EQ(hashLine(byName.out), hashLine(byFile.out));
    const Result plain = shell("check " + scene.string());
    EXPECT_NE(plain.out.find("0.006 s"), std::string::npos) << plain.out; // the file itself is unchanged

    pellet::test::TempDir empty("cli-set-bad");
    for (const auto& [set, expect] :
         {std::pair{"stage.0.duraton=1", "key 'duraton' (from --set): unknown key (did you mean 'duration'?)"},
          std::pair{"stage.3.duration=1", "[[stage]] has no table #3"},
          std::pair{"stage.pour.duration=abc", "key 'duration' (from --set): expected a number"},
          std::pair{"insert.0.count=-5", "key 'count' (from --set): value -5 is out of range"},
          std::pair{"duration=1", "expected a dotted path"}, std::pair{"stage.0.duration", "expected KEY=VALUE"}}) {
        const Result r = shell("run " + scene.string() + " --set " + set, empty.path);
        EXPECT_EQ(r.code, 2) << set << ": " << r.out;
        EXPECT_NE(r.out.find(expect), std::string::npos) << set << ": " << r.out;
    }
    EXPECT_TRUE(std::filesystem::is_empty(empty.path));
}

TEST(Cli, RestartFromTheCheckpointPluginContinuesBitwise)
{
    pellet::test::TempDir dir("cli-restart");
    const auto scene = pellet::test::sourceDir() / "tests/data/scenes/pour_checkpointed.toml";
    const Result full = shell("run " + scene.string() + " --out " + (dir.path / "full.h5").string());
    ASSERT_EQ(full.code, 0) << full.out;
    // The scene has no [output]: --out names the checkpoint only, and pellet says so.
    EXPECT_NE(full.out.find("has no [output] table: no output file is written"), std::string::npos) << full.out;
    EXPECT_FALSE(std::filesystem::exists(dir.path / "full.h5"));
    // The checkpoint file holds the state at the last multiple of its interval before the end.
    const auto ck = dir.path / "full.checkpoint.h5";
    ASSERT_TRUE(std::filesystem::exists(ck));
    const Result resumed =
        shell("run " + scene.string() + " --restart " + ck.string() + " --out " + (dir.path / "resumed.h5").string());
    ASSERT_EQ(resumed.code, 0) << resumed.out;
    ASSERT_FALSE(hashLine(full.out).empty());
    EXPECT_EQ(hashLine(resumed.out), hashLine(full.out));
}

TEST(Cli, ABlownUpRunStopsWithADiagnosisAndKeepsItsLastCheckpoint)
{
    pellet::test::TempDir dir("cli-blowup");
    const auto out = dir.path / "b.h5";
    const Result r = shell("run " + (pellet::test::sourceDir() / "tests/data/scenes/blowup.toml").string() +
                           " --quiet --out " + out.string());
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("passing through"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("particles 0 and 1"), std::string::npos) << r.out; // which contact
    EXPECT_NE(r.out.find("suggested dt"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)); // nothing looks complete
    EXPECT_TRUE(std::filesystem::exists(out.string() + ".partial"));
    EXPECT_TRUE(std::filesystem::exists(dir.path / "b.checkpoint.h5")); // the last good state
}

// A complete run leaves its output and the sidecar whole (no temporary names); a later run to
// the same name that fails takes both away with it, so no sidecar points at nothing.
TEST(Cli, TheSidecarGoesWithItsOutput)
{
    pellet::test::TempDir dir("cli-sidecar");
    const auto out = dir.path / "p.h5";
    const auto good = pellet::test::sourceDir() / "scenarios/cases/pipe_settle.toml";
    const Result r = shell("run " + good.string() + " --quiet --set stage.0.duration=0.01 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(std::filesystem::exists(out));
    EXPECT_TRUE(std::filesystem::exists(out.string() + ".xdmf"));
    EXPECT_NE(readAll(out.string() + ".xdmf").find("</Xdmf>"), std::string::npos);
    for (const auto& e : std::filesystem::directory_iterator(dir.path))
        EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
    const Result failed = shell("run " + (pellet::test::sourceDir() / "tests/data/scenes/blowup.toml").string() +
                                " --quiet --out " + out.string());
    EXPECT_EQ(failed.code, 3) << failed.out;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_FALSE(std::filesystem::exists(out.string() + ".xdmf"));
}

// Writes that fail (a full disk, here a file-size limit) end the run with a message and a
// non-zero exit: the output stays *.partial, the last whole checkpoint stays, and an analysis
// that cannot be written leaves the earlier one.
TEST(Cli, AFailedWriteLeavesNoDamagedFileUnderItsFinalName)
{
    pellet::test::TempDir dir("cli-full");
    const auto pour = pellet::test::sourceDir() / "tests/data/scenes/pour_checkpointed.toml";
    ASSERT_EQ(shell("run " + pour.string() + " --quiet --out a.h5", dir.path).code, 0);
    const auto checkpoint = dir.path / "a.checkpoint.h5";
    const std::string good = readAll(checkpoint);
    ASSERT_GT(good.size(), 100u * 1024u); // larger than the limit below
    const Result r = shell("run " + pour.string() + " --quiet --out a.h5", dir.path, 100);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("is kept"), std::string::npos) << r.out;
    EXPECT_EQ(readAll(checkpoint), good); // the previous checkpoint, byte for byte
    for (const auto& e : std::filesystem::directory_iterator(dir.path))
        EXPECT_EQ(e.path().string().find(".writing"), std::string::npos) << e.path();
    EXPECT_EQ(shell("run " + pour.string() + " --quiet --out a.h5 --restart " + checkpoint.string(), dir.path).code, 0);

    const auto pipe = pellet::test::sourceDir() / "scenarios/cases/pipe_settle.toml";
    const std::string short_ = " --quiet --set stage.0.duration=0.01 --set insert.0.count=50 --out p.h5";
    const Result out = shell("run " + pipe.string() + short_, dir.path, 16);
    EXPECT_EQ(out.code, 1) << out.out;
    EXPECT_NE(out.out.find("cannot write"), std::string::npos) << out.out;
    EXPECT_FALSE(std::filesystem::exists(dir.path / "p.h5"));
    EXPECT_FALSE(std::filesystem::exists(dir.path / "p.h5.xdmf"));

    ASSERT_EQ(shell("run " + pipe.string() + short_, dir.path).code, 0);
    ASSERT_EQ(shell("analyze p.h5", dir.path).code, 0);
    const std::string report = readAll(dir.path / "p.h5.analysis.json");
    ASSERT_GT(report.size(), 2048u);
    const Result a = shell("analyze p.h5", dir.path, 2);
    EXPECT_EQ(a.code, 1) << a.out;
    EXPECT_EQ(readAll(dir.path / "p.h5.analysis.json"), report);
    EXPECT_FALSE(std::filesystem::exists(dir.path / "p.h5.analysis.json.partial"));

    // A log on a full device: the run is not called a success.
    const Result log = shell("run " + pipe.string() + short_ + " --log /dev/full", dir.path);
    EXPECT_EQ(log.code, 1) << log.out;
    EXPECT_NE(log.out.find("cannot write the log file /dev/full"), std::string::npos) << log.out;
}
