#include "pellet/engine/placement.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace pellet {

namespace {

/// The speed an overlap delta releases as the spheres part without damping: the elastic energy
/// (8/15) E* sqrt(R*) delta^(5/2) (Hertz) or k delta^2 / 2 (linear) turned into m* v^2 / 2.
double partingSpeed(const ContactModel& model, const PairCoefficients& c, double rEff, double mEff, double delta)
{
    if (model.normal == NormalLaw::Linear) return delta * std::sqrt(model.linearStiffness / mEff);
    return std::sqrt(16.0 / 15.0 * c.eStar * std::sqrt(rEff) * std::pow(delta, 2.5) / mEff);
}

} // namespace

InitialOverlaps initialOverlaps(const World& w)
{
    InitialOverlaps o;
    const auto& P = w.particles;
    if (P.empty()) return o;
    const CoefficientTable coeff(w.materials, w.contactModel);
    const double h = 2.0 * *std::max_element(P.radius.begin(), P.radius.end());
    auto cell = [h](const Vec3& x, int dx, int dy, int dz) {
        const auto c = [h](double v, int d) { return std::uint64_t(std::int64_t(std::floor(v / h)) + d); };
        return (c(x.x, dx) * 73856093ULL) ^ (c(x.y, dy) * 19349663ULL) ^ (c(x.z, dz) * 83492791ULL);
    };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
    for (std::size_t i = 0; i < P.size(); ++i) {
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells.find(cell(P.position[i], dx, dy, dz));
                    if (it == cells.end()) continue;
                    for (std::size_t j : it->second) {
                        const double delta = P.radius[i] + P.radius[j] - norm(P.position[i] - P.position[j]);
                        const double ratio = delta / (2.0 * std::min(P.radius[i], P.radius[j]));
                        if (ratio <= o.pairRatio) continue;
                        const double rEff = P.radius[i] * P.radius[j] / (P.radius[i] + P.radius[j]);
                        const double mEff = P.mass[i] * P.mass[j] / (P.mass[i] + P.mass[j]);
                        o.pairRatio = ratio, o.pairA = j, o.pairB = i;
                        o.pairSpeed =
                            partingSpeed(w.contactModel, coeff(P.material[i], P.material[j]), rEff, mEff, delta);
                    }
                }
        cells[cell(P.position[i], 0, 0, 0)].push_back(i);
    }
    for (std::size_t k = 0; k < w.walls.size(); ++k)
        for (std::size_t i = 0; i < P.size(); ++i) {
            double delta = 0.0;
            Vec3 normal;
            if (!w.walls[k]->touch(P.position[i], P.radius[i], delta, normal)) continue;
            const double ratio = delta / (2.0 * P.radius[i]);
            if (ratio <= o.wallRatio) continue;
            o.wallRatio = ratio, o.wallParticle = i, o.wall = k;
            o.wallSpeed = partingSpeed(w.contactModel, coeff(P.material[i], w.walls[k]->material()), P.radius[i],
                                       P.mass[i], delta);
        }
    return o;
}

std::string describeOverlaps(const World& w, const InitialOverlaps& o, double threshold)
{
    std::ostringstream s;
    s.precision(3);
    const auto& P = w.particles;
    if (o.pairRatio > threshold)
        s << "particles " << P.id[o.pairA] << " and " << P.id[o.pairB] << " start overlapping by " << 100 * o.pairRatio
          << " % of the smaller diameter (they would part at about " << o.pairSpeed << " m/s)";
    if (o.wallRatio > threshold)
        s << (s.tellp() > 0 ? "; " : "") << "particle " << P.id[o.wallParticle] << " starts overlapping wall " << o.wall
          << " (" << w.walls[o.wall]->describe() << ") by " << 100 * o.wallRatio
          << " % of its diameter (it would leave at about " << o.wallSpeed << " m/s)";
    return s.str();
}

} // namespace pellet
