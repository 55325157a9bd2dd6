#include "multigrid.hpp"

#include "pellet/engine/parallel.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace pellet::fluid {

namespace {

constexpr std::size_t kCoarsest = 256; // cells at most on the level solved directly

int half(int i) { return i >= 0 ? i / 2 : -((1 - i) / 2); } // floor(i / 2)

} // namespace

AggregationMultigrid::AggregationMultigrid(const Grid& grid)
{
    Level fine;
    const std::size_t n = grid.size();
    fine.neighbor.resize(n);
    std::vector<std::array<int, 3>> ijk(n);
    for (std::size_t c = 0; c < n; ++c) {
        ijk[c] = grid.ijk(c);
        for (std::size_t f = 0; f < 6; ++f) {
            const auto nb = grid.neighbors(c)[f];
            fine.neighbor[c][f] = nb >= 0 ? nb : std::int32_t(c); // itself: no neighbour
        }
    }
    mLevels.push_back(std::move(fine));
    colour(mLevels.back(), ijk);
    while (mLevels.back().neighbor.size() > kCoarsest) {
        Level coarse;
        std::vector<std::array<int, 3>> coarseIjk;
        std::vector<std::int32_t> parent;
        coarsen(mLevels.back(), ijk, coarse, coarseIjk, parent);
        if (coarse.neighbor.size() == mLevels.back().neighbor.size()) break; // nothing left to merge
        // The children of each coarse cell in ascending order, for a restriction in parallel.
        coarse.childStart.assign(coarseIjk.size() + 1, 0);
        for (const auto P : parent) ++coarse.childStart[std::size_t(P) + 1];
        for (std::size_t p = 0; p < coarseIjk.size(); ++p) coarse.childStart[p + 1] += coarse.childStart[p];
        coarse.children.resize(parent.size());
        std::vector<std::uint32_t> next(coarse.childStart.begin(), coarse.childStart.end() - 1);
        for (std::size_t c = 0; c < parent.size(); ++c)
            coarse.children[next[std::size_t(parent[c])]++] = std::uint32_t(c);
        mLevels.back().parent = std::move(parent);
        ijk = std::move(coarseIjk);
        mLevels.push_back(std::move(coarse));
        colour(mLevels.back(), ijk);
    }
    for (auto& L : mLevels) {
        const std::size_t m = L.neighbor.size();
        L.coupling.assign(m, {});
        L.diag.assign(m, 0.0), L.inverseDiag.assign(m, 0.0);
        L.r.assign(m, 0.0), L.z.assign(m, 0.0);
    }
}

void AggregationMultigrid::colour(Level& L, const std::vector<std::array<int, 3>>& ijk)
{
    const std::size_t n = L.neighbor.size();
    auto parity = [&](std::size_t c) { return std::size_t((ijk[c][0] + ijk[c][1] + ijk[c][2]) & 1); };
    for (std::size_t c = 0; c < n; ++c)
        for (std::size_t f = 0; f < 6; ++f) {
            const auto m = std::size_t(L.neighbor[c][f]);
            if (m != c && parity(m) == parity(c)) return; // an odd periodic extent: no colouring
        }
    for (std::size_t c = 0; c < n; ++c) L.colour[parity(c)].push_back(std::uint32_t(c));
}

