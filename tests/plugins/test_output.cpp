// The HDF5 output holds what the run computed: the final snapshot equals the final state,
// the last time-series sample equals the final energy and loads, and the file is complete.

#include "support.hpp"

#include "pellet/plugins/h5.hpp"
#include "session.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

using namespace pellet;

// A scene over 64 kB (an attribute's limit in HDF5's compact header, where an earlier layout
// kept the text) is kept whole, with the overrides given on the command line.
TEST(Hdf5Output, KeepsALongSceneTextWholeWithItsOverrides)
{
    test::TempDir dir("output-long");
    std::ifstream in(test::sourceDir() / "tests/data/scenes/pour_checkpointed.toml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text += "\n[output]\n";
    for (int k = 0; k < 2000; ++k)
        text += "# a long comment line to take the scene past 64 kB: " + std::to_string(k) + "\n";
    ASSERT_GT(text.size(), 100000u);
    const auto scene = dir.path / "long.toml";
    std::ofstream(scene) << text;
    RunOptions opt;
    opt.outputPath = dir.path / "long.h5";
    opt.overrides = {{"stage.0.duration", "0.001"}};
    Session s = runScene(scene, opt);
    ASSERT_EQ(s.outcome.status, RunStatus::Completed);
    auto f = h5::openFile(opt.outputPath->string());
    const std::string stored = h5::readText(h5::openGroup(f, "scene"), "text");
    EXPECT_EQ(stored.substr(0, text.size()), text);
    EXPECT_NE(stored.find("# stage.0.duration = 0.001"), std::string::npos);
}

TEST(Hdf5Output, HoldsTheFinalStateAndIsMarkedComplete)
{
    test::TempDir dir("output");
    RunOptions opt;
    opt.outputPath = dir.path / "pipe.h5";
    Session s = runScene(test::sourceDir() / "scenarios/cases/pipe_settle.toml", opt);
    ASSERT_EQ(s.outcome.status, RunStatus::Completed);
    const World& w = *s.scene.world;

    auto f = h5::openFile(opt.outputPath->string());
    auto meta = h5::openGroup(f, "pellet");
    EXPECT_EQ(h5::readAttribute<std::uint8_t>(meta, "complete"), 1);
    EXPECT_EQ(h5::readStringAttribute(meta, "status"), "completed");
    EXPECT_EQ(h5::readText(h5::openGroup(f, "scene"), "text"), s.scene.text);

    hsize_t count = 0;
    H5Gget_num_objs(h5::openGroup(f, "snapshots"), &count);
    // t = 0, every 0.05 s, and the end.
    EXPECT_EQ(count, std::size_t(std::floor(w.time / 0.05)) + 2);
    char name[16];
    std::snprintf(name, sizeof name, "%06llu", static_cast<unsigned long long>(count - 1));
    auto last = h5::openGroup(h5::openGroup(f, "snapshots"), name);
    EXPECT_EQ(h5::readAttribute<std::uint64_t>(last, "step"), w.step);
    EXPECT_EQ(h5::readVec3(last, "position"), w.particles.position);
    EXPECT_EQ(h5::read<std::uint32_t>(last, "id"), w.particles.id);
    EXPECT_EQ(h5::read<std::uint32_t>(h5::openGroup(last, "contacts"), "id_a").size(), w.touchingPairs());

    auto ts = h5::openGroup(f, "timeseries");
    const auto ke = h5::read<double>(ts, "kinetic_energy");
    EXPECT_EQ(ke.back(), w.kineticEnergy());
    const auto loads = h5::read<double>(ts, "wall_normal_force", 3 * w.walls.size());
    EXPECT_EQ(loads[loads.size() - 3 * w.walls.size() + 2], w.wallLoads()[0].normal.z);
}
