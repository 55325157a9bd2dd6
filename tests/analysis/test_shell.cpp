// The unwrapped shell and its periodic tessellation against configurations whose answer is
// known: a triangular lattice wrapped on the cylinder, the same turned about the axis and moved
// across the seam, one dislocation, and random points (Poisson-Voronoi statistics).

#include "pellet/analysis/shell.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace pellet::analysis;

namespace {

/// A triangular lattice of `columns` around the circumference and `rows` high; rows from
/// `dislocationRow` on have one column more (an edge dislocation at the seam of the two).
ShellPoints lattice(int columns, int rows, double a, double shift, int dislocationRow = -1)
{
    ShellPoints s;
    s.meanDiameter = a;
    s.period = columns * a;
    s.shellRadius = s.period / (2 * M_PI);
    for (int j = 0; j < rows; ++j) {
        const int n = (dislocationRow >= 0 && j >= dislocationRow) ? columns + 1 : columns;
        const double spacing = s.period / n;
        for (int i = 0; i < n; ++i) {
            double x = std::fmod((i + 0.5 * (j % 2)) * spacing + shift, s.period);
            if (x < 0) x += s.period;
            s.point.push_back({x, j * a * std::sqrt(3.0) / 2});
            s.id.push_back(std::uint32_t(s.id.size()));
        }
    }
    return s;
}

} // namespace

TEST(Shell, TriangularLatticeIsAllSixfoldWithPerfectHexaticOrder)
{
    const ShellTessellation t = tessellate(lattice(24, 16, 5.88e-3, 0.0));
    ASSERT_GT(t.stats.cells, 200u);
    EXPECT_DOUBLE_EQ(t.stats.fraction6, 1.0);
    EXPECT_GT(t.stats.meanPsi6, 0.99);
    EXPECT_DOUBLE_EQ(t.stats.defectDensity, 0.0);
    for (const auto& c : t.cells) {
        if (c.edge) continue;
        for (double angle : c.bondAngles) EXPECT_NEAR(angle, M_PI / 3, 1e-9);
        EXPECT_EQ(c.cell.size(), 6u); // hexagonal Voronoi cells
    }
}

TEST(Shell, AChiralHelixLatticeIsAllSixfoldToo)
{
    // The triangular lattice rolled up along C = n a1 + m a2 (a1 = a (1, 0), a2 = a (1/2, sqrt 3/2)),
    // so that its rows wind around the pipe as helices; C becomes the circumference.
    const double a = 5.88e-3;
    for (auto [n, m] : {std::pair{10, 3}, std::pair{9, 2}, std::pair{8, 8}}) {
        const double cx = a * (n + 0.5 * m), cz = a * (std::sqrt(3.0) / 2 * m);
        const double period = std::hypot(cx, cz), c = cx / period, sn = cz / period;
        ShellPoints s;
        s.meanDiameter = a;
        s.period = period;
        for (int i = -80; i <= 80; ++i)
            for (int j = -80; j <= 80; ++j) {
                const double x = a * (i + 0.5 * j), z = a * std::sqrt(3.0) / 2 * j;
                const double u = c * x + sn * z, w = -sn * x + c * z; // rotate C onto the x axis
                // One period, and a height, cut between lattice points (a cut through a row of
                // points would keep some of them twice or not at all by round-off).
                const double u0 = 0.3137 * a;
                if (u < u0 || u >= period + u0 || w < 0.13 * a || w > 12.13 * a) continue;
                s.point.push_back({u - u0, w});
                s.id.push_back(std::uint32_t(s.id.size()));
            }
        const ShellTessellation t = tessellate(s);
        ASSERT_GT(t.stats.cells, 50u) << n << "," << m;
        EXPECT_DOUBLE_EQ(t.stats.fraction6, 1.0) << n << "," << m;
        EXPECT_GT(t.stats.meanPsi6, 0.99) << n << "," << m;
    }
}

TEST(Shell, StatisticsDoNotDependOnTheTurnOrTheSeam)
{
    const double a = 5.88e-3;
    const ShellStatistics base = tessellate(lattice(24, 16, a, 0.0)).stats;
    for (double shift : {0.37 * a, 11.5 * a, 24 * a - 0.2 * a, -0.01 * a}) {
        const ShellStatistics s = tessellate(lattice(24, 16, a, shift)).stats;
        EXPECT_EQ(s.cells, base.cells) << shift;
        EXPECT_DOUBLE_EQ(s.fraction6, base.fraction6);
        EXPECT_NEAR(s.meanPsi6, base.meanPsi6, 1e-12);
        EXPECT_NEAR(s.meanCoordination, base.meanCoordination, 1e-12);
    }
}

