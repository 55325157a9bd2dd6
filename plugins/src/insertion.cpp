// Insertion of particles: at random without overlap in a box or an upright cylinder, with a
// size distribution, or one given particle; the three insertion plugins registered (the CSV
// file's reader is file_insertion.cpp).

#include "builtin_parts.hpp"

#include "pellet/engine/world.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <unordered_map>

namespace pellet {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Uniform and normal variates from a 64-bit Mersenne twister, written out so that a seed
/// gives the same particles with any standard library.
class Random {
public:
    explicit Random(std::uint64_t seed) : mEngine(seed) {}
    double uniform() { return double(mEngine() >> 11) * 0x1.0p-53; }
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    double normal()
    {
        const double u1 = 1.0 - uniform(), u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    std::uint64_t below(std::uint64_t n) { return std::uint64_t(uniform() * double(n)); }

private:
    std::mt19937_64 mEngine;
};

struct SizeSpec {
    std::string distribution;
    double diameter = 0.0, spread = 0.0, sigma = 0.0, minDiameter = 0.0, maxDiameter = kInf;
    std::vector<double> diameters, fractions;
};

/// The largest diameter the distribution can draw (its mean plus 4 sigma when untruncated).
double largestDiameter(const SizeSpec& s)
{
    if (s.distribution == "discrete")
        return s.diameters.empty() ? 0.0 : *std::max_element(s.diameters.begin(), s.diameters.end());
    if (s.distribution == "bidisperse") return s.diameter * (1.0 + s.spread);
    if (s.distribution == "normal" || s.distribution == "lognormal")
        return std::min(s.maxDiameter, s.diameter + 4.0 * s.sigma);
    return s.diameter;
}

/// Exact counts per class (largest remainder), so 25/50/25 % of 300 is 75/150/75.
std::vector<std::size_t> classCounts(const std::vector<double>& fractions, std::size_t n)
{
    std::vector<std::size_t> counts(fractions.size());
    std::vector<std::pair<double, std::size_t>> remainder;
    std::size_t given = 0;
    for (std::size_t k = 0; k < fractions.size(); ++k) {
        const double exact = fractions[k] * double(n);
        counts[k] = std::size_t(std::floor(exact));
        given += counts[k];
        remainder.push_back({exact - std::floor(exact), k});
    }
    std::stable_sort(remainder.begin(), remainder.end(), [](auto a, auto b) { return a.first > b.first; });
    for (std::size_t k = 0; given < n; ++k, ++given) ++counts[remainder[k % remainder.size()].second];
    return counts;
}

std::vector<double> drawDiameters(const SizeSpec& s, std::size_t n, Random& rng)
{
    std::vector<double> d;
    auto truncated = [&](auto draw) {
        for (std::size_t k = 0; k < n; ++k) {
            double x;
            do x = draw();
            while (x < s.minDiameter || x > s.maxDiameter);
            d.push_back(x);
        }
    };
    if (s.distribution == "mono") {
        d.assign(n, s.diameter);
    } else if (s.distribution == "discrete" || s.distribution == "bidisperse") {
        const auto sizes = s.distribution == "discrete"
                               ? s.diameters
                               : std::vector<double>{s.diameter * (1 - s.spread), s.diameter * (1 + s.spread)};
        const auto fractions = s.distribution == "discrete" ? s.fractions : std::vector<double>{0.5, 0.5};
        const auto counts = classCounts(fractions, n);
        for (std::size_t k = 0; k < sizes.size(); ++k) d.insert(d.end(), counts[k], sizes[k]);
        for (std::size_t k = d.size(); k > 1; --k) std::swap(d[k - 1], d[rng.below(k)]); // Fisher-Yates
    } else if (s.distribution == "normal") {
        truncated([&] { return s.diameter + s.sigma * rng.normal(); });
    } else { // lognormal with the given mean and standard deviation of the diameter
        const double v = std::log(1.0 + (s.sigma * s.sigma) / (s.diameter * s.diameter));
        const double mu = std::log(s.diameter) - 0.5 * v;
        truncated([&] { return std::exp(mu + std::sqrt(v) * rng.normal()); });
    }
    return d;
}

/// A hash grid of the spheres already placed, for the overlap test.
class PlacementGrid {
public:
    explicit PlacementGrid(double cell) : mCell(cell) {}
    void add(const Vec3& x, double r)
    {
        mSpheres.push_back({x, r});
        mCells[key(cellOf(x))].push_back(mSpheres.size() - 1);
    }
    bool free(const Vec3& x, double r, double maxOther) const
    {
        const double reach = r + maxOther;
        const auto lo = cellOf(x - Vec3{reach, reach, reach}), hi = cellOf(x + Vec3{reach, reach, reach});
        for (auto i = lo[0]; i <= hi[0]; ++i)
            for (auto j = lo[1]; j <= hi[1]; ++j)
                for (auto k = lo[2]; k <= hi[2]; ++k) {
                    auto it = mCells.find(key({i, j, k}));
                    if (it == mCells.end()) continue;
                    for (std::size_t q : it->second) {
                        const double s = r + mSpheres[q].second;
                        if (norm2(x - mSpheres[q].first) < s * s) return false;
                    }
                }
        return true;
    }

private:
    std::array<std::int64_t, 3> cellOf(const Vec3& x) const
    {
        return {std::int64_t(std::floor(x.x / mCell)), std::int64_t(std::floor(x.y / mCell)),
                std::int64_t(std::floor(x.z / mCell))};
    }
    static std::uint64_t key(const std::array<std::int64_t, 3>& c)
    {
        return (std::uint64_t(c[0] & 0x1fffff) << 42) | (std::uint64_t(c[1] & 0x1fffff) << 21) |
               std::uint64_t(c[2] & 0x1fffff);
    }
    double mCell;
    std::vector<std::pair<Vec3, double>> mSpheres;
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> mCells;
};

struct Region {
    bool cylinder = false;
    Vec3 lo, hi;         // box
    Vec3 center;         // cylinder axis through (center.x, center.y), along z
    double radius = 0.0; // cylinder
    double zMin = 0.0, zMax = 0.0;

