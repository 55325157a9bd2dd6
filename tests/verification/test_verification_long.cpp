// The long verification benchmarks (CTest label "long"): the energy of the elastic gas over
// 1e5 steps, packing fractions of poured beds, and the Janssen saturation in a wide tube.

#include "cases.hpp"

#include <gtest/gtest.h>

using namespace pellet::verification;

namespace {
void expectAll(const Results& r)
{
    ASSERT_FALSE(r.checks.empty());
    for (const auto& c : r.checks)
        EXPECT_TRUE(c.passed()) << c.benchmark << ": " << c.quantity << ": expected " << c.expected << ", measured "
                                << c.measured << " (error " << c.error() << ", tolerance " << c.tolerance << "; "
                                << c.source << ")";
}
} // namespace

TEST(ConservationLong, EnergyOfTheElasticGasOver1e5Steps) { expectAll(energy(false)); }
TEST(Packing, PouredBedsReachThePublishedSolidFractions) { expectAll(packing(false)); }
TEST(Janssen, BottomLoadSaturatesWithFillHeight) { expectAll(janssen(false)); }