TEST(Shell, OneDislocationGivesExactlyOneFiveSevenPairAtItsPlace)
{
    const double a = 5.88e-3;
    const int row = 8;
    const ShellPoints pts = lattice(30, 16, a, 0.0, row);
    const ShellTessellation t = tessellate(pts);
    std::vector<std::size_t> fives, sevens;
    for (std::size_t i = 0; i < t.cells.size(); ++i) {
        if (t.cells[i].edge) continue;
        if (t.cells[i].neighbors.size() == 5) fives.push_back(i);
        if (t.cells[i].neighbors.size() == 7) sevens.push_back(i);
    }
    ASSERT_EQ(fives.size(), 1u);
    ASSERT_EQ(sevens.size(), 1u);
    const auto& n5 = t.cells[fives[0]].neighbors;
    EXPECT_NE(std::find(n5.begin(), n5.end(), sevens[0]), n5.end()); // a bound pair
    const double zInterface = (row - 0.5) * a * std::sqrt(3.0) / 2;
    for (auto i : {fives[0], sevens[0]}) EXPECT_NEAR(pts.point[i][1], zInterface, 1.5 * a);
    EXPECT_EQ(t.stats.fractionOther, 0.0);
}

TEST(Shell, RandomPointsHavePoissonVoronoiStatistics)
{
    // Poisson-Voronoi cells in the plane: mean number of sides 6, variance 1.781 (Okabe, Boots,
    // Sugihara & Chiu, Spatial Tessellations, 2nd ed. 2000, table 5.5.1), so sigma = 1.335.
    ShellPoints s;
    s.period = 1.0;
    s.meanDiameter = 0.01;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 20000; ++k) {
        s.point.push_back({u(rng), 2.0 * u(rng)});
        s.id.push_back(std::uint32_t(k));
    }
    const ShellStatistics st = tessellate(s).stats;
    ASSERT_GT(st.cells, 19000u);
    // Sampling: sigma / sqrt(20000) = 0.01 on the mean; the edges are excluded.
    EXPECT_NEAR(st.meanCoordination, 6.0, 0.03);
    EXPECT_NEAR(st.coordinationStd, 1.335, 0.03);
}

#include "pellet/analysis/regime.hpp"

namespace {

/// Snapshots of particles on (or moved off) a lattice wrapped on the inside of a pipe wall.
Snapshot onCylinder(const ShellPoints& lat, double rShell, double radius, double jitter, std::uint32_t seed)
{
    Snapshot s;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < lat.point.size(); ++i) {
        const double theta = lat.point[i][0] / rShell;
        s.position.push_back({rShell * std::cos(theta) + jitter * u(rng), rShell * std::sin(theta) + jitter * u(rng),
                              lat.point[i][1] + jitter * u(rng)});
        s.velocity.push_back({});
        s.radius.push_back(radius);
        s.mass.push_back(1e-4);
        s.id.push_back(std::uint32_t(i));
    }
    return s;
}

} // namespace

TEST(Regime, AStaticLatticeOnTheWallIsACrystalShellAndAShakenOneIsFluidized)
{
    const double d = 5.88e-3, R = 0.0127, rShell = R - d / 2;
    const int columns = int(2 * M_PI * rShell / d);
    ShellPoints lat = lattice(columns, 12, 2 * M_PI * rShell / columns, 0.0);
    WallInfo pipe;
    pipe.type = "cylinder";
    pipe.axis = {0, 0, 1};
    pipe.radius = R;
    const Snapshot a = onCylinder(lat, rShell, d / 2, 0.0, 1);
    const Regime still = classify({a, a, a}, pipe, 0.0);
    EXPECT_EQ(still.name, "crystal-like shell") << still.reason;
    EXPECT_DOUBLE_EQ(still.structureIndex, 0.0);
    EXPECT_DOUBLE_EQ(still.hollowness, 1.0);
    // Every particle moves by about d/3 between snapshots: nothing caged, everything mobile.
    const Regime shaken = classify({onCylinder(lat, rShell, d / 2, d / 3, 1), onCylinder(lat, rShell, d / 2, d / 3, 2),
                                    onCylinder(lat, rShell, d / 2, d / 3, 3)},
                                   pipe, 0.0);
    EXPECT_EQ(shaken.name, "fluidized") << shaken.reason;
    EXPECT_GT(shaken.structureIndex, 0.95);
    // Alternating: still, then shaken.
    const Regime metastable =
        classify({a, a, onCylinder(lat, rShell, d / 2, d / 3, 4), onCylinder(lat, rShell, d / 2, d / 3, 5)}, pipe, 0.0);
    EXPECT_EQ(metastable.name, "metastable") << metastable.reason;
}
