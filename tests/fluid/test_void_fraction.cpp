// Grid and void fraction: exact areas and volumes, the open volume of the pipe, and every
// scheme's conservation of the particles' volume (a deposit must conserve the particles' volume).
#include "cfdem_schemes.hpp"
#include "coupling.hpp"
#include "filter_modes.hpp"
#include "geometry.hpp"
#include "pellet/engine/world.hpp"
#include "pellet/fluid/grid.hpp"
#include "void_fraction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

using namespace pellet;
using namespace pellet::fluid;

namespace {
constexpr double pi = std::numbers::pi;
double sphereVolume(double r) { return 4.0 / 3.0 * pi * r * r * r; }

Region pipe(double radius = 0.0127, double bottom = 0.0, double top = 0.06)
{
    Region r;
    r.shape = Region::Shape::Cylinder;
    r.radius = radius;
    r.zMin = bottom, r.zMax = top;
    return r;
}
} // namespace

TEST(Geometry, DiscRectangleAreaIsExact)
{
    const double rho = 0.7;
    EXPECT_NEAR(discRectangleArea(rho, -1, 1, -1, 1), pi * rho * rho, 1e-14);
    EXPECT_NEAR(discRectangleArea(rho, 0, 1, 0, 1), pi * rho * rho / 4, 1e-14);
    EXPECT_NEAR(discRectangleArea(rho, -1, 1, 0.3, 1),
                rho * rho * std::acos(0.3 / rho) - 0.3 * std::sqrt(rho * rho - 0.09),
                1e-14);                                                          // circular segment above y = 0.3
    EXPECT_NEAR(discRectangleArea(rho, -0.2, 0.1, -0.3, 0.2), 0.3 * 0.5, 1e-15); // inside
    // A partition of the plane into cells sums to the disc, wherever the disc sits.
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int trial = 0; trial < 20; ++trial) {
        const double cx = u(rng), cy = u(rng), h = 0.23;
        double sum = 0.0;
        for (int i = -6; i < 6; ++i)
            for (int j = -6; j < 6; ++j)
                sum += discRectangleArea(rho, i * h - cx, (i + 1) * h - cx, j * h - cy, (j + 1) * h - cy);
        EXPECT_NEAR(sum, pi * rho * rho, 1e-13);
    }
}

TEST(Geometry, SphereBoxVolumeIsExactToQuadratureAccuracy)
{
    const double r = 1.0;
    // A spherical cap above z = 0.4: pi a^2 (3r - a)/3 with a = 0.6.
    const double a = 0.6;
    EXPECT_NEAR(sphereBoxVolume({0, 0, 0}, r, {-2, -2, 0.4}, {2, 2, 2}), pi * a * a * (3 * r - a) / 3, 1e-12);
    EXPECT_NEAR(sphereBoxVolume({0, 0, 0}, r, {0, 0, 0}, {2, 2, 2}), sphereVolume(r) / 8, 1e-12);
    // Cells of a grid, the sphere anywhere: the cells' volumes add up to the sphere's.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (const double h : {0.5, 0.8, 1.3}) {
        for (int trial = 0; trial < 10; ++trial) {
            const Vec3 c{u(rng) * h, u(rng) * h, u(rng) * h};
            double sum = 0.0;
            for (int i = -4; i < 5; ++i)
                for (int j = -4; j < 5; ++j)
                    for (int k = -4; k < 5; ++k)
                        sum += sphereBoxVolume(c, r, {i * h, j * h, k * h}, {(i + 1) * h, (j + 1) * h, (k + 1) * h});
            EXPECT_NEAR(sum, sphereVolume(r), 3e-5 * sphereVolume(r)) << "h = " << h; // quadrature accuracy
        }
    }
}