void AggregationMultigrid::coarsen(const Level& fine, const std::vector<std::array<int, 3>>& ijk, Level& coarse,
                                   std::vector<std::array<int, 3>>& coarseIjk, std::vector<std::int32_t>& parent)
{
    const std::size_t n = fine.neighbor.size();
    std::unordered_map<std::uint64_t, std::int32_t> index;
    parent.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
        const std::array<int, 3> b{half(ijk[c][0]), half(ijk[c][1]), half(ijk[c][2])};
        const std::uint64_t key = (std::uint64_t(std::uint32_t(b[0]) & 0x1fffff) << 42) |
                                  (std::uint64_t(std::uint32_t(b[1]) & 0x1fffff) << 21) |
                                  std::uint64_t(std::uint32_t(b[2]) & 0x1fffff);
        const auto [it, added] = index.try_emplace(key, std::int32_t(coarseIjk.size()));
        if (added) coarseIjk.push_back(b);
        parent[c] = it->second;
    }
    const std::size_t m = coarseIjk.size();
    coarse.neighbor.resize(m);
    for (std::size_t p = 0; p < m; ++p) coarse.neighbor[p].fill(std::int32_t(p));
    for (std::size_t c = 0; c < n; ++c)
        for (std::size_t f = 0; f < 6; ++f) {
            const auto P = parent[c], Q = parent[std::size_t(fine.neighbor[c][f])];
            if (P == Q) continue;
            auto& slot = coarse.neighbor[std::size_t(P)][f];
            if (slot != P && slot != Q) throw std::logic_error("multigrid: a block has two neighbours on one side");
            slot = Q;
        }
}

void AggregationMultigrid::setup(const std::vector<double>& diag, const std::vector<std::array<double, 6>>& coupling)
{
    Level& fine = mLevels.front();
    forEachIndex(
        fine.size(),
        [&](std::size_t c) {
            fine.diag[c] = diag[c];
            for (std::size_t f = 0; f < 6; ++f)
                fine.coupling[c][f] = fine.neighbor[c][f] == std::int32_t(c) ? 0.0 : coupling[c][f];
        },
        kLightInlineMax);
    for (std::size_t l = 0; l + 1 < mLevels.size(); ++l) {
        const Level& F = mLevels[l];
        Level& C = mLevels[l + 1];
        // Each coarse cell sums its own children, in ascending order: parallel over the coarse
        // cells, and the same sums as a pass over the fine cells in order.
        forEachIndex(
            C.size(),
            [&](std::size_t P) {
                double d = 0.0;
                std::array<double, 6> a{};
                for (auto k = C.childStart[P]; k < C.childStart[P + 1]; ++k) {
                    const std::size_t c = C.children[k];
                    d += F.diag[c];
                    for (std::size_t f = 0; f < 6; ++f) {
                        if (std::size_t(F.parent[std::size_t(F.neighbor[c][f])]) == P)
                            d -= F.coupling[c][f]; // a coupling within the block (0 for "no neighbour")
                        else
                            a[f] += F.coupling[c][f];
                    }
                }
                C.diag[P] = d, C.coupling[P] = a;
            },
            kLightInlineMax);
    }
    for (auto& L : mLevels)
        forEachIndex(
            L.size(), [&](std::size_t c) { L.inverseDiag[c] = 1.0 / L.diag[c]; }, kLightInlineMax);
    factorCoarsest();
}

void AggregationMultigrid::factorCoarsest()
{
    const Level& L = mLevels.back();
    const std::size_t m = L.size();
    std::vector<double>& A = mCholesky;
    A.assign(m * m, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
        A[i * m + i] += L.diag[i];
        for (std::size_t f = 0; f < 6; ++f)
            if (const auto j = std::size_t(L.neighbor[i][f]); j != i) A[i * m + j] -= L.coupling[i][f];
    }
    for (std::size_t j = 0; j < m; ++j) {
        double d = A[j * m + j];
        for (std::size_t k = 0; k < j; ++k) d -= A[j * m + k] * A[j * m + k];
        // A zero pivot is the constant mode of a closed (periodic) domain: that component of the
        // correction is left at zero, which a preconditioner may do.
        const bool singular = !(d > 1e-12 * L.diag[j]);
        A[j * m + j] = singular ? 0.0 : std::sqrt(d);
        for (std::size_t i = j + 1; i < m; ++i) {
            double s = A[i * m + j];
            for (std::size_t k = 0; k < j; ++k) s -= A[i * m + k] * A[j * m + k];
            A[i * m + j] = singular ? 0.0 : s / A[j * m + j];
        }
    }
}