    bool holds(double r) const
    {
        if (cylinder) return radius > r && zMax - zMin > 2 * r;
        return hi.x - lo.x > 2 * r && hi.y - lo.y > 2 * r && hi.z - lo.z > 2 * r;
    }
    Vec3 sample(double r, Random& rng) const
    {
        if (!cylinder)
            return {rng.uniform(lo.x + r, hi.x - r), rng.uniform(lo.y + r, hi.y - r), rng.uniform(lo.z + r, hi.z - r)};
        const double reach = radius - r;
        const double rho = reach * std::sqrt(rng.uniform()), phi = 2 * std::numbers::pi * rng.uniform();
        return {center.x + rho * std::cos(phi), center.y + rho * std::sin(phi), rng.uniform(zMin + r, zMax - r)};
    }
    double volume() const
    {
        return cylinder ? std::numbers::pi * radius * radius * (zMax - zMin)
                        : (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    }
};

class RandomInsertion final : public Plugin {
public:
    RandomInsertion(Region region, SizeSpec sizes, std::size_t count, std::uint16_t material, double density,
                    Vec3 velocity, double velocitySpread, bool fixed, std::uint64_t attempts, std::uint64_t seed)
        : mRegion(region), mSizes(std::move(sizes)), mCount(count), mMaterial(material), mDensity(density),
          mVelocity(velocity), mVelocitySpread(velocitySpread), mFixed(fixed), mAttempts(attempts), mSeed(seed)
    {
    }
    std::string_view name() const override { return "random insertion"; }

