#include "pellet/analysis/regime.hpp"

#include "pellet/analysis/bed.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace pellet::analysis {

namespace {

// Thresholds of the classifier (docs/analysis.md): a particle "moved" if it went farther than
// 0.1 d between two snapshots; a bed is static below 5 % moving, clearly mobile above 30 %.
constexpr double kMoved = 0.1, kStatic = 0.05, kMobile = 0.3;

} // namespace

Regime classify(const std::vector<Snapshot>& window, const WallInfo& cylinder, double bottom, const RegimeInputs& in)
{
    if (window.size() < 2) throw AnalysisError("regime: needs at least two snapshots in the window");
    if (cylinder.type != "cylinder") throw AnalysisError("regime: needs the pipe wall (a cylinder)");
    const Snapshot& last = window.back();
    double d = 0.0;
    for (double r : last.radius) d += 2.0 * r / double(last.radius.size());
    const double tolerance = in.shellTolerance > 0.0 ? in.shellTolerance : 0.25 * d;
    const double rShell = cylinder.radius - 0.5 * d;
    auto radial = [&](const Vec3& x) { return std::hypot(x.x - cylinder.axisPoint.x, x.y - cylinder.axisPoint.y); };

    std::unordered_map<std::uint32_t, bool> caged; // id -> still caged
    for (std::size_t i = 0; i < window.front().id.size(); ++i)
        caged[window.front().id[i]] = std::abs(radial(window.front().position[i]) - rShell) <= tolerance;
    Regime r;
    std::vector<double> mobility;
    for (std::size_t k = 1; k < window.size(); ++k) {
        std::unordered_map<std::uint32_t, Vec3> before;
        for (std::size_t i = 0; i < window[k - 1].id.size(); ++i)
            before[window[k - 1].id[i]] = window[k - 1].position[i];
        std::size_t moved = 0;
        for (std::size_t i = 0; i < window[k].id.size(); ++i) {
            const auto id = window[k].id[i];
            const auto it = before.find(id);
            const bool hasMoved = it == before.end() || norm(window[k].position[i] - it->second) > kMoved * d;
            moved += hasMoved;
            auto c = caged.find(id);
            if (c != caged.end() && (hasMoved || std::abs(radial(window[k].position[i]) - rShell) > tolerance))
                c->second = false;
        }
        mobility.push_back(double(moved) / double(std::max<std::size_t>(window[k].id.size(), 1)));
    }
    std::size_t cagedCount = 0;
    for (const auto& [id, c] : caged) cagedCount += c;
    r.cagedFraction = double(cagedCount) / double(std::max<std::size_t>(last.id.size(), 1));
    r.structureIndex = 1.0 - r.cagedFraction;
    const MeanStd m = meanStd(mobility);
    r.mobility = m.mean;
    r.mobilityMin = *std::min_element(mobility.begin(), mobility.end());
    r.mobilityMax = *std::max_element(mobility.begin(), mobility.end());
    std::size_t core = 0;
    for (const auto& x : last.position) core += radial(x) < rShell - d;
    r.hollowness = 1.0 - double(core) / double(std::max<std::size_t>(last.position.size(), 1));
    const BedHeightDefinition top{BedHeightDefinition::TopFraction, 0.05};
    r.heightRise = bedHeight(last, top, bottom) - bedHeight(window.front(), top, bottom);

    std::ostringstream why;
    why.precision(3);
    if (r.heightRise > 2.0 * d && r.mobility > kMobile) {
        r.name = "entrained";
        why << "the bed top rose by " << r.heightRise / d << " d over the window";
    } else if (r.mobilityMin < kStatic && r.mobilityMax > kMobile) {
        r.name = "metastable";
        why << "the moving fraction alternated between " << r.mobilityMin << " and " << r.mobilityMax;
    } else if (r.mobility < kStatic && r.structureIndex < 0.2 && r.hollowness > 0.9) {
        r.name = "crystal-like shell";
        why << "static (" << r.mobility << " moving), " << r.cagedFraction << " of the particles caged on the wall, "
            << "hollow core (" << r.hollowness << ")";
    } else if (r.mobility < kStatic) {
        r.name = "fixed bed";
        why << "static (" << r.mobility << " moving) with an occupied core (hollowness " << r.hollowness << ")";
    } else {
        r.name = "fluidized";
        why << r.mobility << " of the particles move between snapshots";
    }
    r.reason = why.str();
    return r;
}

} // namespace pellet::analysis