TEST(Grid, OpenVolumeOfThePipeIsExactAndTheTreeAgrees)
{
    const Region region = pipe(0.0127, 0.0, 0.0601); // not a whole number of 2.5 mm layers
    const Grid g(region, 2.5e-3);
    double volume = 0.0;
    for (std::size_t c = 0; c < g.size(); ++c) volume += g.openVolume(c);
    EXPECT_NEAR(volume, pi * 0.0127 * 0.0127 * 0.0601, 1e-13 * volume);
    EXPECT_NEAR(g.cellSize() * g.layers(), 0.0601, 1e-15);
    EXPECT_LE(g.cellSize(), 2.5e-3);
    for (int i = -8; i < 8; ++i)
        for (int j = -8; j < 8; ++j)
            for (int k = -1; k < g.layers() + 1; ++k) ASSERT_EQ(g.find(i, j, k), g.findInTree(i, j, k));
    for (std::size_t c = 0; c < g.size(); ++c)
        for (int f = 0; f < 6; ++f) {
            const auto n = g.neighbors(c)[std::size_t(f)];
            if (n >= 0) {
                EXPECT_EQ(g.neighbors(std::size_t(n))[std::size_t(f ^ 1)], std::int32_t(c));
            }
        }
}

namespace {

struct Bed {
    std::vector<Vec3> position;
    std::vector<double> radius;
    double volume = 0.0;
};

/// Spheres anywhere in the pipe, some pressed 0.1 mm into the wall or the bottom.
Bed randomBed(int n, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Bed b;
    for (int k = 0; k < n; ++k) {
        const double r = 2.94e-3;
        const double rho = (k % 4 == 0) ? 0.0127 - r + 1e-4 : (0.0127 - r) * std::sqrt(u(rng));
        const double phi = 2 * pi * u(rng);
        const double z = (k % 7 == 0) ? r - 1e-4 : r + u(rng) * 0.04;
        b.position.push_back({rho * std::cos(phi), rho * std::sin(phi), z});
        b.radius.push_back(r);
        b.volume += sphereVolume(r);
    }
    return b;
}

} // namespace

TEST(VoidFraction, EverySchemeConservesTheParticlesVolume)
{
    const Grid g(pipe(), 2.94e-3);
    const Bed bed = randomBed(60, 3);
    for (const auto& name : voidSchemeNames()) {
        VoidSettings s;
        s.scheme = parseVoidScheme(name);
        s.filterLength = 5.88e-3;
        s.minVoidFraction = 0.0;
        VoidFraction vf(g, s);
        vf.map(bed.position, bed.radius);
        double solid = 0.0, fromEps = 0.0;
        for (std::size_t c = 0; c < g.size(); ++c) {
            solid += vf.solidVolume()[c];
            fromEps += (1.0 - vf.voidFraction()[c]) * g.openVolume(c);
        }
        EXPECT_NEAR(solid, bed.volume, 1e-13 * bed.volume) << name;
        // The centre scheme overfills cells smaller than the spheres (eps < 0 is clipped, and
        // counted); the filtered one does not, and eps carries all the volume. (This bed's
        // spheres overlap one another, so the point deposits' relief of packed cells, tested
        // below on a bed that could exist, cannot always find room.)
        if (s.scheme == VoidScheme::Diffusion) {
            EXPECT_EQ(vf.clippedCells(), 0u);
            EXPECT_NEAR(fromEps, bed.volume, 1e-12 * bed.volume) << name;
        } else if (s.scheme == VoidScheme::Centre) {
            EXPECT_GT(vf.clippedCells(), 0u) << name;
        }
    }
}

