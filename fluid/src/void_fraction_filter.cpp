// The void fraction's filter: implicit diffusion of an amount per cell over the filter length
// (docs/fluid.md, "The void fraction"), solved by conjugate gradients on the window of layers a
// deposit reaches, by the section's modes where a layer is small, or layer by layer for the
// layered models.
#include "stopwatch.hpp"
#include "void_fraction.hpp"

#include "filter_modes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pellet::fluid {

namespace {

// Component-wise arithmetic, so that one conjugate-gradient loop filters a scalar or the
// three components of a vector in lockstep (each component its own CG coefficients).
inline double mul(double a, double b) { return a * b; }
inline Vec3 mul(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline double ratio(double a, double b) { return b != 0.0 ? a / b : 0.0; }
inline Vec3 ratio(const Vec3& a, const Vec3& b) { return {ratio(a.x, b.x), ratio(a.y, b.y), ratio(a.z, b.z)}; }
inline double largest(double a) { return std::abs(a); }
inline double largest(const Vec3& a) { return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}); }

/// Four running sums and maxima: one would chain every addition's latency through the loop.
template <class T> struct Partials {
    std::array<T, 4> s{};
    std::array<double, 4> m{};
    void add(std::size_t j, const T& v, double top)
    {
        s[j] += v;
        m[j] = std::max(m[j], top);
    }
    T sum() const { return (s[0] + s[1]) + (s[2] + s[3]); }
    double max() const { return std::max(std::max(m[0], m[1]), std::max(m[2], m[3])); }
};
/// f(c, j) for c < n, j = c mod 4, unrolled by four.
template <class F> void blocked(std::size_t n, F&& f)
{
    std::size_t c = 0;
    for (; c + 4 <= n; c += 4) f(c, 0), f(c + 1, 1), f(c + 2, 2), f(c + 3, 3);
    for (std::size_t j = 0; c < n; ++c, ++j) f(c, j);
}

/// Jacobi-preconditioned conjugate gradients for A x = rhs from x, until no residual exceeds
/// tol (at most 1000 iterations); apply(x, y) sets y = A x. The work vectors are the buffer's.
template <class T, class Buffer, class Apply>
void conjugateGradients(Apply&& apply, const std::vector<double>& inverse, const std::vector<T>& rhs, std::vector<T>& x,
                        double tol, Buffer& w)
{
    const std::size_t n = x.size();
    std::vector<T>&r = w.r, &z = w.z, &p = w.p, &ap = w.ap;
    apply(x, ap);
    Partials<T> start;
    blocked(n, [&](std::size_t c, std::size_t j) {
        r[c] = rhs[c] - ap[c];
        z[c] = inverse[c] * r[c];
        p[c] = z[c];
        start.add(j, mul(r[c], z[c]), largest(r[c]));
    });
    T rz = start.sum();
    double rmax = start.max();
    for (int it = 0; it < 1000 && rmax > tol; ++it) {
        apply(p, ap);
        Partials<T> dot;
        blocked(n, [&](std::size_t c, std::size_t j) { dot.add(j, mul(p[c], ap[c]), 0.0); });
        const T alpha = ratio(rz, dot.sum());
        Partials<T> update;
        blocked(n, [&](std::size_t c, std::size_t j) {
            x[c] += mul(alpha, p[c]);
            r[c] -= mul(alpha, ap[c]);
            z[c] = inverse[c] * r[c];
            update.add(j, mul(r[c], z[c]), largest(r[c]));
        });
        const T rzNew = update.sum();
        rmax = update.max();
        const T beta = ratio(rzNew, rz);
        rz = rzNew;
        for (std::size_t c = 0; c < n; ++c) p[c] = z[c] + mul(beta, p[c]);
    }
}

} // namespace

