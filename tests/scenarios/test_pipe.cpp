// The settled dry pipe (scenarios/cases/pipe_settle.toml): the bottom and the lateral wall
// together carry the bed's weight (a static balance: sum of forces on the particles = 0).

#include "support.hpp"

#include "session.hpp"

#include <gtest/gtest.h>

using namespace pellet;

TEST(PipeSettle, BottomPlusWallSupportEqualsWeight)
{
    test::TempDir dir("pipe");
    RunOptions opt;
    opt.outputPath = dir.path / "pipe.h5";
    Session s = runScene(test::sourceDir() / "scenarios/cases/pipe_settle.toml", opt);
    ASSERT_EQ(s.outcome.status, RunStatus::Completed) << s.outcome.message;
    const World& w = *s.scene.world;
    ASSERT_EQ(w.particles.size(), 300u);
    double weight = 0.0;
    for (double m : w.particles.mass) weight += 9.81 * m;
    double support = 0.0, wallShare = 0.0;
    for (std::size_t k = 0; k < w.walls.size(); ++k) {
        support -= w.wallLoads()[k].total().z; // a load pointing down is an upward support
        if (dynamic_cast<const CylinderWall*>(w.walls[k].get())) wallShare = -w.wallLoads()[k].total().z / weight;
    }
    EXPECT_NEAR(support / weight, 1.0, 5e-3); // 0.5 %: the tolerance
    EXPECT_GT(wallShare, 0.01);               // the wall carries part of it (Janssen), not nothing
    EXPECT_LT(w.kineticEnergy(), 1e-9);
    // Contacts: LIGGGHTS reports 736 unique pairs for this scene from its own initial state
    // (the pipe benchmark, E = 5e6 Pa; analysis/bench/side_by_side.sh); a random packing of the same spheres lands
    // within a few percent of it.
    EXPECT_NEAR(double(w.touchingPairs()) / 736.0, 1.0, 0.05);
    EXPECT_TRUE(std::filesystem::exists(*opt.outputPath));
    EXPECT_FALSE(std::filesystem::exists(opt.outputPath->string() + ".partial"));
    EXPECT_TRUE(std::filesystem::exists(opt.outputPath->string() + ".xdmf"));
}
