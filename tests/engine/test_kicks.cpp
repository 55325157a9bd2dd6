// The half kicks four particles at a time (engine/src/kicks.hpp, FourLanes) give the same bits as
// one at a time (OneLane): velocities, spins, positions, the implicit force's impulses, the
// zeroed forces, the largest displacement and the finiteness probes, with and without the
// implicit force and with fixed particles among the lanes.
#include "kicks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

using namespace pellet;

namespace {

ParticleStore randomStore(std::size_t n, bool implicit, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vec = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
    ParticleStore P;
    for (std::size_t i = 0; i < n; ++i) {
        ParticleInit p;
        p.position = vec(), p.velocity = vec(), p.omega = vec();
        p.radius = 1e-3 * (1.5 + u(rng)), p.density = 2500.0;
        p.flags = i % 7 == 3 ? kFlagFixed : kFlagNone;
        P.add(p);
        P.force.back() = vec(), P.torque.back() = vec();
    }
    if (implicit) {
        P.enableImplicitForce();
        for (std::size_t i = 0; i < n; ++i) {
            const double K = 1e-3 * (1.0 + u(rng));
            P.implicitForce.set(i, K, vec());
            P.implicitForce.kickColumns().impulse[i] = 1e-6 * vec(); // an impulse already accumulated
        }
    }
    return P;
}

bool sameBits(const std::vector<Vec3>& a, const std::vector<Vec3>& b)
{
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

/// Both half kicks over the whole store, four at a time while four remain (four = true) or one
/// at a time; returns the largest squared displacement and the two probes.
template <bool Implicit> std::array<double, 3> kickAll(ParticleStore& P, const std::vector<Vec3>& ref, bool four)
{
    using kicks::FourLanes, kicks::OneLane;
    const kicks::Columns<Implicit> c(P);
    const double h = 2e-5, dt = 4e-5;
    FourLanes::Value max4{}, probe4{}, second4{};
    double max2 = 0.0, probe = 0.0, second = 0.0;
    std::size_t i = 0;
    if (four)
        for (; i + 4 <= P.size(); i += 4) kicks::firstHalf<FourLanes>(c, ref.data(), i, h, dt, max4, probe4);
    for (; i < P.size(); ++i) kicks::firstHalf<OneLane>(c, ref.data(), i, h, dt, max2, probe);
    i = 0;
    if (four)
        for (; i + 4 <= P.size(); i += 4) kicks::secondHalf<FourLanes>(c, i, h, second4);
    for (; i < P.size(); ++i) kicks::secondHalf<OneLane>(c, i, h, second);
    return {std::max(max2, FourLanes::maximum(max4)), probe + FourLanes::sum(probe4), second + FourLanes::sum(second4)};
}

} // namespace

TEST(Kicks, FourLanesGiveTheBitsOfOneAtATime)
{
    for (const bool implicit : {false, true})
        for (const std::size_t n : {std::size_t(4), std::size_t(13), std::size_t(64)}) {
            ParticleStore a = randomStore(n, implicit, 17 + n), b = randomStore(n, implicit, 17 + n);
            std::vector<Vec3> ref = a.position;
            for (Vec3& x : ref) x = x + Vec3{1e-4, -2e-4, 3e-4};
            const auto ma = implicit ? kickAll<true>(a, ref, true) : kickAll<false>(a, ref, true);
            const auto mb = implicit ? kickAll<true>(b, ref, false) : kickAll<false>(b, ref, false);
            const std::string label = std::string(implicit ? "implicit, " : "") + std::to_string(n) + " particles";
            EXPECT_TRUE(sameBits(a.velocity, b.velocity)) << label;
            EXPECT_TRUE(sameBits(a.omega, b.omega)) << label;
            EXPECT_TRUE(sameBits(a.position, b.position)) << label;
            EXPECT_TRUE(sameBits(a.force, b.force)) << label;
            EXPECT_TRUE(sameBits(a.torque, b.torque)) << label;
            if (implicit) {
                EXPECT_TRUE(sameBits(a.implicitForce.impulses(), b.implicitForce.impulses())) << label;
            }
            EXPECT_EQ(ma[0], mb[0]) << label << ": the largest displacement";
            EXPECT_EQ(ma[1], 0.0) << label; // finite: the probes' sums are zero
            EXPECT_EQ(ma[2], 0.0) << label;
            // The kicks did move them, and left the fixed ones where they were.
            const ParticleStore fresh = randomStore(n, implicit, 17 + n);
            EXPECT_NE(a.velocity[0].x, fresh.velocity[0].x) << label;
            EXPECT_EQ(a.position[3].x, fresh.position[3].x) << label;
            EXPECT_EQ(a.velocity[3].x, fresh.velocity[3].x) << label;
        }
}

TEST(Kicks, ANonFiniteStateShowsInTheProbeInEitherPath)
{
    for (const bool four : {false, true}) {
        ParticleStore P = randomStore(8, false, 3);
        P.force[5].y = std::numeric_limits<double>::infinity();
        const auto m = kickAll<false>(P, P.position, four);
        EXPECT_FALSE(std::isfinite(m[1])) << (four ? "four lanes" : "one lane");
    }
}
