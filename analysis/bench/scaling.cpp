// pellet-scaling: cost per particle-step and memory per particle against N, for dense beds of
// 1e3 to 1e6 spheres (a slightly compressed jittered cubic lattice of 1 mm spheres in contact,
// 3 contacts per particle, no walls), on 1 and 2 threads. Prints one line per run.
// Usage: pellet-scaling [STEPS]

#include "pellet/engine/world.hpp"

#include <tbb/global_control.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>

using namespace pellet;

namespace {

long residentKiB()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

void denseBed(World& w, int side)
{
    w.materials.add({"g", 5e6, 0.3, 2500});
    w.materials.setInteraction(0, 0, {0.5, 0.5, 0.0});
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1, 1);
    const double d = 1e-3, a = 0.998 * d;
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

} // namespace

int main(int argc, char** argv)
{
    const int steps = argc > 1 ? std::atoi(argv[1]) : 50;
    for (int side : {10, 22, 37, 58, 100}) {
        for (std::size_t threads : {1, 2}) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            const long before = residentKiB();
            World w;
            denseBed(w, side);
            w.initialize();
            const auto t0 = std::chrono::steady_clock::now();
            for (int k = 0; k < steps; ++k) w.advance();
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const double n = double(w.particles.size());
            std::cout << "scaling N=" << w.particles.size() << " threads=" << threads << " steps=" << steps
                      << " ns_per_particle_step=" << 1e9 * s / (n * steps)
                      << " contacts_per_particle=" << 2.0 * double(w.touchingPairs()) / n
                      << " peak_rss_growth_bytes_per_particle=" << 1024.0 * double(residentKiB() - before) / n
                      << std::endl;
        }
    }
    return 0;
}
