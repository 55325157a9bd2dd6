#include "void_fraction.hpp"
#include "stopwatch.hpp"

#include "cfdem_schemes.hpp"
#include "geometry.hpp"
#include "state_columns.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace pellet::fluid {

namespace {

const std::vector<std::pair<std::string, VoidScheme>> kSchemes = {{"diffusion", VoidScheme::Diffusion},
                                                                  {"centre", VoidScheme::Centre},
                                                                  {"divided", VoidScheme::Divided},
                                                                  {"big_particle", VoidScheme::BigParticle},
                                                                  {"cfdem_big_particle", VoidScheme::CfdemBigParticle},
                                                                  {"cfdem_divided", VoidScheme::CfdemDivided}};

/// N = 1 + shells * perShell points of the unit sphere, each standing for 1/N of its volume:
/// a central ball, then shells of equal volume with points at their volume-centroid radius on
/// Fibonacci directions (rotated from shell to shell).
std::vector<Vec3> equalVolumePoints(int shells, int perShell)
{
    const int n = 1 + shells * perShell;
    std::vector<Vec3> pts{{0.0, 0.0, 0.0}};
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int s = 0; s < shells; ++s) {
        const double in3 = double(1 + s * perShell) / n, out3 = double(1 + (s + 1) * perShell) / n;
        const double rho = std::cbrt(0.5 * (in3 + out3));
        for (int k = 0; k < perShell; ++k) {
            const double z = 1.0 - (2.0 * k + 1.0) / perShell;
            const double rxy = std::sqrt(1.0 - z * z), phi = golden * k + s * 0.5 * golden;
            pts.push_back({rho * rxy * std::cos(phi), rho * rxy * std::sin(phi), rho * z});
        }
    }
    return pts;
}

} // namespace

VoidScheme parseVoidScheme(const std::string& name)
{
    for (const auto& [n, s] : kSchemes)
        if (n == name) return s;
    throw std::invalid_argument("unknown void-fraction scheme '" + name + "'");
}

std::vector<std::string> voidSchemeNames()
{
    std::vector<std::string> out;
    for (const auto& [n, s] : kSchemes) out.push_back(n);
    return out;
}

VoidFraction::VoidFraction(const Grid& grid, const VoidSettings& settings) : mGrid(grid), mSettings(settings)
{
    if (settings.scheme == VoidScheme::Divided || (settings.scheme == VoidScheme::Diffusion && !settings.exactDeposit))
        mUnitPoints = equalVolumePoints(2, 14); // 29, as CFDEM's
    if (settings.scheme == VoidScheme::BigParticle) mUnitPoints = equalVolumePoints(4, 32);
    const std::size_t n = grid.size();
    mSolid.assign(n, 0.0);
    mEps.assign(n, 1.0);
}

