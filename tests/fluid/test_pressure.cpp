// The pressure equation against a manufactured solution: in a box of Lx x Ly x Lz with
// eps(z) = 0.6 + 0.3 sin(pi z/Lz) and p = cos(pi x/Lx) cos(pi y/Ly) cos(pi z/(2 Lz)) (zero flux
// on the sides and the inlet, p = 0 at the outlet), the discrete solution of
// div(eps grad p) = f converges to p at second order, with either preconditioner; and on a
// pipe's cut cells the multigrid-preconditioned solve gives the two-level one's solution in
// fewer iterations.
#include "pressure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace pellet;
using namespace pellet::fluid;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double Lx = 0.02, Ly = 0.02, Lz = 0.04;

double epsAt(double z) { return 0.6 + 0.3 * std::sin(pi * z / Lz); }
double exact(const Vec3& x)
{
    return std::cos(pi * x.x / Lx) * std::cos(pi * x.y / Ly) * std::cos(pi * x.z / (2 * Lz));
}

/// div(eps grad p) of the manufactured pair.
double source(const Vec3& x)
{
    const double cx = std::cos(pi * x.x / Lx), cy = std::cos(pi * x.y / Ly), cz = std::cos(pi * x.z / (2 * Lz));
    const double sz = std::sin(pi * x.z / (2 * Lz));
    const double kx = pi / Lx, ky = pi / Ly, kz = pi / (2 * Lz);
    const double e = epsAt(x.z), de = 0.3 * pi / Lz * std::cos(pi * x.z / Lz);
    return -e * (kx * kx + ky * ky + kz * kz) * cx * cy * cz + de * (-kz * cx * cy * sz);
}

double maxError(int cellsAcross, PressureEquation::Preconditioner preconditioner)
{
    Region r;
    r.shape = Region::Shape::Box;
    r.boxMin = {0, 0, 0};
    r.boxMax = {Lx, Ly, Lz};
    r.zMin = 0, r.zMax = Lz;
    const Grid g(r, Lx / cellsAcross);
    std::vector<double> eps(g.size()), b(g.size()), phi;
    for (std::size_t c = 0; c < g.size(); ++c) {
        eps[c] = epsAt(g.center(c).z);
        b[c] = source(g.center(c)) * g.openVolume(c);
    }
    PressureEquation eq(g, preconditioner);
    eq.assemble(eps);
    eq.solve(b, phi, 1e-12);
    double worst = 0.0;
    for (std::size_t c = 0; c < g.size(); ++c) worst = std::max(worst, std::abs(phi[c] - exact(g.center(c))));
    return worst;
}

} // namespace

class PressureEquationWith : public ::testing::TestWithParam<PressureEquation::Preconditioner> {};

TEST_P(PressureEquationWith, ManufacturedSolutionConvergesAtSecondOrder)
{
    const double coarse = maxError(8, GetParam()), fine = maxError(16, GetParam());
    std::cout << "max error " << coarse << " (h = L/8), " << fine << " (h = L/16), order " << std::log2(coarse / fine)
              << "\n";
    EXPECT_LT(fine, 0.01);
    EXPECT_GT(std::log2(coarse / fine), 1.8);
}

INSTANTIATE_TEST_SUITE_P(Preconditioners, PressureEquationWith,
                         ::testing::Values(PressureEquation::Preconditioner::TwoLevel,
                                           PressureEquation::Preconditioner::Multigrid),
                         [](const auto& p) {
                             return p.param == PressureEquation::Preconditioner::TwoLevel ? "TwoLevel" : "Multigrid";
                         });

// A pipe of the reference bed's size on cells of d/3 (cut cells at the wall), with a void
// fraction that jumps between 0.1 and 1 from cell to cell as a CFDEM deposit's does.
TEST(PressureEquation, MultigridSolvesThePipeInFewerIterations)
{
    Region r;
    r.radius = 0.0127, r.zMin = 0.0, r.zMax = 0.2;
    const Grid g(r, 0.002);
    std::vector<double> eps(g.size()), b(g.size());
    for (std::size_t c = 0; c < g.size(); ++c) {
        const auto& ijk = g.ijk(c);
        eps[c] = (ijk[0] + 2 * ijk[1] + 3 * ijk[2]) % 7 == 0 ? 0.1 : 1.0;
        b[c] = std::sin(1e3 * g.center(c).x + 40.0 * g.center(c).z) * g.openVolume(c);
    }
    std::vector<double> phiTwoLevel, phiMultigrid;
    PressureEquation twoLevel(g, PressureEquation::Preconditioner::TwoLevel);
    PressureEquation multigrid(g, PressureEquation::Preconditioner::Multigrid);
    twoLevel.assemble(eps);
    multigrid.assemble(eps);
    const int itTwoLevel = twoLevel.solve(b, phiTwoLevel, 1e-10);
    const int itMultigrid = multigrid.solve(b, phiMultigrid, 1e-10);
    double worst = 0.0, scale = 0.0;
    for (std::size_t c = 0; c < g.size(); ++c) {
        worst = std::max(worst, std::abs(phiTwoLevel[c] - phiMultigrid[c]));
        scale = std::max(scale, std::abs(phiTwoLevel[c]));
    }
    std::cout << g.size() << " cells: " << itTwoLevel << " iterations (two levels), " << itMultigrid
              << " (multigrid), largest difference " << worst / scale << " of the largest phi\n";
    EXPECT_LT(worst, 1e-7 * scale);
    EXPECT_LT(itMultigrid, itTwoLevel / 2);
}