    void setup(World& w, bool restarting) override
    {
        if (restarting) return; // the particles come from the checkpoint
        checkMemory(mCount + w.particles.size());
        Random rng(mSeed);
        auto d = drawDiameters(mSizes, mCount, rng);
        checkSolidFraction(d);
        // Largest first: they are the hardest to place.
        std::vector<std::size_t> order(d.size());
        for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
        double maxR = 0.5 * *std::max_element(d.begin(), d.end());
        for (double r : w.particles.radius) maxR = std::max(maxR, r);
        PlacementGrid grid(2.0 * maxR);
        for (std::size_t i = 0; i < w.particles.size(); ++i) grid.add(w.particles.position[i], w.particles.radius[i]);

        std::vector<ParticleInit> placed(d.size());
        double solidVolume = 0.0;
        for (std::size_t n = 0; n < order.size(); ++n) {
            const double r = 0.5 * d[order[n]];
            bool ok = false;
            if (mRegion.holds(r)) {
                for (std::uint64_t a = 0; a < mAttempts && !ok; ++a) {
                    const Vec3 x = mRegion.sample(r, rng);
                    if (grid.free(x, r, maxR)) {
                        grid.add(x, r);
                        placed[order[n]] = {x, mVelocity, {}, r, mDensity, mMaterial, mFixed ? kFlagFixed : kFlagNone};
                        solidVolume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
                        ok = true;
                    }
                }
            }
            if (!ok) {
                std::ostringstream s;
                s << "insertion: the region holds only " << n << " of the " << mCount << " particles (solid fraction "
                  << solidVolume / mRegion.volume() << " reached after " << mAttempts
                  << " attempts for the next one); enlarge the region or insert fewer";
                throw SetupError(s.str());
            }
        }
        // Drawn after all positions, so that a spread leaves the positions of a seed unchanged.
        if (mVelocitySpread > 0.0)
            for (auto& p : placed)
                for (int k = 0; k < 3; ++k) p.velocity[k] += mVelocitySpread * rng.uniform(-1.0, 1.0);
        // Ids follow the drawn order, not the placement order.
        for (const auto& p : placed) w.particles.add(p);
    }

private:
    /// Refuses at once a count the machine cannot hold, instead of failing to allocate later:
    /// what a run adds per particle in a dense bed with an output (runBytesPerParticle, about
    /// 1.2 kB: its store, neighbour lists, contacts).
    static void checkMemory(std::size_t particles)
    {
        const double each = runBytesPerParticle(ParticleStore{}, true), need = double(particles) * each;
        const double have = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
        if (have > 0.0 && need > have) {
            std::ostringstream s;
            s << std::setprecision(3) << "insertion: " << particles << " particles need about " << need / 1073741824.0
              << " GiB (about " << each << " B each), more than this machine's " << have / 1073741824.0
              << " GiB; insert fewer";
            throw SetupError(s.str());
        }
    }

    /// Refuses a region too small for the spheres' volume: random packings of spheres stop
    /// below 0.64 (random close packing), random sequential insertion near 0.38.
    void checkSolidFraction(const std::vector<double>& d) const
    {
        double solid = 0.0;
        for (double di : d) solid += std::numbers::pi / 6.0 * di * di * di;
        const double fraction = solid / mRegion.volume();
        if (fraction > 0.64) {
            std::ostringstream s;
            s << std::setprecision(3) << "insertion: " << mCount << " particles would fill " << fraction
              << " of the region's volume; no random packing of spheres exceeds 0.64 (random insertion stops near "
                 "0.38): enlarge the region or insert fewer";
            throw SetupError(s.str());
        }
    }