TEST(VoidFraction, PointDepositsPackNoCellBeyondRandomClosePackingAndNothingBeyondTheWall)
{
    // Spheres touching the wall, their enlarged spheres (big_particle, 1.71 r) reaching far
    // beyond it: the cubes of the cells cut by the wall, some open to 1 % of a cube, extend
    // past the wall, and points there once piled volume into them (the fluid then blew up).
    const Grid g(pipe(), 2.94e-3);
    Bed bed;
    for (int k = 0; k < 40; ++k) {
        const double r = 2.94e-3, phi = 2 * pi * k / 10, z = r + 0.006 * (k / 10);
        bed.position.push_back({(0.0127 - r) * std::cos(phi), (0.0127 - r) * std::sin(phi), z});
        bed.radius.push_back(r);
        bed.volume += sphereVolume(r);
    }
    for (auto [scheme, factor] : {std::pair{VoidScheme::BigParticle, 1.71}, std::pair{VoidScheme::Divided, 1.0}}) {
        VoidSettings s;
        s.scheme = scheme;
        s.bigParticleFactor = factor;
        s.minVoidFraction = 0.1;
        VoidFraction vf(g, s);
        vf.map(bed.position, bed.radius);
        double solid = 0.0, densest = 0.0;
        for (std::size_t c = 0; c < g.size(); ++c) {
            solid += vf.solidVolume()[c];
            densest = std::max(densest, vf.solidVolume()[c] / g.openVolume(c));
        }
        EXPECT_NEAR(solid, bed.volume, 1e-12 * bed.volume);
        EXPECT_LE(densest, 0.64 + 1e-3) << factor; // the relief's passes end within 0.1 %
        EXPECT_EQ(vf.clippedCells(), 0u) << factor;
        // Every particle's weights still sum to 1.
        const Deposit& d = vf.deposit();
        for (std::size_t p = 0; p + 1 < d.start.size(); ++p) {
            double w = 0.0;
            for (std::uint32_t k = d.start[p]; k < d.start[p + 1]; ++k) w += d.weight[k];
            EXPECT_NEAR(w, 1.0, 1e-12);
        }
    }
}

TEST(VoidFraction, OneParticleIntegratesToItsVolumeAnywhereAlsoAcrossTheWall)
{
    const Grid g(pipe(), 2.5e-3);
    VoidSettings s;
    s.filterLength = 5.88e-3;
    VoidFraction vf(g, s);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 30; ++trial) {
        const double r = 2.94e-3;
        // Up to 0.3 mm into the wall (a contact overlap).
        const double rho = 0.0127 - r + 3e-4 * u(rng), phi = 2 * pi * u(rng);
        const std::vector<Vec3> x{{rho * std::cos(phi), rho * std::sin(phi), 0.01 + 0.03 * u(rng)}};
        const std::vector<double> radius{r};
        vf.map(x, radius);
        double solid = 0.0;
        for (double v : vf.solidVolume()) solid += v;
        EXPECT_NEAR(solid, sphereVolume(r), 1e-13 * sphereVolume(r));
    }
}

// A map updates only the cells of its window and of the last one: a particle that moved far
// away leaves no solid and a void fraction of exactly 1 behind.
TEST(VoidFraction, AParticleThatMovedAwayLeavesNothingBehind)
{
    const Grid g(pipe(0.0127, 0.0, 0.3), 2.94e-3);
    VoidSettings s;
    s.filterLength = 5.88e-3; // a window of 4 b = 2.4 cm on each side of the deposit
    VoidFraction vf(g, s);
    const std::vector<double> radius{2.94e-3};
    vf.map(std::vector<Vec3>{{0.0, 0.0, 0.03}}, radius);
    const std::vector<double> first = vf.solidVolume();
    vf.map(std::vector<Vec3>{{0.0, 0.0, 0.25}}, radius);
    double solid = 0.0, left = 0.0;
    for (std::size_t c = 0; c < g.size(); ++c) {
        solid += vf.solidVolume()[c];
        if (first[c] > 0.0) {
            left += vf.solidVolume()[c];
            EXPECT_EQ(vf.voidFraction()[c], 1.0) << "cell " << c;
        }
    }
    EXPECT_NEAR(solid, sphereVolume(2.94e-3), 1e-13 * sphereVolume(2.94e-3));
    EXPECT_EQ(left, 0.0);
}

