// A run restarted from a checkpoint is bitwise identical to one that was never interrupted.

#include "support.hpp"

#include "pellet/plugins/checkpoint.hpp"
#include "session.hpp"

#include <gtest/gtest.h>

using namespace pellet;

TEST(Restart, ContinuingFromACheckpointIsBitwiseIdentical)
{
    test::TempDir dir("restart");
    const auto scene = test::sourceDir() / "tests/data/scenes/pour_two_stages.toml";

    // Uninterrupted.
    Session straight = runScene(scene, {});
    ASSERT_EQ(straight.outcome.status, RunStatus::Completed);

    // Interrupted after the first stage, checkpointed, then continued in a new process state.
    const auto ck = dir.path / "ck.h5";
    {
        Scene sc = loadPrepared(scene, {}, PluginSetup::All);
        const std::vector<Stage> firstOnly(sc.stages.begin(), sc.stages.begin() + 1);
        ASSERT_EQ(runStages(*sc.world, firstOnly, false, {}).status, RunStatus::Completed);
        writeCheckpoint(*sc.world, ck);
    }
    RunOptions opt;
    opt.restartFrom = ck;
    Session resumed = runScene(scene, opt);
    ASSERT_EQ(resumed.outcome.status, RunStatus::Completed);
    EXPECT_EQ(resumed.scene.world->step, straight.scene.world->step);
    EXPECT_EQ(resumed.scene.world->stateHash(), straight.scene.world->stateHash());
    EXPECT_EQ(resumed.scene.world->touchingPairs(), straight.scene.world->touchingPairs());
}

TEST(Restart, ACheckpointOfAnotherSceneIsRefused)
{
    test::TempDir dir("restart-bad");
    const auto ck = dir.path / "ck.h5";
    {
        Scene sc = loadPrepared(test::sourceDir() / "tests/data/scenes/pour_two_stages.toml", {}, PluginSetup::All);
        sc.world->initialize();
        writeCheckpoint(*sc.world, ck);
    }
    RunOptions opt;
    opt.restartFrom = ck;
    opt.outputPath = dir.path / "out.h5";
    EXPECT_THROW(runScene(test::sourceDir() / "scenarios/cases/pipe_settle.toml", opt), SceneError);
    opt.restartFrom = dir.path / "missing.h5";
    EXPECT_THROW(runScene(test::sourceDir() / "tests/data/scenes/pour_two_stages.toml", opt), SceneError);
}