    Region mRegion;
    SizeSpec mSizes;
    std::size_t mCount;
    std::uint16_t mMaterial;
    double mDensity;
    Vec3 mVelocity;
    double mVelocitySpread;
    bool mFixed;
    std::uint64_t mAttempts, mSeed;
};

/// One particle at a given place, with given velocity and spin (verification scenes).
class SingleParticle final : public Plugin {
public:
    explicit SingleParticle(ParticleInit p) : mInit(p) {}
    std::string_view name() const override { return "particle"; }
    void setup(World& w, bool restarting) override
    {
        if (!restarting) w.particles.add(mInit);
    }

private:
    ParticleInit mInit;
};

SizeSpec sizeSpec(const Params& p)
{
    SizeSpec s;
    s.distribution = p.string("distribution");
    s.diameter = p.real("diameter");
    s.spread = p.real("spread");
    s.sigma = p.real("sigma");
    s.minDiameter = p.real("min_diameter");
    s.maxDiameter = p.real("max_diameter");
    s.diameters = p.reals("diameters");
    s.fractions = p.reals("fractions");
    const bool needsDiameter = s.distribution != "discrete";
    if (needsDiameter && !(s.diameter > 0.0))
        throw ParamError("diameter", "distribution '" + s.distribution + "' needs diameter > 0");
    if (s.distribution == "discrete") {
        if (s.diameters.empty()) throw ParamError("diameters", "distribution 'discrete' needs a list of diameters");
        if (s.fractions.size() != s.diameters.size())
            throw ParamError("fractions",
                             "needs one fraction per diameter (" + std::to_string(s.diameters.size()) + ")");
        double sum = 0.0;
        for (double f : s.fractions) sum += f;
        if (std::abs(sum - 1.0) > 1e-9)
            throw ParamError("fractions", "fractions must add up to 1 (they add up to " + std::to_string(sum) + ")");
    }
    if (s.distribution == "bidisperse" && !(s.spread > 0.0 && s.spread < 1.0))
        throw ParamError("spread", "distribution 'bidisperse' needs 0 < spread < 1");
    if ((s.distribution == "normal" || s.distribution == "lognormal")) {
        if (!(s.sigma > 0.0)) throw ParamError("sigma", "distribution '" + s.distribution + "' needs sigma > 0");
        if (s.minDiameter <= 0.0 && s.distribution == "normal")
            throw ParamError("min_diameter", "a normal distribution needs min_diameter > 0 (it is truncated there)");
        if (!(s.maxDiameter < kInf)) throw ParamError("max_diameter", "needs a finite max_diameter (truncation)");
        if (!(s.minDiameter < s.diameter && s.diameter < s.maxDiameter))
            throw ParamError("diameter", "the mean diameter must lie between min_diameter and max_diameter");
    }
    return s;
}

std::vector<ParamSpec> randomInsertionParams()
{
    return {intParam("count", "number of particles", std::nullopt, 1, 1e8),
            stringParam("material", "material of the particles", std::nullopt),
            stringParam("region", "shape of the region the centres are drawn in", "box", {"box", "cylinder"}),
            vectorParam("min", "m", "box: lower corner", Vec3{}),
            vectorParam("max", "m", "box: upper corner", Vec3{}),
            vectorParam("center", "m", "cylinder: a point of its (vertical) axis; z is ignored", Vec3{}),
            realParam("radius", "m", "cylinder: radius", 0.0, 0.0),
            realParam("z_min", "m", "cylinder: bottom", 0.0),
            realParam("z_max", "m", "cylinder: top", 0.0),
            stringParam("distribution", "size distribution", "mono",
                        {"mono", "discrete", "bidisperse", "normal", "lognormal"}),
            realParam("diameter", "m",
                      "mono: the diameter; bidisperse: the mean d of d(1 +- spread); normal and "
                      "lognormal: the mean diameter",
                      0.0, 0.0),
            realListParam("diameters", "m", "discrete: the diameters", std::vector<double>{}, 0.0, kInf, true),
            realListParam("fractions", "-", "discrete: number fraction of each diameter (adding up to 1)",
                          std::vector<double>{}, 0.0, 1.0),
            realParam("spread", "-", "bidisperse: relative half-difference s", 0.0, 0.0, 1.0),
            realParam("sigma", "m", "normal and lognormal: standard deviation of the diameter", 0.0, 0.0),
            realParam("min_diameter", "m", "normal and lognormal: truncation below", 0.0, 0.0),
            realParam("max_diameter", "m", "normal and lognormal: truncation above", kInf, 0.0),
            vectorParam("velocity", "m/s", "initial velocity of every particle", Vec3{}),
            realParam("velocity_spread", "m/s", "adds to each velocity component a uniform random value in +-this", 0.0,
                      0.0),
            boolParam("fixed", "the particles are not moved by the integrator (a rough base, an obstacle)", false),
            intParam("attempts", "random positions tried per particle before giving up", 100000, 1, 1e9)};
}

/// The random insertion's region from its keys, checked.
Region randomRegion(const Params& p)
{
    Region region;
    region.cylinder = p.string("region") == "cylinder";
    if (region.cylinder) {
        region.center = p.vector("center");
        region.radius = p.real("radius");
        region.zMin = p.real("z_min");
        region.zMax = p.real("z_max");
        if (!(region.radius > 0.0)) throw ParamError("radius", "a cylinder region needs radius > 0");
        if (!(region.zMax > region.zMin)) throw ParamError("z_max", "z_max must be greater than z_min");
    } else {
        region.lo = p.vector("min");
        region.hi = p.vector("max");
        if (!(region.hi.x > region.lo.x && region.hi.y > region.lo.y && region.hi.z > region.lo.z))
            throw ParamError("max", "each coordinate of max must be greater than that of min");
    }
    return region;
}

std::unique_ptr<Plugin> makeRandomInsertion(const Params& p, const BuildContext& ctx)
{
    const Region region = randomRegion(p);
    const SizeSpec sizes = sizeSpec(p);
    const double d = largestDiameter(sizes);
    if (region.cylinder && d > 2.0 * region.radius)
        throw ParamError("radius", "the region's diameter " + std::to_string(2.0 * region.radius) +
                                       " m is smaller than the largest sphere's, " + std::to_string(d) + " m");
    if (!region.cylinder &&
        d > std::min({region.hi.x - region.lo.x, region.hi.y - region.lo.y, region.hi.z - region.lo.z}))
        throw ParamError("max", "the box is narrower than the largest sphere, " + std::to_string(d) + " m");
    const std::uint16_t m = ctx.material("material", p.string("material"));
    return std::make_unique<RandomInsertion>(region, sizes, std::size_t(p.integer("count")), m,
                                             ctx.materials[m].density, p.vector("velocity"), p.real("velocity_spread"),
                                             p.flag("fixed"), std::uint64_t(p.integer("attempts")), ctx.seed);
}

} // namespace

void registerInsertion(Registry& r)
{
    auto& table = r.plugins[PluginKind::Insertion];
    table.add({"random", "N particles at random positions without overlap, in a box or an upright (z) cylinder",
               randomInsertionParams(), makeRandomInsertion});
    table.add({"particle",
               "one particle with a given position, velocity and spin",
               {vectorParam("position", "m", "centre", std::nullopt),
                realParam("radius", "m", "radius", std::nullopt, 0.0, kInf, true),
                stringParam("material", "material of the particle", std::nullopt),
                vectorParam("velocity", "m/s", "initial velocity", Vec3{}),
                vectorParam("omega", "rad/s", "initial angular velocity", Vec3{}),
                boolParam("fixed", "not moved by the integrator", false)},
               [](const Params& p, const BuildContext& ctx) -> std::unique_ptr<Plugin> {
                   const std::uint16_t m = ctx.material("material", p.string("material"));
                   return std::make_unique<SingleParticle>(
                       ParticleInit{p.vector("position"), p.vector("velocity"), p.vector("omega"), p.real("radius"),
                                    ctx.materials[m].density, m, p.flag("fixed") ? kFlagFixed : kFlagNone});
               }});
    table.add({"file",
               "particles read from a CSV file: a header naming the columns id, x, y, z, radius, vx, vy, vz (any "
               "order; others ignored), a row per particle; gzip-compressed files are read as well",
               {stringParam("path", "the file, relative to the scene file", std::nullopt),
                stringParam("material", "material of the particles", std::nullopt)},
               [](const Params& p, const BuildContext& ctx) -> std::unique_ptr<Plugin> {
                   const auto path = ctx.sceneDir / p.string("path");
                   if (!std::filesystem::is_regular_file(path))
                       throw ParamError("path", "no such file: " + path.string());
                   const std::uint16_t m = ctx.material("material", p.string("material"));
                   return makeFileInsertion(path.string(), m, ctx.materials[m].density);
               }});
}

} // namespace pellet