TEST(VoidFraction, AParticleCrossingCellsGivesASmoothVoidFraction)
{
    // eps of a fixed cell while a sphere moves along x in steps of h/20: the filtered scheme
    // changes by a small fraction of its range per step; the centre scheme jumps at faces.
    const Grid g(pipe(), 2.94e-3);
    auto maxStepOverRange = [&](VoidScheme scheme) {
        VoidSettings s;
        s.scheme = scheme;
        s.filterLength = 5.88e-3;
        s.minVoidFraction = 0.0;
        VoidFraction vf(g, s);
        const auto q = g.cellOf({0.0, 0.0, 0.02});
        const auto cell = std::size_t(g.find(q[0], q[1], q[2]));
        std::vector<double> eps;
        for (int k = 0; k <= 80; ++k) {
            const std::vector<Vec3> x{{-0.006 + 0.012 * k / 80.0, 0.0, 0.02}};
            vf.map(x, std::vector<double>{2.94e-3});
            eps.push_back(vf.voidFraction()[cell]);
        }
        double step = 0.0;
        for (std::size_t k = 1; k < eps.size(); ++k) step = std::max(step, std::abs(eps[k] - eps[k - 1]));
        const auto [lo, hi] = std::minmax_element(eps.begin(), eps.end());
        return step / (*hi - *lo);
    };
    EXPECT_LT(maxStepOverRange(VoidScheme::Diffusion), 0.05);
    EXPECT_GT(maxStepOverRange(VoidScheme::Centre), 0.9); // the test can tell a jump
}

TEST(VoidFraction, SpreadMomentumSumsToTheParticlesToRoundOff)
{
    const Grid g(pipe(), 2.94e-3);
    const Bed bed = randomBed(80, 9);
    std::vector<Vec3> force;
    Vec3 total;
    for (std::size_t k = 0; k < bed.position.size(); ++k) {
        force.push_back({1e-3 * std::sin(double(k)), -2e-3 * std::cos(double(k)), 1e-3 + 1e-4 * double(k)});
        total += force.back();
    }
    for (const auto& name : voidSchemeNames()) {
        VoidSettings s;
        s.scheme = parseVoidScheme(name);
        s.filterLength = 5.88e-3;
        VoidFraction vf(g, s);
        vf.map(bed.position, bed.radius);
        std::vector<Vec3> cells;
        vf.spread(force, cells);
        Vec3 sum;
        for (const auto& c : cells) sum += c;
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(sum[d], total[d], 1e-14) << name << " component " << d;
    }
}

// The layered models' 1D filter (docs/fluid.md, "Layered models") must give what the 3D filter
// gives: the layer totals of the spread force, and the adjoint of a layer-uniform field (which
// the 3D filter keeps uniform over each layer), to the 3D solver's tolerance.
TEST(VoidFraction, TheOneDimensionalFilterMatchesTheLayerSumsOfTheThreeDimensionalOne)
{
    const Grid g(pipe(0.0127, 0.0, 0.12), 2.94e-3);
    const Bed bed = randomBed(80, 11);
    std::vector<Vec3> force;
    for (std::size_t k = 0; k < bed.position.size(); ++k)
        force.push_back({1e-3 * std::sin(double(k)), -2e-3 * std::cos(double(k)), 1e-3 + 1e-4 * double(k)});
    VoidSettings s;
    s.filterLength = 5.88e-3;
    s.filterTolerance = 1e-10;
    VoidFraction vf(g, s);
    vf.map(bed.position, bed.radius);

    std::vector<Vec3> cells, layers;
    vf.spread(force, cells);
    vf.spreadLayers(force, layers);
    ASSERT_EQ(layers.size(), std::size_t(g.layers()));
    std::vector<Vec3> sums(layers.size());
    for (std::size_t c = 0; c < cells.size(); ++c) sums[std::size_t(g.layer(c))] += cells[c];
    double largest = 0.0, worst = 0.0;
    for (std::size_t l = 0; l < sums.size(); ++l)
        for (int d = 0; d < 3; ++d) {
            largest = std::max(largest, std::abs(sums[l][d]));
            worst = std::max(worst, std::abs(sums[l][d] - layers[l][d]));
        }
    EXPECT_GT(largest, 1e-3);
    EXPECT_LT(worst / largest, 1e-8);

    // A field varying along z only, e.g. a pressure gradient.
    std::vector<Vec3> perLayer(std::size_t(g.layers())), field(g.size());
    for (std::size_t l = 0; l < perLayer.size(); ++l)
        perLayer[l] = {0.1 * double(l), std::cos(0.3 * double(l)), l > 20 ? 1e4 : -9810.0};
    for (std::size_t c = 0; c < field.size(); ++c) field[c] = perLayer[std::size_t(g.layer(c))];
    vf.adjoint(field);
    vf.adjointLayers(perLayer);
    worst = 0.0;
    for (std::size_t c = 0; c < field.size(); ++c)
        for (int d = 0; d < 3; ++d)
            worst = std::max(worst, std::abs(field[c][d] - perLayer[std::size_t(g.layer(c))][d]));
    EXPECT_LT(worst, 1e-8 * 1e4);
    EXPECT_GT(std::abs(perLayer[20].z - perLayer[21].z), 1e3); // the filter did act, not too much
    EXPECT_LT(std::abs(perLayer[20].z - perLayer[21].z), 19810.0 * 0.9);
}

