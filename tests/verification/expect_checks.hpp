#pragma once
// Asserts every check of a verification benchmark, with its expectation and source on failure.

#include "cases.hpp"

#include <gtest/gtest.h>

inline void expectAll(const pellet::verification::Results& r)
{
    ASSERT_FALSE(r.checks.empty());
    for (const auto& c : r.checks)
        EXPECT_TRUE(c.passed()) << c.benchmark << ": " << c.quantity << ": expected " << c.expected << ", measured "
                                << c.measured << " (error " << c.error() << ", tolerance " << c.tolerance << "; "
                                << c.source << ")";
}
