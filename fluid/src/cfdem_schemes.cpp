#include "cfdem_schemes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pellet::fluid {

void cfdemBigParticleCells(const Grid& g, const Vec3& x, double r, double porosity, std::vector<std::int32_t>& cells)
{
    cells.clear();
    const std::int32_t centre = g.cellAt(x);
    if (centre < 0) return;
    const double reach = r * std::cbrt(porosity), reach2 = reach * reach;
    cells.push_back(centre);
    // Breadth first: cells[k] for k < next are done, the rest wait for their neighbours.
    for (std::size_t next = 0; next < cells.size(); ++next)
        for (std::int32_t n : g.neighbors(std::size_t(cells[next]))) {
            if (n < 0 || std::find(cells.begin(), cells.end(), n) != cells.end()) continue;
            const Vec3 d = g.center(std::size_t(n)) - x;
            if (dot(d, d) <= reach2) cells.push_back(n);
        }
}

const std::array<Vec3, 29>& cfdemDividedMarkers()
{
    static const std::array<Vec3, 29> markers = [] {
        std::array<Vec3, 29> m{};
        const double a = std::cbrt(1.0 / 29.0), b = std::cbrt(15.0 / 29.0);
        const auto centroid = [](double lo, double hi) { // of a shell's volume, in radius
            return 0.75 * (std::pow(hi, 4) - std::pow(lo, 4)) / (std::pow(hi, 3) - std::pow(lo, 3));
        };
        const double radii[2] = {centroid(a, b), centroid(b, 1.0)};
        constexpr double pi = std::numbers::pi;
        std::size_t k = 1; // m[0]: the centre
        for (double r : radii) {
            for (double zeta = 0.25 * pi; zeta < 2.0 * pi; zeta += 0.5 * pi)
                for (double theta = 0.25 * pi; theta < pi; theta += 0.5 * pi)
                    m[k++] =
                        r * Vec3{std::sin(theta) * std::cos(zeta), std::sin(theta) * std::sin(zeta), std::cos(theta)};
            for (double s : {-1.0, 1.0})
                m[k++] = {s * r, 0.0, 0.0}, m[k++] = {0.0, s * r, 0.0}, m[k++] = {0.0, 0.0, s * r};
        }
        return m;
    }();
    return markers;
}

void cfdemDividedCells(const Grid& g, const Vec3& x, double r, double porosity, std::vector<std::int32_t>& cells)
{
    cells.clear();
    const std::int32_t centre = g.cellAt(x);
    if (centre < 0) return;
    const double R = r * std::cbrt(porosity);
    for (const Vec3& u : cfdemDividedMarkers()) {
        const Vec3 point = x + R * u;
        const std::int32_t c = g.region().contains(point) ? g.cellAt(point) : -1;
        cells.push_back(c >= 0 ? c : centre);
    }
}

} // namespace pellet::fluid