// The direct filter (the section's modes, docs/fluid.md "Filter") solves the same equations as
// the conjugate gradients, exactly: both must agree to the iterative solve's tolerance, on a
// pipe (zero-flux ends of the window) and on a periodic box (a ring of layers), for the volume
// and for a vector amount.
TEST(VoidFraction, TheDirectFilterMatchesTheIterativeOne)
{
    Region box;
    box.shape = Region::Shape::Box;
    box.boxMin = {-0.01125, -0.01125, 0.0}, box.boxMax = {0.01125, 0.01125, 0.0}; // 8 cells across
    box.zMin = 0.0, box.zMax = 0.045;
    box.periodic = {true, true, true};
    const Bed bed = randomBed(40, 5); // inside the pipe's radius, so inside the box's too
    for (const Region& region : {pipe(0.0127, 0.0, 0.12), box}) {
        const Grid g(region, 2.94e-3);
        VoidSettings s;
        s.filterLength = 5.88e-3;
        s.filterTolerance = 1e-12;
        s.minVoidFraction = 0.0;
        VoidFraction direct(g, s);
        s.directSectionLimit = 0;
        VoidFraction iterative(g, s);
        ASSERT_TRUE(direct.filtersDirectly());
        ASSERT_FALSE(iterative.filtersDirectly());
        direct.map(bed.position, bed.radius);
        iterative.map(bed.position, bed.radius);
        std::vector<Vec3> force(bed.position.size()), fDirect, fIterative;
        for (std::size_t k = 0; k < force.size(); ++k) force[k] = {std::sin(double(k)), 1.0, std::cos(double(k))};
        direct.spread(force, fDirect);
        iterative.spread(force, fIterative);
        double largest = 0.0, worst = 0.0, solid = 0.0;
        for (std::size_t c = 0; c < g.size(); ++c) {
            largest = std::max(largest, direct.solidVolume()[c]);
            worst = std::max(worst, std::abs(direct.solidVolume()[c] - iterative.solidVolume()[c]));
            solid += direct.solidVolume()[c];
            for (int d = 0; d < 3; ++d) worst = std::max(worst, 1e-9 * std::abs(fDirect[c][d] - fIterative[c][d]));
        }
        EXPECT_NEAR(solid, bed.volume, 1e-15 * bed.volume * 1e3);
        EXPECT_GT(largest, 0.1 * g.cellVolume()); // a deposit, filtered but not flattened
        EXPECT_LT(worst, 1e-9 * largest) << (region.shape == Region::Shape::Box ? "periodic box" : "pipe");
    }
}