/// Implicit diffusion of an amount per cell (volume or momentum): filterSteps backward-Euler
/// steps of dc/dt = D lap c with D T = b^2/4, zero flux through walls, inlet and outlet. The
/// solve is restricted to the layers within 4 b of any deposit (the filter's kernel decays as
/// exp(-2 sqrt(steps) z/b), to about 1e-7 there), a window with zero-flux ends. The operator
/// conserves the total; the solver's residual is removed by a uniform shift of the
/// concentration in the window, so the total is conserved to round-off.
template <class T> void VoidFraction::filter(std::vector<T>& amount, WarmStart<T>& guess)
{
    const Grid& g = mGrid;
    if (mSettings.filterLength <= 0.0 || g.size() == 0 || mDeposit.cell.empty()) return;
    // The window of layers: cells are stored layer by layer, so it is an index range.
    const auto [l0, l1] = window();
    const std::size_t c0 = std::size_t(l0) * g.cellsPerLayer(), n = std::size_t(l1 - l0 + 1) * g.cellsPerLayer();
    const SectionStencil& S = sectionStencil();
    if (filtersDirectly()) return filterByModes(std::span<T>(amount.data() + c0, n), c0);
    const std::size_t P = g.cellsPerLayer(), L = std::size_t(l1 - l0 + 1);
    // The diagonal (and its inverse) of a layer: interior, at one end of the window, or alone.
    const bool ring = g.periodicLayers() && L >= 3; // the window is every layer, wrapping
    auto layerKind = [&](std::size_t l) { return ring ? 0 : (L == 1 ? 2 : (l == 0 || l + 1 == L ? 1 : 0)); };
    auto apply = [&](const std::vector<T>& x, std::vector<T>& y) {
        for (std::size_t l = 0; l < L; ++l) {
            const T* xl = x.data() + l * P;
            const T* below = l > 0 ? xl - P : (ring ? x.data() + (L - 1) * P : nullptr);
            const T* above = l + 1 < L ? xl + P : (ring ? x.data() : nullptr);
            T* yl = y.data() + l * P;
            const double* d = S.diag[std::size_t(layerKind(l))].data();
            for (std::size_t c = 0; c < P; ++c) {
                T v = d[c] * xl[c];
                for (std::size_t q = 0; q < 4; ++q) v -= S.weight[c][q] * xl[S.lateral[c][q]];
                yl[c] = v;
            }
            if (below)
                for (std::size_t c = 0; c < P; ++c) yl[c] -= S.vertical[c] * below[c];
            if (above)
                for (std::size_t c = 0; c < P; ++c) yl[c] -= S.vertical[c] * above[c];
        }
    };
    // The Jacobi preconditioner over the window (kept while the window stays).
    if (mInverseDiagFirst != c0 || mInverseDiag.size() != n) {
        mInverseDiag.resize(n);
        for (std::size_t c = 0; c < n; ++c) mInverseDiag[c] = S.inverseDiag[std::size_t(layerKind(c / P))][c % P];
        mInverseDiagFirst = c0;
    }
    const std::vector<double>& inverse = mInverseDiag;

    // Plain references, not a structured binding: the lambdas below capture them, which clang
    // 14 (the fuzz preset's compiler) does not allow for bindings.
    Buffers<T>& buffer = buffers<T>();
    std::vector<T>& conc = buffer.conc;
    std::vector<T>& rhs = buffer.rhs;
    for (auto* v : {&conc, &buffer.r, &buffer.z, &buffer.p, &buffer.ap, &rhs}) v->resize(n);
    T total{};
    for (std::size_t c = 0; c < n; ++c) {
        total += amount[c0 + c];
        conc[c] = (1.0 / g.openVolume(c0 + c)) * amount[c0 + c];
    }
    const bool warmStart = guess.first == c0 && guess.count == n && int(guess.steps.size()) == mSettings.filterSteps;
    guess.steps.resize(std::size_t(mSettings.filterSteps));
    for (int step = 0; step < mSettings.filterSteps; ++step) {
        // From the last fluid step's solution.
        double bmax = 0.0;
        for (std::size_t c = 0; c < n; ++c) {
            rhs[c] = g.openVolume(c0 + c) * conc[c];
            bmax = std::max(bmax, largest(rhs[c]));
        }
        auto& last = guess.steps[std::size_t(step)];
        if (warmStart) conc = last;
        conjugateGradients(apply, inverse, rhs, conc, mSettings.filterTolerance * bmax, buffer);
        last = conc;
    }
    guess.first = c0, guess.count = n;
    T after{};
    double volume = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
        after += g.openVolume(c0 + c) * conc[c];
        volume += g.openVolume(c0 + c);
    }
    const T shift = (1.0 / volume) * (total - after);
    for (std::size_t c = 0; c < n; ++c) amount[c0 + c] = g.openVolume(c0 + c) * (conc[c] + shift);
}

