#include "pellet/engine/world.hpp"

#include "kicks.hpp"
#include "pellet/engine/contact_batch.hpp"
#include "pellet/engine/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>
#include <typeinfo>

#include <tbb/parallel_sort.h>

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace pellet {

namespace {

std::uint64_t canonicalKey(ParticleId a, ParticleId b)
{
    return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

} // namespace

std::uint64_t Profile::now()
{
#if defined(__x86_64__)
    return __rdtsc(); // invariant on the machines pellet runs on (constant_tsc, nonstop_tsc)
#else
    return std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

double Profile::secondsPerTick()
{
    static const double perTick = [] {
        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        const std::uint64_t k0 = now();
        while (Clock::now() - t0 < std::chrono::milliseconds(2)) {
        }
        const std::uint64_t k1 = now();
        return std::chrono::duration<double>(Clock::now() - t0).count() / double(k1 - k0);
    }();
    return perTick;
}

const char* Profile::phaseName(int p)
{
    static const char* names[] = {"neighbors", "contacts", "walls", "integrate", "plugins", "output"};
    return names[p];
}

void WallContactColumn::permute(std::span<const std::uint32_t> newToOld)
{
    std::vector<std::uint32_t> newOf(newToOld.size());
    for (std::size_t k = 0; k < newToOld.size(); ++k) newOf[newToOld[k]] = std::uint32_t(k);
    for (auto& i : particle) i = newOf[i];
    std::vector<std::uint32_t> order(particle.size()); // the slots in the particles' new order
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return particle[a] < particle[b]; });
    WallContactColumn next;
    next.displacementAtBuild = displacementAtBuild;
    next.everyParticle = everyParticle;
    for (const std::uint32_t s : order) next.add(particle[s], history[s], overlap[s]);
    *this = std::move(next);
}

struct World::Kernels {
    CoefficientTable coeff;
    /// The material of every particle when they all have the same (set at each list build;
    /// particles and their materials change only before one): the kernels' coefficients are
    /// then one pair's, filled into the lanes once instead of for every contact.
    std::optional<std::uint16_t> commonMaterial;
};

World::World() : mKernels(std::make_unique<Kernels>()) {}
World::~World() = default;

void World::prepareContactTables()
{
    mKernels->coeff = CoefficientTable(materials, contactModel);
    mWallContacts.assign(walls.size(), {});
    mWallLoads.assign(walls.size(), {});
}

void World::initialize()
{
    prepareContactTables();
    rebuildNeighbors(true);
    std::fill(particles.force.begin(), particles.force.end(), Vec3{});
    std::fill(particles.torque.begin(), particles.torque.end(), Vec3{});
    mLapStart = Profile::now(); // computeForces laps from here
    computeForces();
}

void World::initializeFromCheckpoint(std::vector<Vec3> referencePositions, const std::vector<SavedContact>& saved,
                                     std::uint64_t neighborBuilds)
{
    prepareContactTables();
    // Wall histories were restored by the caller into wallContactHistory(): the contacts that
    // were touching (evaluated: a stiffness) get slots, marked touching so that the list build
    // keeps them and they are cleared when they open.
    for (std::size_t w = 0; w < mRestoredWallHistory.size() && w < mWallContacts.size(); ++w) {
        const auto& restored = mRestoredWallHistory[w];
        if (restored.size() != particles.size()) continue;
        for (std::uint32_t i = 0; i < restored.size(); ++i)
            if (restored[i].stiffness > 0.0) mWallContacts[w].add(i, restored[i], std::numeric_limits<double>::min());
    }
    mRestoredWallHistory.clear();
    mPairs.referencePosition = std::move(referencePositions);
    buildPairList();
    restoreHistory(saved);
    profile.neighborBuilds = neighborBuilds;
}

std::vector<ContactHistory>& World::wallContactHistory(std::size_t wall)
{
    if (mRestoredWallHistory.size() != walls.size()) mRestoredWallHistory.resize(walls.size());
    mRestoredWallHistory[wall].resize(particles.size());
    return mRestoredWallHistory[wall];
}

// ---------------------------------------------------------------------------------------------
// Neighbour search

std::vector<SavedContact> World::savedContacts() const
{
    std::vector<SavedContact> out;
    const std::size_t n = mPairs.offset.empty() ? 0 : mPairs.offset.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
        for (std::uint32_t p = mPairs.offset[i]; p < mPairs.offset[i + 1]; ++p) {
            if (mPairs.overlap[p] <= 0.0) continue;
            const ParticleId a = particles.id[i], b = particles.id[mPairs.partner[p]];
            ContactHistory h = mPairs.history[p];
            if (a > b) h = h.reversed();
            out.push_back({std::min(a, b), std::max(a, b), h});
        }
    }
    // The keys are unique, so the parallel sort's result is the one order whatever the threads.
    tbb::parallel_sort(out.begin(), out.end(), [](const SavedContact& x, const SavedContact& y) {
        return canonicalKey(x.idA, x.idB) < canonicalKey(y.idA, y.idB);
    });
    return out;
}