void VoidFraction::depositParticle(const Vec3& x, double r)
{
    const Grid& g = mGrid;
    const std::size_t first = mDeposit.cell.size();
    auto add = [&](std::int32_t c, double w) {
        if (c < 0 || w <= 0.0) return;
        mDeposit.cell.push_back(c);
        mDeposit.weight.push_back(w);
    };
    VoidScheme scheme = mSettings.scheme;
    if (scheme == VoidScheme::Diffusion && !mSettings.exactDeposit) scheme = VoidScheme::Divided;
    switch (scheme) {
    case VoidScheme::Centre: {
        add(g.cellAt(x), 1.0);
        break;
    }
    case VoidScheme::Divided:
    case VoidScheme::BigParticle: {
        // A sub-volume beyond the wall or the bottom is left out (its share goes to the others):
        // the cube of a cell cut by the wall reaches beyond it, and a point there would pile
        // volume into a cell that may hold a percent of a cube of fluid.
        const double R = mSettings.scheme == VoidScheme::BigParticle ? r * mSettings.bigParticleFactor : r;
        for (const auto& u : mUnitPoints) {
            const Vec3 point = x + R * u;
            if (!g.region().contains(point)) continue;
            add(g.cellAt(point), 1.0);
        }
        break;
    }
    case VoidScheme::CfdemBigParticle:
        cfdemBigParticleCells(g, x, r, mSettings.cfdemPorosity, mCovered);
        for (std::int32_t c : mCovered) add(c, 1.0); // equal shares, after the normalisation
        break;
    case VoidScheme::CfdemDivided:
        cfdemDividedCells(g, x, r, mSettings.cfdemPorosity, mCovered);
        for (std::int32_t c : mCovered) add(c, 1.0); // a 29th a marker, after the normalisation
        break;
    case VoidScheme::Diffusion: {
        const double h = g.cellSize();
        const auto lo = g.cellOf(x - Vec3{r, r, r}), hi = g.cellOf(x + Vec3{r, r, r});
        for (int i = lo[0]; i <= hi[0]; ++i)
            for (int j = lo[1]; j <= hi[1]; ++j)
                for (int k = lo[2]; k <= hi[2]; ++k) {
                    const std::int32_t c = g.find(i, j, k);
                    if (c < 0) continue;
                    const Vec3 a = g.cellLow({i, j, k}), b = a + Vec3{h, h, h};
                    add(c, sphereBoxVolume(x, r, a, b));
                }
        break;
    }
    }
    // Normalise: volume that would fall outside the fluid region (a sphere pressed into the
    // wall, a sub-point beyond it) goes to the particle's other cells in proportion.
    double sum = 0.0;
    for (std::size_t k = first; k < mDeposit.weight.size(); ++k) sum += mDeposit.weight[k];
    if (sum <= 0.0) {
        // Entirely outside the grid (above the outlet, say): the particle does not couple.
        mDeposit.cell.resize(first);
        mDeposit.weight.resize(first);
    } else {
        for (std::size_t k = first; k < mDeposit.weight.size(); ++k) mDeposit.weight[k] /= sum;
    }
    mDeposit.start.push_back(std::uint32_t(mDeposit.cell.size()));
}

namespace {

std::vector<double> flat(const std::vector<double>& v) { return v; }
std::vector<double> flat(const std::vector<Vec3>& v) { return flatten(v); }
void unflat(const std::vector<double>& in, std::vector<double>& out) { out = in; }
void unflat(const std::vector<double>& in, std::vector<Vec3>& out) { out = unflatten(in); }

} // namespace

std::vector<std::pair<std::string, std::vector<double>>> VoidFraction::warmStarts() const
{
    std::vector<std::pair<std::string, std::vector<double>>> out;
    auto save = [&](const std::string& name, const auto& w) {
        if (w.steps.empty()) return;
        out.push_back({name + ".extent", {double(w.first), double(w.count), double(w.steps.size())}});
        for (std::size_t k = 0; k < w.steps.size(); ++k)
            out.push_back({name + ".step" + std::to_string(k), flat(w.steps[k])});
    };
    save("volume", mWarmVolume), save("coefficient", mWarmCoefficient);
    save("momentum", mWarmMomentum), save("field", mWarmField);
    return out;
}

void VoidFraction::restoreWarmStarts(const std::vector<std::pair<std::string, std::vector<double>>>& columns)
{
    auto find = [&](const std::string& name) -> const std::vector<double>* {
        for (const auto& [n, v] : columns)
            if (n == name) return &v;
        return nullptr;
    };
    // Anything missing or of another size (another scene's checkpoint): the next solve starts cold.
    auto load = [&](const std::string& name, auto& w) {
        w = {};
        const std::vector<double>* extent = find(name + ".extent");
        if (!extent || extent->size() != 3) return;
        std::remove_reference_t<decltype(w)> saved;
        saved.first = std::size_t((*extent)[0]), saved.count = std::size_t((*extent)[1]);
        saved.steps.resize(std::size_t((*extent)[2]));
        for (std::size_t k = 0; k < saved.steps.size(); ++k) {
            const auto* v = find(name + ".step" + std::to_string(k));
            if (!v) return;
            unflat(*v, saved.steps[k]);
            if (saved.steps[k].size() != saved.count) return;
        }
        w = std::move(saved);
    };
    load("volume", mWarmVolume), load("coefficient", mWarmCoefficient);
    load("momentum", mWarmMomentum), load("field", mWarmField);
}

