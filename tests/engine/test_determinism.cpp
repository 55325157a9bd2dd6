// Bitwise identical results for any thread count: the same state hash with 1 and 2 threads.

#include "support.hpp"

#include "session.hpp"

#include <tbb/global_control.h>

#include <gtest/gtest.h>

using namespace pellet;

TEST(Determinism, OneAndTwoThreadsGiveTheSameBits)
{
    auto hashWith = [](std::size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        Session s = runScene(test::sourceDir() / "tests/data/scenes/pour_small.toml", {});
        EXPECT_EQ(s.outcome.status, RunStatus::Completed);
        EXPECT_GT(s.scene.world->touchingPairs(), 1000u); // a real, contact-dominated run
        return s.scene.world->stateHash();
    };
    const auto one = hashWith(1);
    EXPECT_EQ(one, hashWith(2));
    EXPECT_EQ(one, hashWith(2)); // and run to run
}