void World::rebuildNeighbors(bool allowReorder)
{
    const auto saved = savedContacts();
    if (settings.periodic.any())
        for (auto& x : particles.position) x = settings.periodic.wrap(x);
    if (allowReorder && settings.reorderInterval > 0 && profile.neighborBuilds % settings.reorderInterval == 0)
        reorder();
    mPairs.referencePosition = particles.position;
    buildPairList();
    restoreHistory(saved);
    ++profile.neighborBuilds;
}

namespace {

/// A uniform grid of cells over the bounding box of the positions (over the box along periodic
/// axes, where the cells wrap), with particles sorted by cell (counting sort). Cells are at
/// least the largest possible cut-off distance, so a pair within it lies in the same or
/// adjacent cells.
struct CellGrid {
    Vec3 origin, cell;
    std::array<std::int64_t, 3> count{1, 1, 1};
    std::array<bool, 3> wraps{};
    std::vector<std::uint32_t> start; // ncell + 1
    std::vector<std::uint32_t> items; // by cell, each cell's in ascending order
    std::vector<std::uint32_t> cellOf;
    std::vector<std::array<std::int32_t, 3>> coordOf; // the cell's coordinates, of each particle

    CellGrid(const std::vector<Vec3>& x, double cellSize, const Periodic& periodic = {})
    {
        const std::size_t n = x.size();
        Vec3 lo = x[0], hi = x[0];
        for (const Vec3& p : x) {
            lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
            hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
        }
        // A few stray particles far away must not make the grid huge: cap the cell count.
        const double maxCells = 8.0 * double(n) + 64.0;
        for (double size = cellSize;; size *= 1.5) {
            double cells = 1.0;
            for (int k = 0; k < 3; ++k) {
                wraps[std::size_t(k)] = periodic.axis[std::size_t(k)];
                if (wraps[std::size_t(k)]) { // whole cells across the box, none below the cut-off
                    count[std::size_t(k)] = std::max<std::int64_t>(1, std::int64_t(periodic.length(k) / cellSize));
                    origin[k] = periodic.low[k];
                    cell[k] = periodic.length(k) / double(count[std::size_t(k)]);
                } else {
                    origin[k] = lo[k];
                    cell[k] = size;
                    count[std::size_t(k)] = std::int64_t((hi[k] - lo[k]) / size) + 1;
                }
                cells *= double(count[std::size_t(k)]);
            }
            const bool grows = !(periodic.axis[0] && periodic.axis[1] && periodic.axis[2]);
            if (cells <= maxCells || !grows) break; // periodic axes keep whole cells of the cut-off
        }
        const std::size_t ncell = std::size_t(count[0] * count[1] * count[2]);
        cellOf.resize(n);
        coordOf.resize(n);
        start.assign(ncell + 1, 0);
        for (std::size_t i = 0; i < n; ++i) {
            for (int k = 0; k < 3; ++k) coordOf[i][std::size_t(k)] = std::int32_t(coord(x[i], k));
            cellOf[i] = std::uint32_t(linear(coordOf[i][0], coordOf[i][1], coordOf[i][2]));
            ++start[cellOf[i] + 1];
        }
        std::partial_sum(start.begin(), start.end(), start.begin());
        items.resize(n);
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) items[fill[cellOf[i]]++] = std::uint32_t(i);
    }
    std::int64_t coord(const Vec3& p, int k) const
    {
        return std::clamp<std::int64_t>(std::int64_t((p[k] - origin[k]) / cell[k]), 0, count[std::size_t(k)] - 1);
    }
    std::int64_t linear(std::int64_t ix, std::int64_t iy, std::int64_t iz) const
    {
        return (iz * count[1] + iy) * count[0] + ix;
    }

    /// Calls f(j) for every particle j > i in the 27 cells around particle i's (wrapped along
    /// periodic axes, which have at least three cells, so no cell is visited twice). A cell's
    /// items ascend, so its scan stops at the first j <= i from the top.
    template <class F> void forLaterNeighbors(std::uint32_t i, F&& f) const
    {
        const std::array<std::int32_t, 3>& at = coordOf[i];
        std::int64_t q[3];
        auto axis = [&](int k, std::int64_t d) {
            q[k] = at[std::size_t(k)] + d;
            if (wraps[std::size_t(k)]) q[k] = (q[k] + count[std::size_t(k)]) % count[std::size_t(k)];
            return q[k] >= 0 && q[k] < count[std::size_t(k)];
        };
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
            if (!axis(2, dz)) continue;
            for (std::int64_t dy = -1; dy <= 1; ++dy) {
                if (!axis(1, dy)) continue;
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    if (!axis(0, dx)) continue;
                    const std::int64_t k = linear(q[0], q[1], q[2]);
                    for (std::uint32_t p = start[k + 1]; p > start[k] && items[p - 1] > i; --p) f(items[p - 1]);
                }
            }
        }
    }
};

std::uint64_t spreadBits(std::uint64_t v) // 21 bits -> every third bit
{
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

} // namespace

