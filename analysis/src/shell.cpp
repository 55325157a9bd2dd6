#include "pellet/analysis/shell.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace pellet::analysis {

namespace {
constexpr double kPi = std::numbers::pi;

double wrap(double d, double period)
{
    if (!(period > 0.0)) return d;
    return d - period * std::round(d / period);
}
} // namespace

ShellPoints unwrapShell(const Snapshot& s, const WallInfo& cylinder, double tolerance)
{
    if (cylinder.type != "cylinder") throw AnalysisError("shell: the wall is not a cylinder");
    if (std::abs(cylinder.axis.z) < 0.999) throw AnalysisError("shell: only vertical pipes are unwrapped");
    ShellPoints out;
    if (s.radius.empty()) return out;
    for (double r : s.radius) out.meanDiameter += 2.0 * r / double(s.radius.size());
    out.shellRadius = cylinder.radius - 0.5 * out.meanDiameter;
    out.period = 2.0 * kPi * out.shellRadius;
    for (std::size_t i = 0; i < s.position.size(); ++i) {
        const double dx = s.position[i].x - cylinder.axisPoint.x, dy = s.position[i].y - cylinder.axisPoint.y;
        if (std::abs(std::hypot(dx, dy) - out.shellRadius) > tolerance) continue;
        double theta = std::atan2(dy, dx);
        if (theta < 0.0) theta += 2.0 * kPi;
        out.point.push_back({out.shellRadius * theta, s.position[i].z});
        out.id.push_back(s.id[i]);
    }
    return out;
}

ShellTessellation tessellate(const ShellPoints& shell)
{
    ShellTessellation t;
    const std::size_t n = shell.point.size();
    if (n < 4) return t;
    double zMin = shell.point[0][1], zMax = zMin;
    for (const auto& p : shell.point) zMin = std::min(zMin, p[1]), zMax = std::max(zMax, p[1]);
    const double d = shell.meanDiameter > 0.0 ? shell.meanDiameter : 1.0;
    std::vector<std::array<double, 2>> pts(n);
    for (std::size_t i = 0; i < n; ++i) {
        double x = std::fmod(shell.point[i][0], shell.period);
        if (x < 0.0) x += shell.period;
        pts[i] = {x, shell.point[i][1]};
    }
    const auto neighbors = periodicDelaunay(pts, shell.period);
    t.cells.resize(n);
    std::vector<double> coordination;
    double psiSum = 0.0;
    std::size_t other = 0, five = 0, six = 0, seven = 0;
    for (std::size_t i = 0; i < n; ++i) {
        ShellCell& c = t.cells[i];
        c.neighbors = neighbors[i];
        c.edge = shell.point[i][1] < zMin + d || shell.point[i][1] > zMax - d;
        // Bonds by the minimum image; sorted by direction.
        std::vector<std::pair<double, std::array<double, 2>>> bonds;
        for (auto j : c.neighbors) {
            const std::array<double, 2> b{wrap(pts[j][0] - pts[i][0], shell.period), pts[j][1] - pts[i][1]};
            bonds.push_back({std::atan2(b[1], b[0]), b});
        }
        std::sort(bonds.begin(), bonds.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        std::complex<double> psi = 0.0;
        for (std::size_t k = 0; k < bonds.size(); ++k) {
            const auto& [phi, b] = bonds[k];
            const auto& [phiNext, bNext] = bonds[(k + 1) % bonds.size()];
            double gap = phiNext - phi;
            if (gap <= 0.0) gap += 2.0 * kPi;
            c.bondAngles.push_back(gap);
            psi += std::polar(1.0, 6.0 * phi);
            // Voronoi vertex: circumcentre of the point (origin) and two consecutive neighbours.
            const double det = 2.0 * (b[0] * bNext[1] - b[1] * bNext[0]);
            if (std::abs(det) > 0.0) {
                const double b2 = b[0] * b[0] + b[1] * b[1], n2 = bNext[0] * bNext[0] + bNext[1] * bNext[1];
                c.cell.push_back({(bNext[1] * b2 - b[1] * n2) / det, (b[0] * n2 - bNext[0] * b2) / det});
            }
        }
        c.psi6 = bonds.empty() ? 0.0 : std::abs(psi) / double(bonds.size());
        if (c.edge) continue;
        const std::size_t z = c.neighbors.size();
        coordination.push_back(double(z));
        psiSum += c.psi6;
        if (z == 5)
            ++five;
        else if (z == 6)
            ++six;
        else if (z == 7)
            ++seven;
        else
            ++other;
    }
    ShellStatistics& st = t.stats;
    st.cells = coordination.size();
    if (st.cells == 0) return t;
    const double m = double(st.cells);
    st.fraction5 = double(five) / m, st.fraction6 = double(six) / m, st.fraction7 = double(seven) / m;
    st.fractionOther = double(other) / m;
    for (double z : coordination) st.meanCoordination += z / m;
    for (double z : coordination) st.coordinationStd += (z - st.meanCoordination) * (z - st.meanCoordination) / m;
    st.coordinationStd = std::sqrt(st.coordinationStd);
    st.meanPsi6 = psiSum / m;
    const double area = shell.period * std::max(zMax - zMin - 2.0 * d, d);
    st.defectDensity = double(m - double(six)) / area;
    return t;
}

} // namespace pellet::analysis