/// The same filter solved directly (filter_modes.hpp): with amounts a = V c and Phi^T V Phi = I,
/// each backward-Euler step is (Lambda + beta T) alpha' = alpha on the modes alpha = Phi^T a.
/// `amount` holds the window's cells, from cell c0 on.
void VoidFraction::filterByModes(std::span<double> amount, std::size_t c0)
{
    const Grid& g = mGrid;
    const std::size_t P = g.cellsPerLayer(), n = amount.size(), layers = n / P;
    if (mModes.count != P) {
        const SectionStencil& S = mStencil;
        std::vector<double> volume(P);
        std::vector<std::array<int, 2>> ij(P);
        for (std::size_t c = 0; c < P; ++c) volume[c] = g.openVolume(c), ij[c] = {g.ijk(c)[0], g.ijk(c)[1]};
        mModes = sectionModes(S.diag[2], S.lateral, S.weight, volume, ij);
    }
    const bool ring = g.periodicLayers() && layers >= 3;
    if (!mModeSolver.factored(P, layers, ring)) {
        const double h = g.cellSize();
        const double kappa = mSettings.filterLength * mSettings.filterLength / (4.0 * mSettings.filterSteps);
        mModeSolver.factor(mModes.lambda, kappa / (h * h), layers, ring);
    }
    mModeAmplitudes.resize(n);
    const double total = std::accumulate(amount.begin(), amount.end(), 0.0);
    mModes.toModes(amount, mModeAmplitudes, layers);
    for (int step = 0; step < mSettings.filterSteps; ++step) mModeSolver.solve(std::span<double>(mModeAmplitudes));
    mModes.fromModes(mModeAmplitudes, amount, layers); // concentrations
    // Amounts again; the operator conserves the total, the round-off goes back by volume.
    double after = 0.0, volume = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
        const double v = g.openVolume(c0 + c);
        amount[c] *= v;
        after += amount[c];
        volume += v;
    }
    const double shift = (total - after) / volume;
    for (std::size_t c = 0; c < n; ++c) amount[c] += g.openVolume(c0 + c) * shift;
}

/// A vector amount, component by component.
void VoidFraction::filterByModes(std::span<Vec3> amount, std::size_t c0)
{
    std::vector<double>& component = mModeComponent;
    component.resize(amount.size());
    for (int d = 0; d < 3; ++d) {
        for (std::size_t c = 0; c < amount.size(); ++c) component[c] = amount[c][d];
        filterByModes(std::span<double>(component), c0);
        for (std::size_t c = 0; c < amount.size(); ++c) amount[c][d] = component[c];
    }
}

/// The filter's matrix V + kappa L, from one layer's cross-section: the region is prismatic,
/// so every layer has the same coefficients; only the window's end layers miss a vertical
/// neighbour. A missing lateral neighbour (the wall) points at the cell itself with weight 0.
const VoidFraction::SectionStencil& VoidFraction::sectionStencil()
{
    SectionStencil& S = mStencil;
    const Grid& g = mGrid;
    const std::size_t P = g.cellsPerLayer();
    if (S.vertical.size() == P) return S;
    const double h = g.cellSize();
    const double kappa = mSettings.filterLength * mSettings.filterLength / (4.0 * mSettings.filterSteps); // D dT
    S.lateral.assign(P, {});
    S.weight.assign(P, {});
    S.vertical.assign(P, 0.0);
    for (auto& d : S.diag) d.assign(P, 0.0);
    for (auto& d : S.inverseDiag) d.assign(P, 0.0);
    for (std::size_t c = 0; c < P; ++c) { // the first layer's cells stand for all
        double lateral = 0.0;
        for (std::size_t f = 0; f < 4; ++f) {
            const std::int32_t nb = g.neighbors(c)[f];
            const double a = nb >= 0 ? kappa * g.faceFraction(c, int(f)) * h : 0.0; // kappa A_f / h
            S.lateral[c][f] = g.neighborsOrSelf(c)[f];
            S.weight[c][f] = a;
            lateral += a;
        }
        S.vertical[c] = kappa * g.openFraction()[c] * h; // the axial faces' open fraction is the cell's
        const double base = g.openVolume(c) + lateral;
        S.diag[0][c] = base + 2.0 * S.vertical[c];
        S.diag[1][c] = base + S.vertical[c];
        S.diag[2][c] = base;
        for (std::size_t k = 0; k < 3; ++k) S.inverseDiag[k][c] = 1.0 / S.diag[k][c];
    }
    return S;
}