void World::reorder()
{
    const std::size_t n = particles.size();
    if (n < 2) return;
    const double rmax = *std::max_element(particles.radius.begin(), particles.radius.end());
    const CellGrid grid(particles.position, 2.0 * rmax + settings.skin);
    std::vector<std::uint64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& p = particles.position[i];
        key[i] = spreadBits(std::uint64_t(grid.coord(p, 0))) | spreadBits(std::uint64_t(grid.coord(p, 1))) << 1 |
                 spreadBits(std::uint64_t(grid.coord(p, 2))) << 2;
    }
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return key[a] != key[b] ? key[a] < key[b] : particles.id[a] < particles.id[b];
    });
    particles.permute(order);
    for (auto& c : mWallContacts) c.permute(order);
}

void World::buildPairList()
{
    const std::size_t n = particles.size();
    PairList& L = mPairs;
    L.offset.assign(n + 1, 0);
    L.partner.clear();
    L.first.clear();
    if (n == 0) {
        L.revOffset.assign(1, 0);
        L.revPair.clear();
        return;
    }
    const auto& x = L.referencePosition;
    const auto& r = particles.radius;
    const double skin = settings.skin;
    const double rmax = *std::max_element(r.begin(), r.end());
    const Periodic& periodic = settings.periodic;
    const CellGrid grid(x, 2.0 * rmax + skin, periodic);
    const auto& m = particles.material;
    const bool common = std::all_of(m.begin(), m.end(), [&](std::uint16_t k) { return k == m[0]; });
    mKernels->commonMaterial = common ? std::optional<std::uint16_t>(m[0]) : std::nullopt;

    // One scan of the cells per particle: each range of particles collects its partners in a
    // buffer of its own, copied into place once all are counted. The list does not depend on
    // the ranges, since each particle's partners are then sorted.
    struct Found {
        std::size_t begin;
        std::vector<std::uint32_t> partners;
    };
    std::vector<Found> found;
    std::mutex foundMutex;
    std::vector<std::uint32_t> count(n);
    forEachRange(n, [&](const IndexRange& range) {
        Found f{range.begin(), {}};
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const std::size_t first = f.partners.size();
            grid.forLaterNeighbors(std::uint32_t(i), [&](std::uint32_t j) {
                const double cut = r[i] + r[j] + skin;
                if (norm2(periodic.image(x[i] - x[j])) < cut * cut) f.partners.push_back(j);
            });
            std::sort(f.partners.begin() + std::ptrdiff_t(first), f.partners.end()); // canonical order
            count[i] = std::uint32_t(f.partners.size() - first);
        }
        const std::lock_guard lock(foundMutex);
        found.push_back(std::move(f));
    });
    for (std::size_t i = 0; i < n; ++i) L.offset[i + 1] = L.offset[i] + count[i];
    L.partner.resize(L.offset[n]);
    L.first.resize(L.offset[n]);
    for (std::size_t i = 0; i < n; ++i) std::fill(L.first.begin() + L.offset[i], L.first.begin() + L.offset[i + 1], i);
    for (const Found& f : found) std::copy(f.partners.begin(), f.partners.end(), L.partner.begin() + L.offset[f.begin]);

    const std::size_t np = L.partner.size();
    L.revOffset.assign(n + 1, 0);
    for (std::size_t p = 0; p < np; ++p) ++L.revOffset[L.partner[p] + 1];
    std::partial_sum(L.revOffset.begin(), L.revOffset.end(), L.revOffset.begin());
    L.revPair.resize(np);
    std::vector<std::uint32_t> fill(L.revOffset.begin(), L.revOffset.end() - 1);
    for (std::size_t p = 0; p < np; ++p) L.revPair[fill[L.partner[p]]++] = std::uint32_t(p);

    for (std::size_t w = 0; w < walls.size(); ++w) {
        auto& c = mWallContacts[w];
        c.reslot(n, [&](std::uint32_t i) { return walls[w]->near(x[i], r[i] + skin); });
        c.everyParticle = false;
        c.displacementAtBuild = walls[w]->displacement();
    }

    L.history.assign(np, {});
    L.force.assign(np, {});
    L.torqueSecond.assign(np, {});
    L.overlap.assign(np, 0.0);
    L.normalForce.assign(np, 0.0);
}

