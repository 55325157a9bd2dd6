// The analysis of outputs: bed height of a hand-made configuration, the wall loads of the
// settled dry pipe against its weight, and clear errors for files that are not whole pellet
// outputs.

#include "support.hpp"

#include "pellet/analysis/bed.hpp"
#include "pellet/plugins/h5.hpp"
#include "session.hpp"

#include <gtest/gtest.h>

#include <fstream>

using namespace pellet;
using namespace pellet::analysis;

TEST(BedHeight, HandComputedValuesOfAStaticConfiguration)
{
    Snapshot s;
    s.position = {{0, 0, 0.010}, {0, 0, 0.030}, {0, 0, 0.020}, {0, 0, 0.050}};
    s.radius = {0.002, 0.002, 0.002, 0.004};
    const double bottom = 0.001;
    // max(z + r) = 0.054; highest half by z + r: 0.054 and 0.032; centres sorted 0.01, 0.02,
    // 0.03, 0.05, the median between the 2nd and 3rd: 0.025.
    EXPECT_DOUBLE_EQ(bedHeight(s, BedHeightDefinition::parse("max_top"), bottom), 0.054 - bottom);
    EXPECT_DOUBLE_EQ(bedHeight(s, BedHeightDefinition::parse("top_fraction:0.5"), bottom), 0.043 - bottom);
    EXPECT_DOUBLE_EQ(bedHeight(s, BedHeightDefinition::parse("quantile:0.5"), bottom), 0.025 - bottom);
    EXPECT_DOUBLE_EQ(bedHeight(s, BedHeightDefinition::parse("quantile:1"), bottom), 0.050 - bottom);
    EXPECT_THROW(BedHeightDefinition::parse("top_fraction:1.5"), AnalysisError);
    EXPECT_THROW(BedHeightDefinition::parse("median"), AnalysisError);
    EXPECT_THROW(BedHeightDefinition::parse("quantile:x"), AnalysisError);
}

TEST(WallLoads, SettledPipeBottomPlusWallCarryTheWeight)
{
    test::TempDir dir("analysis");
    const auto output = test::runSettledPipe(dir);
    const OutputFile f(output);
    const Snapshot last = f.snapshot(f.snapshotCount() - 1);
    double weight = 0.0;
    for (double m : last.mass) weight += 9.81 * m;
    const WallLoads l = wallLoads(f, last.time - 0.05);
    EXPECT_GT(l.bottomVertical.samples, 10u);
    // 0.5 %: the tolerance; at rest the balance holds to far better.
    EXPECT_NEAR((l.bottomVertical.mean + l.wallVertical.mean) / weight, 1.0, 5e-3);
    EXPECT_GT(l.wallNormal.mean, l.wallTangential.mean); // the wall pushes more than it rubs (mu_w = 0.1)
    EXPECT_NEAR(l.wallTangential.mean, l.wallVertical.mean, 0.2 * l.wallVertical.mean); // friction is mostly vertical
}

TEST(OutputFile, FilesThatAreNotWholePelletOutputsGiveClearErrors)
{
    test::TempDir dir("analysis-bad");
    auto expectError = [](const std::filesystem::path& p, const std::string& what) {
        try {
            OutputFile f(p);
            ADD_FAILURE() << p << " was accepted";
        } catch (const AnalysisError& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    expectError(dir.path / "missing.h5", "no such file");
    std::ofstream(dir.path / "text.h5") << "not hdf5\n";
    expectError(dir.path / "text.h5", "not an HDF5 file");
    {
        auto f = h5::createFile((dir.path / "foreign.h5").string());
        h5::createGroup(f, "something");
    }
    expectError(dir.path / "foreign.h5", "not a pellet output");

    const auto output = test::runSettledPipe(dir);
    {
        std::ifstream in(output, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), {});
        std::ofstream(dir.path / "truncated.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    }
    expectError(dir.path / "truncated.h5", "truncated or corrupt");
    // A run that did not complete leaves NAME.partial without the complete mark.
    std::filesystem::copy_file(output, dir.path / "incomplete.h5");
    {
        const hid_t f = H5Fopen((dir.path / "incomplete.h5").string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        const hid_t g = H5Gopen2(f, "pellet", H5P_DEFAULT);
        H5Adelete(g, "complete");
        H5Gclose(g);
        H5Fclose(f);
    }
    expectError(dir.path / "incomplete.h5", "killed before pellet could close it");
    // One that pellet closed after an interruption opens with Accept::Closed, and says so.
    {
        const hid_t f = H5Fopen((dir.path / "incomplete.h5").string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        const hid_t g = H5Gopen2(f, "pellet", H5P_DEFAULT);
        const hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, 11);
        const hid_t space = H5Screate(H5S_SCALAR);
        H5Adelete(g, "status");
        const hid_t a = H5Acreate2(g, "status", type, space, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, type, "interrupted");
        H5Aclose(a), H5Sclose(space), H5Tclose(type), H5Gclose(g), H5Fclose(f);
    }
    expectError(dir.path / "incomplete.h5", "interrupted; --partial analyses it");
    const OutputFile closed(dir.path / "incomplete.h5", OutputFile::Accept::Closed);
    EXPECT_EQ(closed.status(), "interrupted");
    EXPECT_EQ(closed.snapshotCount(), OutputFile(output).snapshotCount());
    EXPECT_EQ(OutputFile(output).status(), "completed");
}

#include "pellet/analysis/regime.hpp"

TEST(Regime, TheSettledDryPipeIsAFixedBed)
{
    test::TempDir dir("regime");
    const auto output = test::runSettledPipe(dir);
    const OutputFile f(output);
    std::vector<Snapshot> window;
    for (std::size_t k = f.snapshotCount() - 3; k < f.snapshotCount(); ++k) window.push_back(f.snapshot(k));
    const auto cyl =
        std::find_if(f.walls().begin(), f.walls().end(), [](const WallInfo& w) { return w.type == "cylinder"; });
    ASSERT_NE(cyl, f.walls().end());
    const Regime r = classify(window, *cyl, bottomLevel(f.walls()));
    EXPECT_EQ(r.name, "fixed bed") << r.reason;
    EXPECT_DOUBLE_EQ(r.mobility, 0.0);
    // At D/d = 4.3 most particles touch the wall, but not all: chi between the two ends.
    EXPECT_GT(r.structureIndex, 0.1);
    EXPECT_LT(r.structureIndex, 0.9);
}
