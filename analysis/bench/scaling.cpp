// pellet-scaling: cost per particle-step and memory per particle against N, on 1 and 2 threads:
// (1) dense synthetic beds of 1e3 to 1e6 spheres (a slightly compressed jittered cubic lattice of
// 1 mm spheres in contact, 3 contacts per particle, no walls); (2) the 200k box bed of
// the box benchmark from its exact initial state (analysis/bench/data/box_200k.csv.gz), tiled side by side in x and y
// to 0.4, 0.8 and 1.0 million spheres (its walls dropped, no gravity: the contact work is the same), in Morton order.
// Small lattice beds (343 and 2197 spheres) show where a second thread starts to pay: their
// runs are repeated from the initial state until 1e6 particle-steps are timed (more steps would
// time a different bed: unconfined, the lattice decompresses).
// Prints one line per run. Usage: pellet-scaling [STEPS] [MAX_N] (beds above MAX_N skipped: the
// CI smoke run is `pellet-scaling 30 1000`).

#include "lattice_bed.hpp"

#include "pellet/engine/world.hpp"
#include "scene.hpp"
#include "session.hpp"

#include <tbb/global_control.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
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

/// Interleaves the bits of three 10-bit cell coordinates (a Morton key).
std::uint32_t morton(std::uint32_t x, std::uint32_t y, std::uint32_t z)
{
    std::uint32_t key = 0;
    for (int b = 0; b < 10; ++b)
        key |= (((x >> b) & 1u) << (3 * b)) | (((y >> b) & 1u) << (3 * b + 1)) | (((z >> b) & 1u) << (3 * b + 2));
    return key;
}

/// The 200k box bed repeated nx x ny times (offset by the box's 60 mm) in a fresh World, added
/// in Morton order of 1 mm cells: the file's order is not spatial, and a static bed rebuilds its
/// list too rarely for pellet's periodic reorder to act within the benchmark's steps.
void tile(const World& base, World& w, int nx, int ny)
{
    w.materials = base.materials;
    w.contactModel = base.contactModel;
    w.settings = base.settings;
    const auto& P = base.particles;
    std::vector<std::pair<std::uint32_t, ParticleInit>> all;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            for (std::size_t k = 0; k < P.size(); ++k) {
                const double r = P.radius[k];
                const Vec3 x = P.position[k] + Vec3{0.06 * i, 0.06 * j, 0.0};
                const auto cell = [](double v) { return std::uint32_t(std::clamp(v / 1e-3, 0.0, 1023.0)); };
                all.push_back({morton(cell(x.x), cell(x.y), cell(x.z)),
                               {x, P.velocity[k], P.omega[k], r,
                                P.mass[k] / (4.0 / 3.0 * 3.141592653589793 * r * r * r), P.material[k], P.flags[k]}});
            }
    std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [key, init] : all) w.particles.add(init);
}

void tiledBox(int steps, std::size_t maxN)
{
    constexpr std::size_t kBed = 200000;
    if (maxN < kBed) return;
    const std::string path = std::string(PELLET_SOURCE_DIR) + "/analysis/bench/scenes/box_200k.toml";
    Scene scene;
    try {
        scene = loadScene(path, builtinRegistry());
        prepareScene(scene, false, PluginSetup::InsertionsOnly);
    } catch (const std::exception& e) {
        std::cout << "scaling tiled: skipped (" << e.what() << ")" << std::endl;
        return;
    }
    const std::pair<int, int> tiles[] = {{1, 1}, {2, 1}, {2, 2}, {5, 1}};
    for (const auto& [nx, ny] : tiles)
        for (std::size_t threads : {1, 2}) {
            if (std::size_t(nx * ny) * kBed > maxN) continue;
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            World w;
            tile(*scene.world, w, nx, ny);
            w.initialize();
            const auto t0 = std::chrono::steady_clock::now();
            for (int k = 0; k < steps; ++k) w.advance();
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const double n = double(w.particles.size());
            // The process's peak RSS includes the loaded 200k scene and earlier runs: an upper
            // bound, read per particle for the largest bed.
            std::cout << "scaling tiled N=" << w.particles.size() << " tiles=" << nx << "x" << ny
                      << " threads=" << threads << " steps=" << steps
                      << " ns_per_particle_step=" << 1e9 * s / (n * steps)
                      << " contacts_per_particle=" << 2.0 * double(w.touchingPairs()) / n
                      << " peak_rss_MB=" << double(residentKiB()) / 1024.0
                      << " peak_rss_bytes_per_particle=" << 1024.0 * double(residentKiB()) / n << std::endl;
        }
}

} // namespace

int main(int argc, char** argv)
{
    const int steps = argc > 1 ? std::atoi(argv[1]) : 50;
    const std::size_t maxN = argc > 2 ? std::size_t(std::atoll(argv[2])) : SIZE_MAX;
    for (int side : {7, 10, 13, 22, 37, 58, 100}) {
        if (std::size_t(side * side * side) > maxN) continue;
        const int repeats = std::max(1, 1000000 / (steps * side * side * side));
        for (std::size_t threads : {1, 2}) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            const long before = residentKiB();
            double s = 0.0;
            std::size_t n = 0, touching = 0;
            for (int r = 0; r < repeats; ++r) {
                World w;
                bench::latticeBed(w, side, -0.002);
                w.initialize();
                const auto t0 = std::chrono::steady_clock::now();
                for (int k = 0; k < steps; ++k) w.advance();
                s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                n = w.particles.size(), touching = w.touchingPairs();
            }
            std::cout << "scaling N=" << n << " threads=" << threads << " steps=" << steps << " repeats=" << repeats
                      << " ns_per_particle_step=" << 1e9 * s / (double(n) * steps * repeats)
                      << " contacts_per_particle=" << 2.0 * double(touching) / double(n)
                      << " peak_rss_growth_bytes_per_particle=" << 1024.0 * double(residentKiB() - before) / double(n)
                      << std::endl;
        }
    }
    tiledBox(steps, maxN);
    return 0;
}
