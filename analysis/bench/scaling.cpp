// pellet-scaling: cost per particle-step and memory per particle against N, for dense beds of
// 1e3 to 1e6 spheres (a slightly compressed jittered cubic lattice of 1 mm spheres in contact,
// 3 contacts per particle, no walls), on 1 and 2 threads. Prints one line per run.
// Usage: pellet-scaling [STEPS]

#include "lattice_bed.hpp"

#include "pellet/engine/world.hpp"

#include <tbb/global_control.h>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

using namespace pellet;

namespace {

long residentKiB()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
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
            bench::latticeBed(w, side, -0.002);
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
