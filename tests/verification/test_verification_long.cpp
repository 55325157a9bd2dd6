// The long verification benchmarks (CTest label "long"): the energy of the elastic gas over
// 1e5 steps, packing fractions of poured beds, and the Janssen saturation in a wide tube.

#include "expect_checks.hpp"

using namespace pellet::verification;

TEST(ConservationLong, EnergyOfTheElasticGasOver1e5Steps) { expectAll(energy(false)); }
TEST(Packing, PouredBedsReachThePublishedSolidFractions) { expectAll(packing(false)); }
TEST(Janssen, BottomLoadSaturatesWithFillHeight) { expectAll(janssen(false)); }
