#pragma once
// The synthetic bed of the micro-benchmarks and the scaling run: a jittered cubic lattice of
// side^3 spheres of 1 mm with random velocities of 1 cm/s, glass-like (E = 5e6 Pa, e = 0.5,
// mu = 0.5), dt = 1e-5 s, skin 0.1 mm. spacing = d (1 + gapFraction): below 0 the spheres touch.

#include "pellet/engine/world.hpp"

#include <random>

namespace pellet::bench {

inline void latticeBed(World& w, int side, double gapFraction)
{
    w.materials.add({"g", 5e6, 0.3, 2500});
    w.materials.setInteraction(0, 0, {0.5, 0.5, 0.0});
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1, 1);
    const double d = 1e-3, a = d * (1 + gapFraction);
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j)
            for (int k = 0; k < side; ++k)
                w.particles.add(
                    {{(i + 0.5) * a + 1e-5 * u(rng), (j + 0.5) * a + 1e-5 * u(rng), (k + 0.5) * a + 1e-5 * u(rng)},
                     {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)},
                     {},
                     d / 2,
                     2500,
                     0,
                     kFlagNone});
    w.settings.dt = 1e-5;
    w.settings.skin = 1e-4;
}

} // namespace pellet::bench