void AggregationMultigrid::solveCoarsest()
{
    Level& L = mLevels.back();
    const std::size_t m = L.size();
    const std::vector<double>& A = mCholesky;
    for (std::size_t i = 0; i < m; ++i) { // L y = r
        double s = L.r[i];
        for (std::size_t k = 0; k < i; ++k) s -= A[i * m + k] * L.z[k];
        L.z[i] = A[i * m + i] > 0.0 ? s / A[i * m + i] : 0.0;
    }
    for (std::size_t i = m; i-- > 0;) { // L^T z = y
        double s = L.z[i];
        for (std::size_t k = i + 1; k < m; ++k) s -= A[k * m + i] * L.z[k];
        L.z[i] = A[i * m + i] > 0.0 ? s / A[i * m + i] : 0.0;
    }
}

void AggregationMultigrid::relax(Level& L, std::size_t c)
{
    double s = L.r[c];
    for (std::size_t f = 0; f < 6; ++f) s += L.coupling[c][f] * L.z[std::size_t(L.neighbor[c][f])];
    // The "no neighbour" entries point at c itself with a zero coupling.
    L.z[c] = s * L.inverseDiag[c];
}

void AggregationMultigrid::sweep(Level& L, bool forward)
{
    const std::size_t n = L.size();
    if (L.colour[0].empty() && L.colour[1].empty()) {
        for (std::size_t k = 0; k < n; ++k) relax(L, forward ? k : n - 1 - k);
        return;
    }
    for (const std::size_t colour : {forward ? 0u : 1u, forward ? 1u : 0u}) {
        const auto& cells = L.colour[colour];
        forEachIndex(
            cells.size(), [&](std::size_t k) { relax(L, cells[k]); }, kLightInlineMax);
    }
}

void AggregationMultigrid::sweepFromZero(Level& L)
{
    std::fill(L.z.begin(), L.z.end(), 0.0);
    if (L.colour[0].empty() && L.colour[1].empty()) return sweep(L, true);
    // The red cells' neighbours are black, still zero: their relaxation is z = r / d, the same
    // bits without the six products.
    const auto& red = L.colour[0];
    forEachIndex(
        red.size(), [&](std::size_t k) { L.z[red[k]] = L.r[red[k]] * L.inverseDiag[red[k]]; }, kLightInlineMax);
    const auto& black = L.colour[1];
    forEachIndex(
        black.size(), [&](std::size_t k) { relax(L, black[k]); }, kLightInlineMax);
}

/// The coarse correction's factor (multigrid.hpp).
constexpr double kOvercorrection = 1.5;

void AggregationMultigrid::cycle(std::size_t l)
{
    Level& L = mLevels[l];
    if (l + 1 == mLevels.size()) {
        solveCoarsest();
        return;
    }
    sweepFromZero(L);
    Level& C = mLevels[l + 1];
    // The residual restricted: each coarse cell sums its children's residuals, computed there.
    forEachIndex(
        C.size(),
        [&](std::size_t p) {
            double sum = 0.0;
            for (auto k = C.childStart[p]; k < C.childStart[p + 1]; ++k) {
                const std::size_t c = C.children[k];
                double s = L.r[c] - L.diag[c] * L.z[c];
                for (std::size_t f = 0; f < 6; ++f) s += L.coupling[c][f] * L.z[std::size_t(L.neighbor[c][f])];
                sum += s;
            }
            C.r[p] = sum;
        },
        kLightInlineMax);
    cycle(l + 1);
    forEachIndex(
        L.size(), [&](std::size_t c) { L.z[c] += kOvercorrection * C.z[std::size_t(L.parent[c])]; }, kLightInlineMax);
    sweep(L, false);
}

void AggregationMultigrid::apply(const double* r, double* z)
{
    Level& fine = mLevels.front();
    std::copy(r, r + fine.size(), fine.r.begin());
    cycle(0);
    std::copy(fine.z.begin(), fine.z.end(), z);
}

} // namespace pellet::fluid
