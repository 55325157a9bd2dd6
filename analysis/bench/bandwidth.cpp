// pellet-bandwidth: this machine's memory bandwidth (STREAM triad) and the bytes a particle-step
// moves in pellet's layout, hence the bandwidth-bound time per particle-step, against the
// measured time on the same bed. Usage: pellet-bandwidth [SIDE] [STEPS] (a SIDE^3 lattice bed).
//
// Bytes per particle-step: every column each phase of one step streams, counted once per pass
// (a read, a write, or both), with write-allocate for pure writes: the per-particle columns of
// both kicks and the force zeroing, and the per-pair columns of the pair kernel and the gather.
// Partner gathers are not counted: after the Morton reorder they hit the caches. This is the
// compulsory traffic of the layout, a lower bound on the step's time when it streams from DRAM.
#include "lattice_bed.hpp"

#include "pellet/engine/world.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <vector>

using namespace pellet;

namespace {

/// STREAM triad a = b + s c on arrays of 2^24 doubles (128 MiB each), best of 5 [bytes/s]
/// with STREAM's count of 24 bytes per element.
double triad(std::size_t threads)
{
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const std::size_t n = std::size_t(1) << 24;
    std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
    double best = 0.0;
    for (int rep = 0; rep < 5; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1 << 16),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i) a[i] = b[i] + 3.0 * c[i];
                          });
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best = std::max(best, 24.0 * double(n) / s);
    }
    if (a[n / 2] != 7.0) std::cerr << "triad check failed\n";
    return best;
}

struct Traffic {
    double perParticle = 0.0, perPair = 0.0;
};

/// Bytes per particle and per list pair of one step, from the columns' element sizes.
Traffic layoutTraffic()
{
    const double v3 = sizeof(Vec3), d = sizeof(double), u32 = sizeof(std::uint32_t);
    Traffic t;
    // first kick: v rw, x rw, omega rw, F r, T r, 1/m r, 1/I r, flags r, reference position r
    t.perParticle += 2 * v3 + 2 * v3 + 2 * v3 + v3 + v3 + d + d + 1 + v3;
    // force and torque zeroing (write-allocate: read + write)
    t.perParticle += 2 * (2 * v3);
    // pair kernel, own side: x, v, omega, radius, material, offsets
    t.perParticle += 3 * v3 + d + 2 + u32;
    // gather: F rw, T rw, offsets and reverse offsets
    t.perParticle += 2 * v3 + 2 * v3 + 2 * u32;
    // second kick: v rw, omega rw, F r, T r, 1/m, 1/I, flags; the finiteness check reads x
    t.perParticle += 2 * v3 + 2 * v3 + v3 + v3 + d + d + 1 + v3;
    // per pair, kernel: partner index r, history rw, force/torques/overlap/F_n written (+ allocate)
    t.perPair += u32 + 2 * sizeof(ContactHistory) + 2 * (3 * v3 + 2 * d);
    // per pair, gather: force and both torques read once each (own and reversed side), reverse index
    t.perPair += 3 * v3 + u32;
    return t;
}

} // namespace

int main(int argc, char** argv)
{
    const int side = argc > 1 ? std::atoi(argv[1]) : 58;
    const int steps = argc > 2 ? std::atoi(argv[2]) : 50;
    const Traffic traffic = layoutTraffic();
    for (std::size_t threads : {1, 2}) {
        const double bw = triad(threads);
        World w;
        bench::latticeBed(w, side, -0.002);
        w.initialize();
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < steps; ++k) w.advance();
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double n = double(w.particles.size());
        const double pairsPerParticle = double(w.pairs().partner.size()) / n;
        const double bytes = traffic.perParticle + pairsPerParticle * traffic.perPair;
        const double bound = bytes / bw, measured = s / (n * steps);
        std::cout << "bandwidth threads=" << threads << " triad_GB_per_s=" << bw / 1e9 << " N=" << w.particles.size()
                  << " list_pairs_per_particle=" << pairsPerParticle << " bytes_per_particle_step=" << bytes
                  << " bound_ns_per_particle_step=" << 1e9 * bound
                  << " measured_ns_per_particle_step=" << 1e9 * measured << " measured_over_bound=" << measured / bound
                  << std::endl;
    }
    return 0;
}