void VoidFraction::map(std::span<const Vec3> position, std::span<const double> radius)
{
    auto t0 = Clock::now();
    mDeposit.start.assign(1, 0);
    mDeposit.cell.clear();
    mDeposit.weight.clear();
    // Only the last map's window can hold solid: cleared there, eps updated there and in the new one.
    std::fill(mSolid.begin() + std::ptrdiff_t(mTouched.first), mSolid.begin() + std::ptrdiff_t(mTouched.second), 0.0);
    const auto before = mTouched;
    for (std::size_t p = 0; p < position.size(); ++p) depositParticle(position[p], radius[p]);
    addSolid(radius);
    if (mSettings.scheme == VoidScheme::Divided || mSettings.scheme == VoidScheme::BigParticle)
        relieveOverfullCells(radius);
    mDepositSeconds += since(t0);
    t0 = Clock::now();
    if (mSettings.scheme == VoidScheme::Diffusion) filter(mSolid, mWarmVolume);
    mFilterSeconds += since(t0);
    mTouched = {0, 0};
    if (!mDeposit.cell.empty()) {
        const Window w = window();
        mTouched = {std::size_t(w.first) * mGrid.cellsPerLayer(), std::size_t(w.last + 1) * mGrid.cellsPerLayer()};
    }
    const std::size_t from = std::min(before.first, mTouched.first), to = std::max(before.second, mTouched.second);
    mClipped = 0;
    mDropped = 0.0;
    mMinimum = 1.0; // the cells outside both windows hold no solid: eps = 1
    for (std::size_t c = from; c < to; ++c) {
        const double eps = 1.0 - mSolid[c] / mGrid.openVolume(c);
        if (eps < mSettings.minVoidFraction) {
            ++mClipped;
            mDropped += (mSettings.minVoidFraction - eps) * mGrid.openVolume(c);
        }
        mMinimum = std::min(mMinimum, eps);
        mEps[c] = std::max(eps, mSettings.minVoidFraction);
    }
}

namespace {
/// Random close packing of equal spheres (Scott & Kilgour, J. Phys. D 2 (1969) 863): no cell
/// holds more solid than that. It also bounds the drag coefficient a cell takes per volume,
/// sum_p w_p K_p / V_c <= 0.64 K / V_p, whatever the cell's size.
constexpr double kMaxPointSolidFraction = 0.64;
} // namespace

void VoidFraction::addSolid(std::span<const double> radius)
{
    for (std::size_t p = 0; p + 1 < mDeposit.start.size(); ++p) {
        const double v = 4.0 / 3.0 * std::numbers::pi * radius[p] * radius[p] * radius[p];
        for (std::uint32_t k = mDeposit.start[p]; k < mDeposit.start[p + 1]; ++k)
            mSolid[std::size_t(mDeposit.cell[k])] += v * mDeposit.weight[k];
    }
}

