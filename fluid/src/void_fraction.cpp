#include "void_fraction.hpp"
#include "stopwatch.hpp"

#include "cfdem_schemes.hpp"
#include "geometry.hpp"
#include "state_columns.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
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

std::string voidSchemeName(VoidScheme scheme)
{
    for (const auto& [name, s] : kSchemes)
        if (s == scheme) return name;
    return "?";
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

} // namespace pellet::fluid