TEST(VoidFraction, TheSectionModesInvertTheSectionMatrixWithOrWithoutItsMirrors)
{
    // With M = V Phi Lambda Phi^T V, the modes give M^-1 a = Phi Lambda^-1 Phi^T a: a check of
    // the eigenvectors, their normalisation and the transforms on a pipe's section (symmetric:
    // four classes) and on the same section with one volume moved (one class of single cells).
    const Grid g(pipe(0.0127, 0.0, 0.01), 1.96e-3);
    const std::size_t P = g.cellsPerLayer();
    const double kappa = 0.5 * g.cellSize() * g.cellSize();
    std::vector<std::array<std::uint32_t, 4>> lateral(P);
    std::vector<std::array<double, 4>> weight(P);
    std::vector<double> diagonal(P), volume(P);
    std::vector<std::array<int, 2>> ij(P);
    for (std::size_t c = 0; c < P; ++c) {
        volume[c] = g.openVolume(c), diagonal[c] = volume[c], ij[c] = {g.ijk(c)[0], g.ijk(c)[1]};
        for (std::size_t f = 0; f < 4; ++f) {
            const auto nb = g.neighbors(c)[f];
            lateral[c][f] = nb >= 0 ? std::uint32_t(nb) : std::uint32_t(c);
            weight[c][f] = nb >= 0 ? kappa * g.faceFraction(c, int(f)) * g.cellSize() : 0.0;
            diagonal[c] += weight[c][f];
        }
    }
    for (const bool symmetric : {true, false}) {
        if (!symmetric) volume[3] *= 1.001, diagonal[3] += 0.001 * volume[3] / 1.001;
        SectionModes modes = sectionModes(diagonal, lateral, weight, volume, ij);
        EXPECT_EQ(modes.classes(), symmetric ? 4u : 1u);
        const std::size_t layers = 3;
        std::vector<double> a(layers * P), alpha(layers * P), c(layers * P);
        for (std::size_t k = 0; k < a.size(); ++k) a[k] = std::sin(0.37 * double(k)) + 0.5;
        modes.toModes(a, alpha, layers);
        for (std::size_t k = 0; k < alpha.size(); ++k) alpha[k] /= modes.lambda[k % P];
        modes.fromModes(alpha, c, layers);
        double worst = 0.0;
        for (std::size_t l = 0; l < layers; ++l)
            for (std::size_t i = 0; i < P; ++i) {
                const double* cl = c.data() + l * P;
                double Mc = diagonal[i] * cl[i];
                for (std::size_t f = 0; f < 4; ++f) Mc -= weight[i][f] * cl[lateral[i][f]];
                worst = std::max(worst, std::abs(Mc - a[l * P + i]));
            }
        EXPECT_LT(worst, 1e-11) << (symmetric ? "mirrored" : "one class"); // a is of order 1
    }
}

namespace {

Region box(double half, double height)
{
    Region r;
    r.shape = Region::Shape::Box;
    r.boxMin = {-half, -half, 0.0}, r.boxMax = {half, half, 0.0};
    r.zMin = 0.0, r.zMax = height;
    return r;
}

} // namespace

TEST(VoidFraction, CfdemBigParticleCoversTheCellsByTheirCentresWithEqualShares)
{
    // Cells of 1 mm; a particle at a cell's centre covers the cells whose centres lie within
    // r porosity^(1/3): reach 1.2 h takes the 6 face neighbours (at h), not the 12 edge ones
    // (at 1.41 h): 7 cells; reach 1.5 h takes those too, not the 8 corners (at 1.73 h): 19.
    // At a cell corner, reach 0.9 h takes the 8 cells around it (centres at 0.87 h).
    const double h = 1e-3;
    const Grid g(box(0.01, 0.02), h);
    const Vec3 centre{0.5 * h, 0.5 * h, 0.0105};
    struct Case {
        Vec3 x;
        double r, porosity;
        std::size_t cells;
    };
    for (const Case& c : {Case{centre, 1.2 * h, 1.0, 7}, Case{centre, 1.2 * h, std::pow(1.5 / 1.2, 3), 19},
                          Case{{0.0, 0.0, 0.010}, 0.9 * h, 1.0, 8}, Case{centre, 0.3 * h, 1.0, 1}}) {
        VoidSettings s;
        s.scheme = VoidScheme::CfdemBigParticle;
        s.cfdemPorosity = c.porosity;
        s.minVoidFraction = 0.0;
        VoidFraction vf(g, s);
        vf.map(std::vector<Vec3>{c.x}, std::vector<double>{c.r});
        const Deposit& d = vf.deposit();
        ASSERT_EQ(d.cell.size(), c.cells) << c.r << " " << c.porosity;
        for (double w : d.weight) EXPECT_DOUBLE_EQ(w, 1.0 / double(c.cells));
        // The centre cell is always covered, and first.
        const auto q = g.cellOf(c.x);
        EXPECT_EQ(d.cell.front(), g.find(q[0], q[1], q[2]));
    }
}