void VoidFraction::relieveOverfullCells(std::span<const double> radius)
{
    const std::size_t particles = mDeposit.start.size() - 1;
    mScale.resize(mGrid.size());
    for (int pass = 0; pass < 32; ++pass) {
        bool overfull = false;
        for (std::size_t c = 0; c < mSolid.size(); ++c) {
            const double cap = kMaxPointSolidFraction * mGrid.openVolume(c);
            mScale[c] = mSolid[c] > cap ? cap / mSolid[c] : 1.0;
            overfull = overfull || mScale[c] < 1.0;
        }
        if (!overfull) return;
        Deposit next;
        next.start.push_back(0);
        for (std::size_t p = 0; p < particles; ++p) {
            const std::size_t first = next.cell.size();
            double freed = 0.0, spare = 0.0;
            for (std::uint32_t k = mDeposit.start[p]; k < mDeposit.start[p + 1]; ++k) {
                const std::int32_t c = mDeposit.cell[k];
                const double scale = mScale[std::size_t(c)], w = mDeposit.weight[k];
                next.cell.push_back(c);
                next.weight.push_back(scale * w);
                freed += (1.0 - scale) * w;
                if (scale == 1.0) spare += w;
            }
            if (freed > 0.0 && spare == 0.0) {
                // Every cell of this particle is packed: it grows into their face neighbours
                // with room, in proportion to their open volumes.
                const std::size_t own = next.cell.size();
                for (std::size_t k = first; k < own; ++k)
                    for (std::int32_t n : mGrid.neighbors(std::size_t(next.cell[k])))
                        if (n >= 0 && mScale[std::size_t(n)] == 1.0 &&
                            std::find(next.cell.begin() + std::ptrdiff_t(first), next.cell.end(), n) ==
                                next.cell.end()) {
                            next.cell.push_back(n);
                            next.weight.push_back(mGrid.openVolume(std::size_t(n)));
                            spare += mGrid.openVolume(std::size_t(n));
                        }
                for (std::size_t k = own; k < next.cell.size(); ++k) next.weight[k] *= freed / spare;
            } else if (freed > 0.0) {
                for (std::size_t k = first; k < next.cell.size(); ++k)
                    if (mScale[std::size_t(next.cell[k])] == 1.0) next.weight[k] += freed * next.weight[k] / spare;
            }
            if (freed > 0.0 && spare == 0.0) // nowhere to go: back where it was
                for (std::size_t k = first; k < next.cell.size(); ++k) next.weight[k] /= 1.0 - freed;
            next.start.push_back(std::uint32_t(next.cell.size()));
        }
        mDeposit = std::move(next);
        std::fill(mSolid.begin(), mSolid.end(), 0.0);
        addSolid(radius);
    }
}

template <class T>
void VoidFraction::spreadAmount(std::span<const T> perParticle, std::vector<T>& perCell, WarmStart<T>& guess)
{
    perCell.assign(mGrid.size(), T{});
    for (std::size_t p = 0; p + 1 < mDeposit.start.size() && p < perParticle.size(); ++p)
        for (std::uint32_t k = mDeposit.start[p]; k < mDeposit.start[p + 1]; ++k)
            perCell[std::size_t(mDeposit.cell[k])] += mDeposit.weight[k] * perParticle[p];
    auto t0 = Clock::now();
    if (mSettings.scheme == VoidScheme::Diffusion) filter(perCell, guess);
    mFilterSeconds += since(t0);
}

void VoidFraction::spread(std::span<const Vec3> perParticle, std::vector<Vec3>& perCell)
{
    spreadAmount(perParticle, perCell, mWarmMomentum);
}

void VoidFraction::spread(std::span<const double> perParticle, std::vector<double>& perCell)
{
    spreadAmount(perParticle, perCell, mWarmCoefficient);
}

void VoidFraction::adjoint(std::vector<Vec3>& field)
{
    if (mSettings.scheme != VoidScheme::Diffusion) return;
    // One filter step maps amounts a -> V A^-1 a; its transpose maps a field g -> A^-1 V g,
    // which is the same step applied to the amount V g, divided by V.
    for (std::size_t c = 0; c < field.size(); ++c) field[c] = mGrid.openVolume(c) * field[c];
    auto t0 = Clock::now();
    filter(field, mWarmField);
    mFilterSeconds += since(t0);
    for (std::size_t c = 0; c < field.size(); ++c) field[c] = (1.0 / mGrid.openVolume(c)) * field[c];
}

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
        for (std::size_t c = 0; c < P; ++c) volume[c] = g.openVolume(c);
        mModes = sectionModes(S.diag[2], S.lateral, S.weight, volume);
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
            S.lateral[c][f] = nb >= 0 ? std::uint32_t(nb) : std::uint32_t(c);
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

} // namespace pellet::fluid