VoidFraction::Window VoidFraction::window() const
{
    const Grid& g = mGrid;
    if (g.periodicLayers()) return {0, g.layers() - 1}; // a ring of layers has no ends
    Window w{g.layers(), -1};
    for (auto c : mDeposit.cell)
        w.first = std::min(w.first, g.layer(std::size_t(c))), w.last = std::max(w.last, g.layer(std::size_t(c)));
    const int margin = int(std::ceil(4.0 * mSettings.filterLength / g.cellSize()));
    return {std::max(0, w.first - margin), std::min(g.layers() - 1, w.last + margin)};
}

void VoidFraction::filterLayers(std::vector<Vec3>& conc, Window w)
{
    // Each step: C_k + beta (2 C_k - C_k-1 - C_k+1) = C_k^old with beta = kappa / h^2, with zero
    // flux at the window's ends, or around the ring of layers of a periodic box: the uniform
    // mode (lambda = 1) of the 3D filter's direct solve.
    const double h = mGrid.cellSize();
    const double beta = mSettings.filterLength * mSettings.filterLength / (4.0 * mSettings.filterSteps) / (h * h);
    const std::size_t n = std::size_t(w.last - w.first + 1);
    const bool ring = mGrid.periodicLayers() && n >= 3;
    if (n <= 1 || (mGrid.periodicLayers() && !ring)) return;
    if (!mLayerSolver.factored(1, n, ring)) mLayerSolver.factor(std::vector<double>{1.0}, beta, n, ring);
    const std::span<Vec3> x(conc.data() + w.first, n);
    for (int step = 0; step < mSettings.filterSteps; ++step) mLayerSolver.solve(x);
}

void VoidFraction::spreadLayers(std::span<const Vec3> perParticle, std::vector<Vec3>& perLayer)
{
    const Grid& g = mGrid;
    perLayer.assign(std::size_t(g.layers()), Vec3{});
    for (std::size_t p = 0; p + 1 < mDeposit.start.size() && p < perParticle.size(); ++p)
        for (std::uint32_t k = mDeposit.start[p]; k < mDeposit.start[p + 1]; ++k)
            perLayer[std::size_t(g.layer(std::size_t(mDeposit.cell[k])))] += mDeposit.weight[k] * perParticle[p];
    if (mSettings.scheme != VoidScheme::Diffusion || mSettings.filterLength <= 0.0 || mDeposit.cell.empty()) return;
    auto t0 = Clock::now();
    // Every layer has the same open volume: concentrations and totals filter alike.
    filterLayers(perLayer, window());
    mFilterSeconds += since(t0);
}

void VoidFraction::adjointLayers(std::vector<Vec3>& field)
{
    if (mSettings.scheme != VoidScheme::Diffusion || mSettings.filterLength <= 0.0 || mDeposit.cell.empty()) return;
    auto t0 = Clock::now();
    filterLayers(field, window());
    mFilterSeconds += since(t0);
}

template void VoidFraction::filter(std::vector<double>&, WarmStart<double>&);
template void VoidFraction::filter(std::vector<Vec3>&, WarmStart<Vec3>&);

} // namespace pellet::fluid