TEST(VoidFraction, CfdemBigParticleClipsAfterAllDepositsAndCountsTheDroppedVolume)
{
    // r = 1.2 h at a cell's centre: V_p = 7.238 h^3 over 7 cells, 1.034 h^3 each, more than a
    // cell holds; clipped at eps = 0.1, each drops 0.134 h^3: 0.938 h^3 in all, V_p - 7 (0.9 h^3).
    const double h = 1e-3, r = 1.2 * h;
    const Grid g(box(0.01, 0.02), h);
    VoidSettings s;
    s.scheme = VoidScheme::CfdemBigParticle;
    s.minVoidFraction = 0.1;
    VoidFraction vf(g, s);
    vf.map(std::vector<Vec3>{{0.5 * h, 0.5 * h, 0.0105}}, std::vector<double>{r});
    EXPECT_EQ(vf.clippedCells(), 7u);
    EXPECT_NEAR(vf.droppedVolume(), sphereVolume(r) - 7 * 0.9 * h * h * h, 1e-12 * sphereVolume(r));
    double seen = 0.0;
    for (std::size_t c = 0; c < g.size(); ++c) seen += (1.0 - vf.voidFraction()[c]) * g.openVolume(c);
    EXPECT_NEAR(seen + vf.droppedVolume(), sphereVolume(r), 1e-12 * sphereVolume(r)); // what the fluid sees + dropped
    // r = 0.55 h covers the centre cell alone (its neighbours' centres are h away) and fills
    // 0.697 of it: nothing dropped.
    vf.map(std::vector<Vec3>{{0.5 * h, 0.5 * h, 0.0105}}, std::vector<double>{0.55 * h});
    EXPECT_EQ(vf.clippedCells(), 0u);
    EXPECT_EQ(vf.droppedVolume(), 0.0);
}

