// The verification benchmarks (analysis/verification/cases.cpp, docs/verification.md): every
// check of every benchmark must pass. Each check states its expected value, its source and its
// tolerance with the reason.

#include "expect_checks.hpp"

using namespace pellet::verification;

TEST(ChungOoi, Test1ElasticImpactOfTwoSpheres) { expectAll(chungOoi1()); }
TEST(ChungOoi, Test2ElasticImpactOnARigidWall) { expectAll(chungOoi2()); }
TEST(ChungOoi, Test3RestitutionAtAnySpeedForBothDampings) { expectAll(chungOoi3()); }
TEST(ChungOoi, Test4ObliqueImpactSlidingBranch) { expectAll(chungOoi4()); }
TEST(ChungOoi, Test5TangentialSpeedSlidingBranch) { expectAll(chungOoi5()); }
TEST(ChungOoi, Test6SpinSlidingBranch) { expectAll(chungOoi6()); }
TEST(ChungOoi, Test7OppositeSpinsDoNotSlip) { expectAll(chungOoi7()); }
TEST(ChungOoi, Test8SmallSphereOnLargeSphere) { expectAll(chungOoi8()); }
TEST(Laws, SlidingToRollingAtFiveSeventhsIndependentOfStiffnessAndDt) { expectAll(slidingToRolling()); }
TEST(Laws, RollingResistance) { expectAll(rollingResistance()); }
TEST(Conservation, EnergyAndMomentaShortRun) { expectAll(energy(true)); }
