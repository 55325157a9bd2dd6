// The neighbour search: the Verlet pair list over a cell grid, the Morton reordering of the
// store, and the contact history carried across list builds and checkpoints.

#include "pellet/engine/world.hpp"

#include "pellet/engine/parallel.hpp"
#include "world_kernels.hpp"

#include <algorithm>
#include <limits>
#include <mutex>
#include <numeric>

#include <tbb/parallel_sort.h>

namespace pellet {

namespace {

std::uint64_t canonicalKey(ParticleId a, ParticleId b)
{
    return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

} // namespace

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
} // namespace pellet
