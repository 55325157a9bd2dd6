#include "pellet/engine/timestep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

namespace pellet {

namespace {

double rayleigh(double radius, const Material& m)
{
    const double g = m.youngsModulus / (2.0 * (1.0 + m.poissonRatio));
    return std::numbers::pi * radius * std::sqrt(m.density / g) / (0.1631 * m.poissonRatio + 0.8766);
}

struct ContactEstimate {
    double duration, overlapRatio;
};

// Elastic impact at normal speed v: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
// t_c = 2.9433 delta_max / v (verification.md 1.1); linear law: t_c = pi sqrt(m*/k).
ContactEstimate impact(const ContactModel& model, const PairCoefficients& c, double rEff, double mEff, double v,
                       double d)
{
    if (model.normal == NormalLaw::Linear) {
        const double tc = std::numbers::pi * std::sqrt(mEff / model.linearStiffness);
        return {tc, v * std::sqrt(mEff / model.linearStiffness) / d};
    }
    const double dmax = std::pow(15.0 * mEff * v * v / (16.0 * c.eStar * std::sqrt(rEff)), 0.4);
    return {2.9433 * dmax / v, dmax / d};
}

} // namespace

TimeScales timeScales(const World& world, double impactSpeed)
{
    TimeScales s;
    s.rayleighTime = std::numeric_limits<double>::infinity();
    s.contactTime = std::numeric_limits<double>::infinity();
    const auto& P = world.particles;
    const auto& M = world.materials;
    // The smallest particle of each material is the critical one for both time scales.
    std::vector<std::size_t> smallest(M.size(), SIZE_MAX);
    for (std::size_t i = 0; i < P.size(); ++i) {
        std::size_t& k = smallest[P.material[i]];
        if (k == SIZE_MAX || P.radius[i] < P.radius[k]) k = i;
    }
    const CoefficientTable coeff(M, world.contactModel);
    auto consider = [&](ContactEstimate e, const std::string& what) {
        if (e.duration < s.contactTime) {
            s.contactTime = e.duration;
            s.criticalPair = what;
        }
        s.maxOverlapRatio = std::max(s.maxOverlapRatio, e.overlapRatio);
    };
    std::set<std::uint16_t> wallMaterials;
    for (const auto& w : world.walls) wallMaterials.insert(w->material());
    for (std::uint16_t a = 0; a < M.size(); ++a) {
        if (smallest[a] == SIZE_MAX) continue;
        const double r = P.radius[smallest[a]], m = P.mass[smallest[a]];
        s.rayleighTime = std::min(s.rayleighTime, rayleigh(r, M[a]));
        for (std::uint16_t b = 0; b < M.size(); ++b) {
            if (smallest[b] == SIZE_MAX) continue;
            const double rb = P.radius[smallest[b]], mb = P.mass[smallest[b]];
            consider(impact(world.contactModel, coeff(a, b), r * rb / (r + rb), m * mb / (m + mb), impactSpeed,
                            2.0 * std::min(r, rb)),
                     M[a].name + " - " + M[b].name);
        }
        for (std::uint16_t w : wallMaterials)
            consider(impact(world.contactModel, coeff(a, w), r, m, impactSpeed, 2.0 * r),
                     M[a].name + " - wall (" + M[w].name + ")");
    }
    return s;
}

double automaticTimeStep(const TimeScales& s, const TimeStepPolicy& p)
{
    return std::min(p.rayleighFraction * s.rayleighTime, s.contactTime / p.stepsPerContact);
}

double stableTimeStepLimit(const TimeScales& s)
{
    return std::min(TimeStepPolicy::kMaxRayleighFraction * s.rayleighTime,
                    s.contactTime / TimeStepPolicy::kMinStepsPerContact);
}

} // namespace pellet