TEST(VoidFraction, CfdemDividedPutsAMarkersShareWhereItsCodeDoes)
{
    // The markers: the centre, then radii 0.627 6 and 0.908 5 (CFDEM's), 14 on each.
    const auto& m = cfdemDividedMarkers();
    EXPECT_EQ(norm(m[0]), 0.0);
    EXPECT_NEAR(norm(m[1]), 0.6276, 1e-4);
    EXPECT_NEAR(norm(m[28]), 0.9085, 1e-4);
    // Cells of 10 mm (a box 20 mm wide: 2 x 2 cells across), a sphere of r = 1 mm whose centre is
    // 0.8 r from the face x = 0 between two cells: of its markers only the outer one on +x
    // (0.9085 r) crosses it (the diagonal ones reach 0.5 x 0.9085 r in x): 1/29 in the
    // neighbour, 28/29 in the centre's cell.
    const double h = 0.01, r = 1e-3;
    const Grid g(box(0.01, 0.02), h);
    VoidSettings s;
    s.scheme = VoidScheme::CfdemDivided;
    s.minVoidFraction = 0.0;
    VoidFraction vf(g, s);
    const Vec3 x{-0.8 * r, -0.5 * h, 0.5 * h};
    auto share = [&](const Vec3& at) {
        const auto q = g.cellOf(at);
        const std::size_t c = std::size_t(g.find(q[0], q[1], q[2]));
        return (1.0 - vf.voidFraction()[c]) * g.openVolume(c) / sphereVolume(r);
    };
    vf.map(std::vector<Vec3>{x}, std::vector<double>{r});
    EXPECT_NEAR(share(x), 28.0 / 29.0, 1e-12);
    EXPECT_NEAR(share(x + Vec3{h, 0.0, 0.0}), 1.0 / 29.0, 1e-12);
    // At the box's side x = -0.01 instead, the outer -x marker is beyond the region: its 29th
    // goes to the centre's cell, not to the other markers, and with the +y face 0.8 r away the
    // outer +y marker sits in the neighbour: 28/29 and 1/29 (pellet's divided would share the
    // lost marker out over the other 28: 1/28 to the neighbour).
    const Vec3 corner{-h + 0.8 * r, -0.8 * r, 0.5 * h};
    vf.map(std::vector<Vec3>{corner}, std::vector<double>{r});
    EXPECT_NEAR(share(corner), 28.0 / 29.0, 1e-12);
    EXPECT_NEAR(share(corner + Vec3{0.0, h, 0.0}), 1.0 / 29.0, 1e-12);
    // Porosity 2.5 puts the markers on 2.5^(1/3) r = 1.357 r: from 0.8 r the +x face is crossed
    // by both +x markers (at 0.852 r and 1.233 r); the diagonal outer ones reach 0.617 r: 2/29.
    VoidSettings wide = s;
    wide.cfdemPorosity = 2.5;
    VoidFraction vw(g, wide);
    vw.map(std::vector<Vec3>{x}, std::vector<double>{r});
    const auto q = g.cellOf(x + Vec3{h, 0.0, 0.0});
    const std::size_t c = std::size_t(g.find(q[0], q[1], q[2]));
    EXPECT_NEAR((1.0 - vw.voidFraction()[c]) * g.openVolume(c) / sphereVolume(r), 2.0 / 29.0, 1e-12);
    // Clipping: cells of 1 mm, r = 1.2 mm at a cell's centre, alphaMin 0.1: the markers' cells
    // counted from the markers (checked above); a cell's share beyond 0.9 of its volume is dropped.
    const double hc = 1e-3, rc = 1.2e-3;
    const Grid fine(box(0.01, 0.02), hc);
    VoidSettings clip = s;
    clip.minVoidFraction = 0.1;
    VoidFraction vc(fine, clip);
    const Vec3 xc{0.5 * hc, 0.5 * hc, 0.0105};
    vc.map(std::vector<Vec3>{xc}, std::vector<double>{rc});
    std::map<std::int32_t, int> markers; // cell -> markers in it, by hand from the definition
    for (const Vec3& u : m) {
        const auto p = fine.cellOf(xc + rc * u);
        ++markers[fine.find(p[0], p[1], p[2])];
    }
    double dropped = 0.0;
    std::size_t clipped = 0;
    for (const auto& [cell, k] : markers) {
        const double solid = k * sphereVolume(rc) / 29.0, room = 0.9 * fine.openVolume(std::size_t(cell));
        if (solid > room) dropped += solid - room, ++clipped;
    }
    EXPECT_GT(clipped, 0u);
    EXPECT_EQ(vc.clippedCells(), clipped);
    EXPECT_NEAR(vc.droppedVolume(), dropped, 1e-12 * sphereVolume(rc));
}

// A fluid cylinder that does not fill the pipe it lies in (its diameter given as the radius, or
// off the axis) is named in a warning; one that fills it is silent.
TEST(FluidRegion, ARegionThatMissesThePipeIsWarnedAbout)
{
    World w;
    w.walls.push_back(std::make_unique<CylinderWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 0.0127, 0));
    auto warning = [&](double cx, double radius) {
        Region r;
        r.centerX = cx, r.radius = radius, r.zMin = 0.0, r.zMax = 0.45;
        std::ostringstream captured;
        auto* old = std::cerr.rdbuf(captured.rdbuf());
        warnIfRegionMissesThePipe(r, w);
        std::cerr.rdbuf(old);
        return captured.str();
    };
    EXPECT_EQ(warning(0.0, 0.0127), "");
    EXPECT_NE(warning(0.0, 0.0254).find("its radius 2 of the wall's"), std::string::npos) << warning(0.0, 0.0254);
    EXPECT_NE(warning(0.5, 0.0127).find("its axis is 0.5 m off the wall's"), std::string::npos) << warning(0.5, 0.0127);
    EXPECT_NE(warning(0.0, 0.006).find("does not fill"), std::string::npos);
}
