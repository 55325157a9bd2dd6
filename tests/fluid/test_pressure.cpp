// The pressure equation against a manufactured solution: in a box of Lx x Ly x Lz with
// eps(z) = 0.6 + 0.3 sin(pi z/Lz) and p = cos(pi x/Lx) cos(pi y/Ly) cos(pi z/(2 Lz)) (zero flux
// on the sides and the inlet, p = 0 at the outlet), the discrete solution of
// div(eps grad p) = f converges to p at second order.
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

double maxError(int cellsAcross)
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
    PressureEquation eq(g);
    eq.assemble(eps);
    eq.solve(b, phi, 1e-12);
    double worst = 0.0;
    for (std::size_t c = 0; c < g.size(); ++c) worst = std::max(worst, std::abs(phi[c] - exact(g.center(c))));
    return worst;
}

} // namespace

TEST(PressureEquation, ManufacturedSolutionConvergesAtSecondOrder)
{
    const double coarse = maxError(8), fine = maxError(16);
    std::cout << "max error " << coarse << " (h = L/8), " << fine << " (h = L/16), order " << std::log2(coarse / fine)
              << "\n";
    EXPECT_LT(fine, 0.01);
    EXPECT_GT(std::log2(coarse / fine), 1.8);
}
