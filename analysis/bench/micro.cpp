// Google Benchmark micro-benchmarks of the hot kernels: one contact force evaluation (alone and
// in the kernels' SIMD batches), a step of a dense bed (list build amortised, forces,
// integration), a list build with the initial forces, and a step of a contact-free gas
// (integration and overheads only).
// Note: Debian's libbenchmark is built without NDEBUG and says so (build-notes P12).

#include "lattice_bed.hpp"

#include "pellet/engine/contact_batch.hpp"
#include "pellet/engine/world.hpp"

#include <benchmark/benchmark.h>

#include <random>

using namespace pellet;

namespace {

/// One soft material and 1024 random Hertz contacts between its spheres.
struct HertzContacts {
    MaterialTable materials;
    ContactModel model;
    CoefficientTable table;
    std::vector<ContactGeometry> geometry;

    HertzContacts()
    {
        materials.add({"g", 5e6, 0.3, 2500});
        materials.setInteraction(0, 0, {0.5, 0.5, 0.0});
        table = CoefficientTable(materials, model);
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> u(-1, 1);
        geometry.resize(1024);
        for (auto& c : geometry) {
            c.overlap = 1e-6 * (1.5 + u(rng));
            c.normal = {0, 0, 1};
            c.vRel = {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)};
            c.rEff = 2.5e-4;
            c.mEff = 6.5e-7;
            c.rollInertia = 1e-13;
        }
    }
};

void BM_HertzContact(benchmark::State& state)
{
    const HertzContacts c;
    std::vector<ContactHistory> h(c.geometry.size());
    for (auto _ : state) {
        for (std::size_t k = 0; k < c.geometry.size(); ++k) {
            const ContactForce f = evaluateContact<NormalLaw::Hertz, NormalDamping::Viscoelastic, RollingLaw::None>(
                c.model, c.table(0, 0), c.geometry[k], h[k], 1e-5);
            benchmark::DoNotOptimize(f);
        }
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(c.geometry.size()));
}
BENCHMARK(BM_HertzContact);

/// Lanes that hold a batch's geometry as it is, so that the batched law is timed alone.
struct StoredGeometry {
    using Batch = ContactBatch<RollingLaw::None>;
    double overlap[Batch::kWidth]{}, nx[Batch::kWidth]{}, ny[Batch::kWidth]{}, nz[Batch::kWidth]{};
    double vx[Batch::kWidth]{}, vy[Batch::kWidth]{}, vz[Batch::kWidth]{}, rEff[Batch::kWidth]{}, mEff[Batch::kWidth]{};

    void set(int k, const ContactGeometry& g)
    {
        overlap[k] = g.overlap, nx[k] = g.normal.x, ny[k] = g.normal.y, nz[k] = g.normal.z;
        vx[k] = g.vRel.x, vy[k] = g.vRel.y, vz[k] = g.vRel.z;
        rEff[k] = g.rEff, mEff[k] = g.mEff;
    }
    ContactGeometry geometry(int k) const
    {
        ContactGeometry g; // field by field, as the kernels' lanes
        g.overlap = overlap[k];
        g.normal.x = nx[k], g.normal.y = ny[k], g.normal.z = nz[k];
        g.vRel.x = vx[k], g.vRel.y = vy[k], g.vRel.z = vz[k];
        g.omegaRel.x = g.omegaRel.y = g.omegaRel.z = 0.0; // not read by the law without rolling
        g.rEff = rEff[k], g.mEff = mEff[k];
        return g;
    }
    void store(int, const ContactGeometry&, const ContactForce&) {}
};

/// The same contacts through the batched law of the kernels (SIMD lanes).
void BM_HertzContactBatch(benchmark::State& state)
{
    const HertzContacts c;
    using Batch = StoredGeometry::Batch;
    const std::size_t n = c.geometry.size() / Batch::kWidth;
    std::vector<Batch> batches(n);
    std::vector<StoredGeometry> lanes(n);
    for (std::size_t k = 0; k < c.geometry.size(); ++k)
        lanes[k / Batch::kWidth].set(batches[k / Batch::kWidth].add(c.table(0, 0), {}), c.geometry[k]);
    for (auto _ : state) {
        for (std::size_t b = 0; b < n; ++b) {
            batches[b].evaluate<NormalLaw::Hertz, NormalDamping::Viscoelastic>(c.model, 1e-5, lanes[b]);
            benchmark::DoNotOptimize(batches[b].fx);
        }
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(n * Batch::kWidth));
}
BENCHMARK(BM_HertzContactBatch);

void BM_StepDenseBed(benchmark::State& state)
{
    World w;
    bench::latticeBed(w, int(state.range(0)), -0.002);
    w.initialize();
    for (auto _ : state) w.advance();
    state.SetItemsProcessed(state.iterations() * std::int64_t(w.particles.size()));
    state.counters["contacts"] = double(w.touchingPairs());
}
BENCHMARK(BM_StepDenseBed)->Arg(20)->Arg(40);

void BM_BuildListAndForces(benchmark::State& state)
{
    World w;
    bench::latticeBed(w, int(state.range(0)), -0.002);
    for (auto _ : state) w.initialize();
    state.SetItemsProcessed(state.iterations() * std::int64_t(w.particles.size()));
}
BENCHMARK(BM_BuildListAndForces)->Arg(20)->Arg(40);

void BM_StepGas(benchmark::State& state)
{
    World w;
    bench::latticeBed(w, int(state.range(0)), 2.0); // spacing 3 d: no contacts
    w.initialize();
    for (auto _ : state) w.advance();
    state.SetItemsProcessed(state.iterations() * std::int64_t(w.particles.size()));
}
BENCHMARK(BM_StepGas)->Arg(40);

} // namespace

BENCHMARK_MAIN();
