// Integration: the two half kicks of velocity Verlet, translation and rotation.

#include "pellet/engine/world.hpp"

#include "kicks.hpp"
#include "pellet/engine/parallel.hpp"

#include <algorithm>
#include <cmath>

namespace pellet {

namespace {

/// Calls f.template operator()<Implicit>() with the store's implicit force as a compile-time
/// value, so that the kicks' loops carry no test of it.
template <class F> auto withImplicit(const ParticleStore& P, F&& f)
{
    return P.hasImplicitForce() ? f.template operator()<true>() : f.template operator()<false>();
}

} // namespace

bool World::firstHalfKick(double& maxDisplacement2)
{
    using kicks::FourLanes, kicks::OneLane;
    const double dt = settings.dt, h = 0.5 * settings.dt;
    auto& P = particles;
    // The largest displacement since the list was built (max is exact in any order), and a
    // finiteness probe as in secondHalfKick: a non-finite position must not reach the list.
    struct Drift {
        double max2 = 0.0, probe = 0.0;
    };
    const Drift d = withImplicit(P, [&]<bool Implicit>() {
        return orderFreeReduce(
            P.size(), Drift{},
            [&, dt, h](const IndexRange& r, Drift m) {
                const kicks::Columns<Implicit> c(P);
                const Vec3* const ref = mPairs.referencePosition.data();
                FourLanes::Value max4{}, probe4{};
                std::size_t i = r.begin();
                for (; i + FourLanes::kWidth <= r.end(); i += FourLanes::kWidth)
                    kicks::firstHalf<FourLanes>(c, ref, i, h, dt, max4, probe4);
                for (; i != r.end(); ++i) kicks::firstHalf<OneLane>(c, ref, i, h, dt, m.max2, m.probe);
                return Drift{std::max(m.max2, FourLanes::maximum(max4)), m.probe + FourLanes::sum(probe4)};
            },
            [](Drift a, const Drift& b) {
                return Drift{std::max(a.max2, b.max2), a.probe + b.probe};
            },
            kLightInlineMax);
    });
    maxDisplacement2 = d.max2;
    return std::isfinite(d.probe);
}

bool World::secondHalfKick()
{
    using kicks::FourLanes, kicks::OneLane;
    const double h = 0.5 * settings.dt;
    auto& P = particles;
    // A sum of the state's components is finite exactly when all are (a NaN or an infinity
    // propagates), without a test per particle.
    const double probe = withImplicit(P, [&]<bool Implicit>() {
        return orderFreeReduce(
            P.size(), 0.0,
            [&, h](const IndexRange& r, double sum) {
                const kicks::Columns<Implicit> c(P);
                FourLanes::Value probe4{};
                std::size_t i = r.begin();
                for (; i + FourLanes::kWidth <= r.end(); i += FourLanes::kWidth)
                    kicks::secondHalf<FourLanes>(c, i, h, probe4);
                for (; i != r.end(); ++i) kicks::secondHalf<OneLane>(c, i, h, sum);
                return sum + FourLanes::sum(probe4);
            },
            [](double a, double b) { return a + b; }, // 0 or not finite, in any order
            kLightInlineMax);
    });
    return std::isfinite(probe);
}
} // namespace pellet