void World::restoreHistory(const std::vector<SavedContact>& saved)
{
    if (saved.empty()) return;
    const std::size_t n = particles.size();
    forEachIndex(n, [&](std::size_t i) {
        for (std::uint32_t p = mPairs.offset[i]; p < mPairs.offset[i + 1]; ++p) {
            const ParticleId a = particles.id[i], b = particles.id[mPairs.partner[p]];
            const std::uint64_t k = canonicalKey(a, b);
            auto it = std::lower_bound(saved.begin(), saved.end(), k, [](const SavedContact& s, std::uint64_t key) {
                return canonicalKey(s.idA, s.idB) < key;
            });
            if (it == saved.end() || canonicalKey(it->idA, it->idB) != k) continue;
            const ContactHistory& h = it->history;
            mPairs.history[p] = a < b ? h : h.reversed();
            // Touching at the last evaluation: keep it so, for saved contacts and counts.
            mPairs.overlap[p] = std::numeric_limits<double>::min();
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Forces

namespace {

/// Partners are gathered from all over the store: their columns are fetched a few pairs ahead,
/// so that the misses overlap instead of stalling one pair each. Below kPrefetchMinParticles
/// the columns stay in the caches (88 B a particle, L2 of 1 MB) and prefetches are only
/// instructions.
constexpr std::size_t kPrefetchAhead = 8;
constexpr std::size_t kPrefetchMinParticles = 8192;

/// A batch of particle pairs as indices and separations: the law's SIMD loop reads the
/// members' radii, masses, velocities and spins straight from the store's columns (gathered
/// into vector registers), computes the geometry (the square root and the divisions of each
/// pair were half of its scalar cost), and leaves the overlap and both torques for the scatter
/// onto particles and pairs.
template <RollingLaw R> struct PairLanes {
    static constexpr int kWidth = ContactBatch<R>::kWidth;
    std::uint32_t pair[kWidth]{}, first[kWidth]{}, second[kWidth]{};
    double dx[kWidth]{}, dy[kWidth]{}, dz[kWidth]{};
    const double* radius = nullptr;
    const double* mass = nullptr;
    const Vec3* velocity = nullptr;
    const Vec3* omega = nullptr;
    // Outputs: the overlap and the torques on the first and on the second member.
    double overlap[kWidth]{};
    double tix[kWidth]{}, tiy[kWidth]{}, tiz[kWidth]{}, tjx[kWidth]{}, tjy[kWidth]{}, tjz[kWidth]{};

    explicit PairLanes(const ParticleStore& P)
        : radius(P.radius.data()), mass(P.mass.data()), velocity(P.velocity.data()), omega(P.omega.data())
    {
    }
    void set(int k, std::uint32_t p, std::uint32_t i, std::uint32_t j, const Vec3& d)
    {
        pair[k] = p, first[k] = i, second[k] = j;
        dx[k] = d.x, dy[k] = d.y, dz[k] = d.z;
    }
    bool passesThrough(int k) const { return overlap[k] > std::min(radius[first[k]], radius[second[k]]); }
    Vec3 torqueFirst(int k) const { return {tix[k], tiy[k], tiz[k]}; }
    Vec3 torqueSecond(int k) const { return {tjx[k], tjy[k], tjz[k]}; }

    /// Branch lengths to the centre of the contact area: they add up to the distance, which
    /// keeps the angular momentum exact.
    static double arm(double r, double delta) { return r - 0.5 * delta; }

    ContactGeometry geometry(int k) const
    {
        const std::uint32_t i = first[k], j = second[k];
        const double ri = radius[i], rj = radius[j], mi = mass[i], mj = mass[j];
        const Vec3 d{dx[k], dy[k], dz[k]};
        const Vec3 wi{omega[i].x, omega[i].y, omega[i].z}, wj{omega[j].x, omega[j].y, omega[j].z};
        const Vec3 dv{velocity[i].x - velocity[j].x, velocity[i].y - velocity[j].y, velocity[i].z - velocity[j].z};
        const double rsum = ri + rj;
        const double dist = std::sqrt(norm2(d));
        const Vec3 n = d * (1.0 / dist);
        const double delta = rsum - dist;
        const Vec3 vRel = dv - cross(arm(ri, delta) * wi + arm(rj, delta) * wj, n);
        const Vec3 omegaRel = wi - wj;
        // Field by field: a copy of a whole Vec3 member stays a block copy that stops the
        // vectoriser.
        ContactGeometry g;
        g.overlap = delta;
        g.normal.x = n.x, g.normal.y = n.y, g.normal.z = n.z;
        g.vRel.x = vRel.x, g.vRel.y = vRel.y, g.vRel.z = vRel.z;
        g.omegaRel.x = omegaRel.x, g.omegaRel.y = omegaRel.y, g.omegaRel.z = omegaRel.z;
        g.rEff = ri * rj / rsum;
        g.mEff = mi * mj / (mi + mj);
        if constexpr (R != RollingLaw::None) {
            const double ii = 1.4 * mi * ri * ri, ij = 1.4 * mj * rj * rj;
            g.rollInertia = ii * ij / (ii + ij);
        }
        return g;
    }
    void store(int k, const ContactGeometry& g, const ContactForce& f)
    {
        const Vec3 nxf = cross(g.normal, f.force);
        const Vec3 ti = -arm(radius[first[k]], g.overlap) * nxf + f.rollingTorque;
        const Vec3 tj = -arm(radius[second[k]], g.overlap) * nxf - f.rollingTorque;
        overlap[k] = g.overlap;
        tix[k] = ti.x, tiy[k] = ti.y, tiz[k] = ti.z, tjx[k] = tj.x, tjy[k] = tj.y, tjz[k] = tj.z;
    }
};

/// Evaluates every listed pair. The first member's sums are accumulated here, pair by pair in
/// list order, onto its body forces; the second member's share is left on the pair for the
/// transposed gather (forces on j are then summed in the same order for any thread count).
/// Touching pairs are picked out one by one; their geometry and the law are evaluated a batch
/// at a time (contact_batch.hpp).
template <NormalLaw N, NormalDamping D, RollingLaw R>
void pairKernel(ParticleStore& P, PairList& L, const CoefficientTable& coeff, const PairCoefficients* common,
                const ContactModel& model, double dt, const Periodic& periodic, std::atomic<bool>& passedThrough)
{
    const bool wraps = periodic.any(), prefetch = P.size() >= kPrefetchMinParticles;
    const std::size_t pairCount = L.pairCount();
    forEachRange(P.size(), [&, wraps, prefetch, pairCount, common](const IndexRange& range) {
        // The law's lanes kept per thread (3 kB, not cleared at every call of a small scene); the
        // pairs' lanes are small and point to the columns of this call.
        thread_local ContactBatch<R> batch;
        PairLanes<R> lanes(P);
        batch.count = 0;
        if (common) batch.setCoefficients(*common); // one pair of materials: lanes filled once
        auto flush = [&] {
            PairLanes<R>& in = lanes;
            batch.template evaluate<N, D>(model, dt, in);
            for (int k = 0; k < batch.count; ++k) {
                const std::uint32_t p = in.pair[k], i = in.first[k];
                // An overlap above half the smaller diameter is no contact any law resolves: the
                // step blew up (a sphere is passing through another or through a wall).
                if (in.passesThrough(k)) passedThrough.store(true, std::memory_order_relaxed);
                const Vec3 f = batch.force(k);
                P.force[i] += f;
                P.torque[i] += in.torqueFirst(k);
                L.force[p] = f;
                L.torqueSecond[p] = in.torqueSecond(k);
                L.overlap[p] = in.overlap[k];
                L.normalForce[p] = batch.fn[k];
                L.history[p] = batch.history(k);
            }
            batch.count = 0;
        };
        // The columns as local pointers: through the vectors, each store of the loop made GCC
        // reload them (and the flags above) at every pair.
        const Vec3* const x = P.position.data();
        const double* const radius = P.radius.data();
        const std::uint16_t* const material = P.material.data();
        const std::uint32_t* const offset = L.offset.data();
        const std::uint32_t* const first = L.first.data();
        const std::uint32_t* const partner = L.partner.data();
        double* const overlap = L.overlap.data();
        // One flat loop over the range's pairs: a loop per first member (2-4 pairs in a bed) lost
        // a mispredicted exit per particle.
        const std::uint32_t pairEnd = offset[range.end()];
        for (std::uint32_t p = offset[range.begin()]; p < pairEnd; ++p) {
            if (prefetch && p + kPrefetchAhead < pairCount) {
                const std::uint32_t ahead = partner[p + kPrefetchAhead];
                __builtin_prefetch(&x[ahead]);
                __builtin_prefetch(&P.velocity[ahead]);
                __builtin_prefetch(&P.omega[ahead]);
                __builtin_prefetch(&radius[ahead]);
                __builtin_prefetch(&P.mass[ahead]);
            }
            const std::uint32_t i = first[p], j = partner[p];
            const double rsum = radius[i] + radius[j];
            const Vec3 d = wraps ? periodic.image(x[i] - x[j]) : x[i] - x[j];
            if (norm2(d) >= rsum * rsum) {
                // Open contacts hold zeros; write only when one opens, to spare memory traffic.
                if (overlap[p] != 0.0) {
                    L.history[p] = {};
                    L.force[p] = L.torqueSecond[p] = {};
                    overlap[p] = L.normalForce[p] = 0.0;
                }
                continue;
            }
            const int k = common ? batch.add(L.history[p]) : batch.add(coeff(material[i], material[j]), L.history[p]);
            lanes.set(k, p, i, j, d);
            if (batch.full()) flush();
        }
        if (batch.count > 0) flush();
    });
}

inline void assign(Vec3& to, const Vec3& from) { to.x = from.x, to.y = from.y, to.z = from.z; }

/// A batch of one wall's contacts: the particles' indices and the wall's overlaps and normals;
/// the law's SIMD loop reads the particles' radii, masses, velocities and spins from the
/// store's columns, as PairLanes, and computes the geometry and the torque
/// (ContactBatch::evaluate).
template <RollingLaw R> struct WallLanes {
    static constexpr int kWidth = ContactBatch<R>::kWidth;
    std::uint32_t particle[kWidth]{}, slot[kWidth]{};
    double overlap[kWidth]{}, nx[kWidth]{}, ny[kWidth]{}, nz[kWidth]{};
    const double* radius = nullptr;
    const double* mass = nullptr;
    const Vec3* velocity = nullptr;
    const Vec3* omega = nullptr;
    double tx[kWidth]{}, ty[kWidth]{}, tz[kWidth]{}; ///< output: the torque on the particle
    Vec3 wallVelocity;

    WallLanes(const ParticleStore& P, const Vec3& wallV)
        : radius(P.radius.data()), mass(P.mass.data()), velocity(P.velocity.data()), omega(P.omega.data()),
          wallVelocity(wallV)
    {
    }
    void set(int k, std::uint32_t s, std::uint32_t i, double delta, const Vec3& n)
    {
        slot[k] = s, particle[k] = i;
        overlap[k] = delta, nx[k] = n.x, ny[k] = n.y, nz[k] = n.z;
    }
    Vec3 normal(int k) const { return {nx[k], ny[k], nz[k]}; }
    Vec3 torque(int k) const { return {tx[k], ty[k], tz[k]}; }

    ContactGeometry geometry(int k) const
    {
        const std::uint32_t i = particle[k];
        const Vec3 n{nx[k], ny[k], nz[k]}, w{omega[i].x, omega[i].y, omega[i].z};
        const double a = radius[i], m = mass[i];
        const Vec3 vRel = Vec3{velocity[i].x, velocity[i].y, velocity[i].z} - wallVelocity - cross(a * w, n);
        ContactGeometry g; // field by field, as PairLanes::geometry
        g.overlap = overlap[k];
        g.normal.x = n.x, g.normal.y = n.y, g.normal.z = n.z;
        g.vRel.x = vRel.x, g.vRel.y = vRel.y, g.vRel.z = vRel.z;
        g.omegaRel.x = w.x, g.omegaRel.y = w.y, g.omegaRel.z = w.z;
        g.rEff = a;
        g.mEff = m;
        g.rollInertia = 1.4 * m * a * a;
        return g;
    }
    void store(int k, const ContactGeometry& g, const ContactForce& f)
    {
        // Lever arm r, as LIGGGHTS and the rigid-body theory of the oblique-impact benchmarks
        // (angular momentum is not conserved at a wall anyway).
        const Vec3 t = -radius[particle[k]] * cross(g.normal, f.force) + f.rollingTorque;
        tx[k] = t.x, ty[k] = t.y, tz[k] = t.z;
    }
};

/// One wall's contacts over its slots, which become every particle once the wall has moved since
/// the list was built. Templated on the wall's final type, so that its geometry is inlined into
/// the loop.
template <NormalLaw N, NormalDamping D, RollingLaw R, class W>
WallLoad wallContacts(ParticleStore& P, const W& wall, WallContactColumn& c, const CoefficientTable& coeff,
                      const std::optional<std::uint16_t>& common, const ContactModel& model, double dt,
                      std::atomic<bool>& passedThrough)
{
    if (!c.everyParticle && wall.displacement() != c.displacementAtBuild) {
        c.reslot(P.size(), [](std::uint32_t) { return true; });
        c.everyParticle = true;
    }
    const std::uint16_t wallMaterial = wall.material();
    const PairCoefficients* commonCoefficients = common ? &coeff(*common, wallMaterial) : nullptr;
    return deterministicReduce(
        c.size(), WallLoad{},
        [&, commonCoefficients](const IndexRange& range, WallLoad l) {
            // Lanes as the pair kernel's.
            thread_local ContactBatch<R> batch;
            WallLanes<R> lanes(P, wall.velocity());
            batch.count = 0;
            if (commonCoefficients) batch.setCoefficients(*commonCoefficients);
            auto flush = [&] {
                WallLanes<R>& in = lanes;
                batch.template evaluate<N, D>(model, dt, in);
                WallLoad sum = l; // in registers over the batch, not through the capture
                for (int k = 0; k < batch.count; ++k) {
                    const std::uint32_t i = in.particle[k], s = in.slot[k];
                    const Vec3 f = batch.force(k), n = in.normal(k);
                    P.force[i] += f;
                    P.torque[i] += in.torque(k);
                    // Field by field: a whole Vec3 copied from lanes was built on the stack and
                    // read back wider than it was written (a stalled store forwarding).
                    assign(c.force[s], f);
                    c.overlap[s] = in.overlap[k];
                    c.normalForce[s] = batch.fn[k];
                    assign(c.normal[s], n);
                    c.history[s] = batch.history(k);
                    const Vec3 fnVec = batch.fn[k] * n;
                    sum.normal -= fnVec;
                    sum.tangential -= f - fnVec;
                    sum.normalMagnitude += batch.fn[k];
                    ++sum.contacts;
                }
                l = sum;
                batch.count = 0;
            };
            // Local pointers, as in the pair kernel.
            const Vec3* const x = P.position.data();
            const double* const radius = P.radius.data();
            const std::uint16_t* const material = P.material.data();
            const std::uint32_t* const particle = c.particle.data();
            double* const overlap = c.overlap.data();
            for (std::size_t s = range.begin(); s != range.end(); ++s) {
                const std::uint32_t i = particle[s];
                double delta;
                Vec3 n;
                if (!wall.touch(x[i], radius[i], delta, n)) {
                    if (overlap[s] != 0.0) { // the contact just opened
                        c.history[s] = {};
                        c.force[s] = {};
                        overlap[s] = c.normalForce[s] = 0.0;
                    }
                    continue;
                }
                if (delta > radius[i]) passedThrough.store(true, std::memory_order_relaxed);
                const int lane = commonCoefficients ? batch.add(c.history[s])
                                                    : batch.add(coeff(material[i], wallMaterial), c.history[s]);
                lanes.set(lane, std::uint32_t(s), i, delta, n);
                if (batch.full()) flush();
            }
            if (batch.count > 0) flush();
            return l;
        },
        [](WallLoad a, const WallLoad& b) {
            a.normal += b.normal;
            a.tangential += b.tangential;
            a.normalMagnitude += b.normalMagnitude;
            a.contacts += b.contacts;
            return a;
        });
}

template <NormalLaw N, NormalDamping D, RollingLaw R>
void wallKernel(ParticleStore& P, const std::vector<std::unique_ptr<Wall>>& walls, std::vector<WallContactColumn>& cols,
                const CoefficientTable& coeff, const std::optional<std::uint16_t>& common, const ContactModel& model,
                double dt, std::atomic<bool>& passedThrough, std::vector<WallLoad>& loads)
{
    // Wall by wall, over the particles that may touch it; each particle still receives its wall
    // forces in wall order, so the sums do not depend on the lists.
    loads.resize(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const Wall& wall = *walls[w];
        auto run = [&](const auto& typed) {
            loads[w] = wallContacts<N, D, R>(P, typed, cols[w], coeff, common, model, dt, passedThrough);
        };
        // The exact type, not a dynamic_cast: the walls' classes are final, and a dynamic_cast
        // walked the type hierarchy every step (about 90 instructions a wall).
        const std::type_info& type = typeid(wall);
        if (type == typeid(PlaneWall))
            run(static_cast<const PlaneWall&>(wall));
        else if (type == typeid(CylinderWall))
            run(static_cast<const CylinderWall&>(wall));
        else
            run(wall);
    }
}

/// Calls f.template operator()<N, D, R>() with the model's parts as compile-time values.
template <class F> void dispatch(const ContactModel& m, F&& f)
{
    auto withRolling = [&]<NormalLaw N, NormalDamping D>() {
        switch (m.rolling) {
        case RollingLaw::None:
            f.template operator()<N, D, RollingLaw::None>();
            break;
        case RollingLaw::ConstantTorque:
            f.template operator()<N, D, RollingLaw::ConstantTorque>();
            break;
        case RollingLaw::SpringDashpot:
            f.template operator()<N, D, RollingLaw::SpringDashpot>();
            break;
        }
    };
    if (m.normal == NormalLaw::Linear)
        withRolling.template operator()<NormalLaw::Linear, NormalDamping::Viscoelastic>();
    else if (m.damping == NormalDamping::NonAttractive)
        withRolling.template operator()<NormalLaw::Hertz, NormalDamping::NonAttractive>();
    else
        withRolling.template operator()<NormalLaw::Hertz, NormalDamping::Viscoelastic>();
}

} // namespace

void World::computeForces()
{
    const std::size_t n = particles.size();
    for (auto& p : plugins)
        if (p->forcePhase() == ForcePhase::Body) p->addForces(*this);
    lap(Profile::Plugins);

    const double dt = settings.dt;
    const auto& common = mKernels->commonMaterial;
    const CoefficientTable& coeff = mKernels->coeff;
    dispatch(contactModel, [&]<NormalLaw N, NormalDamping D, RollingLaw R>() {
        pairKernel<N, D, R>(particles, mPairs, coeff, common ? &coeff(*common, *common) : nullptr, contactModel, dt,
                            settings.periodic, mPassedThrough);
    });
    // The second members' shares, summed onto each in its pairs' order: one flat loop over a
    // range's entries (a loop per particle lost a mispredicted exit each).
    forEachRange(
        n,
        [&](const IndexRange& range) {
            const std::uint32_t* const revPair = mPairs.revPair.data();
            const std::uint32_t* const partner = mPairs.partner.data();
            const Vec3* const pairForce = mPairs.force.data();
            const Vec3* const pairTorque = mPairs.torqueSecond.data();
            Vec3* const force = particles.force.data();
            Vec3* const torque = particles.torque.data();
            const std::uint32_t end = mPairs.revOffset[range.end()];
            for (std::uint32_t q = mPairs.revOffset[range.begin()]; q < end; ++q) {
                const std::uint32_t p = revPair[q], i = partner[p];
                force[i] -= pairForce[p];
                torque[i] += pairTorque[p];
            }
        },
        kLightInlineMax);
    lap(Profile::Contacts);

    if (!walls.empty()) {
        dispatch(contactModel, [&]<NormalLaw N, NormalDamping D, RollingLaw R>() {
            wallKernel<N, D, R>(particles, walls, mWallContacts, coeff, common, contactModel, dt, mPassedThrough,
                                mWallLoads);
        });
    }
    lap(Profile::Walls);

    for (auto& p : plugins)
        if (p->forcePhase() == ForcePhase::AfterContacts) p->addForces(*this);
    lap(Profile::Plugins);
}

// ---------------------------------------------------------------------------------------------
// Integration (velocity Verlet, translation and rotation)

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

bool World::stepFailed(bool finite)
{
    mFailure = std::string(finite ? "a particle is passing through another or through a wall (overlap above half "
                                    "the smaller diameter)"
                                  : "the state became non-finite") +
               " at step " + std::to_string(step) + " (t = " + std::to_string(time) + " s): " + diagnose();
    return false;
}

bool World::advance()
{
    mLapStart = Profile::now();
    double maxDisplacement2 = 0.0;
    if (!firstHalfKick(maxDisplacement2)) return stepFailed(false);
    for (auto& wall : walls) wall->move(settings.dt);
    lap(Profile::Integrate);
    const double halfSkin = 0.5 * settings.skin;
    if (maxDisplacement2 > halfSkin * halfSkin) {
        rebuildNeighbors(true);
        lap(Profile::Neighbors);
    }

    try {
        computeForces();
    } catch (const StepFailure& e) {
        mFailure = std::string("step ") + std::to_string(step + 1) + ": " + e.what();
        return false;
    }

    const bool finite = secondHalfKick();
    lap(Profile::Integrate);
    time += settings.dt;
    ++step;
    if (!finite || mPassedThrough) return stepFailed(finite);
    try {
        for (auto& p : plugins) {
            p->afterStep(*this);
            lap(p->writesOutput() ? Profile::Output : Profile::Plugins);
        }
    } catch (const StepFailure& e) {
        mFailure = "step " + std::to_string(step) + " (t = " + std::to_string(time) + " s): " + e.what();
        return false;
    }
    return true;
}

// ---------------------------------------------------------------------------------------------
// Diagnostics

double World::kineticEnergy() const
{
    const auto& P = particles;
    return deterministicSum<double>(P.size(), [&](std::size_t i) {
        const double inertia = 0.4 * P.mass[i] * P.radius[i] * P.radius[i];
        return 0.5 * P.mass[i] * norm2(P.velocity[i]) + 0.5 * inertia * norm2(P.omega[i]);
    });
}

Vec3 World::momentum() const
{
    const auto& P = particles;
    return deterministicSum<Vec3>(P.size(), [&](std::size_t i) { return P.mass[i] * P.velocity[i]; });
}

Vec3 World::angularMomentum() const
{
    const auto& P = particles;
    return deterministicSum<Vec3>(P.size(), [&](std::size_t i) {
        const double inertia = 0.4 * P.mass[i] * P.radius[i] * P.radius[i];
        return P.mass[i] * cross(P.position[i], P.velocity[i]) + inertia * P.omega[i];
    });
}

std::size_t World::touchingPairs() const
{
    return std::size_t(std::count_if(mPairs.overlap.begin(), mPairs.overlap.end(), [](double d) { return d > 0.0; }));
}

double World::maxOverlapRatio() const
{
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < mPairs.offset.size(); ++i)
        for (std::uint32_t p = mPairs.offset[i]; p < mPairs.offset[i + 1]; ++p)
            if (mPairs.overlap[p] > 0.0) {
                const double dmin = 2.0 * std::min(particles.radius[i], particles.radius[mPairs.partner[p]]);
                worst = std::max(worst, mPairs.overlap[p] / dmin);
            }
    for (const auto& c : mWallContacts)
        for (std::size_t s = 0; s < c.size(); ++s)
            worst = std::max(worst, c.overlap[s] / (2.0 * particles.radius[c.particle[s]]));
    return worst;
}

std::uint64_t World::stateHash() const
{
    std::uint64_t h = 1469598103934665603ULL;
    auto mix = [&](const void* data, std::size_t bytes) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t k = 0; k < bytes; ++k) h = (h ^ b[k]) * 1099511628211ULL;
    };
    for (std::uint32_t i : particles.indexById()) {
        if (i == UINT32_MAX) continue;
        mix(&particles.position[i], sizeof(Vec3));
        mix(&particles.velocity[i], sizeof(Vec3));
        mix(&particles.omega[i], sizeof(Vec3));
    }
    return h;
}

std::string World::diagnose() const
{
    std::ostringstream s;
    const auto& P = particles;
    for (std::size_t i = 0; i < P.size(); ++i) {
        if (!isFinite(P.position[i]) || !isFinite(P.velocity[i]) || !isFinite(P.omega[i])) {
            s << "particle id " << P.id[i] << " has a non-finite state; ";
            break;
        }
    }
    double worst = 0.0;
    std::string where = "no contact";
    for (std::size_t i = 0; i + 1 < mPairs.offset.size(); ++i)
        for (std::uint32_t p = mPairs.offset[i]; p < mPairs.offset[i + 1]; ++p) {
            const std::uint32_t j = mPairs.partner[p];
            const double ratio = mPairs.overlap[p] / (2.0 * std::min(P.radius[i], P.radius[j]));
            if (ratio > worst || std::isnan(mPairs.overlap[p])) {
                worst = ratio;
                std::ostringstream w;
                w << "particles " << P.id[i] << " and " << P.id[j] << " (overlap " << mPairs.overlap[p] << " m, "
                  << 100.0 * ratio << " % of the smaller diameter, normal force " << mPairs.normalForce[p] << " N)";
                where = w.str();
            }
        }
    for (std::size_t w = 0; w < mWallContacts.size(); ++w)
        for (std::size_t slot = 0; slot < mWallContacts[w].size(); ++slot) {
            const std::uint32_t i = mWallContacts[w].particle[slot];
            const double ratio = mWallContacts[w].overlap[slot] / (2.0 * P.radius[i]);
            if (ratio > worst) {
                worst = ratio;
                std::ostringstream o;
                o << "particle " << P.id[i] << " and wall " << w << " (overlap " << mWallContacts[w].overlap[slot]
                  << " m, " << 100.0 * ratio << " % of its diameter)";
                where = o.str();
            }
        }
    s << "largest overlap: " << where;
    return s.str();
}

} // namespace pellet
