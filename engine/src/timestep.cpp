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
// t_c = 2.9433 delta_max / v (Hertz theory; Johnson, Contact Mechanics, 1985); linear law: t_c = pi sqrt(m*/k).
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
    // The smallest and the largest particle of each material bound every pair's figures: the
    // shortest contact is between the smallest, the deepest overlap (relative to the smaller
    // diameter) a large sphere's on a small one.
    std::vector<std::size_t> smallest(M.size(), SIZE_MAX), largest(M.size(), SIZE_MAX), count(M.size(), 0);
    for (std::size_t i = 0; i < P.size(); ++i) {
        const auto m = P.material[i];
        ++count[m];
        if (smallest[m] == SIZE_MAX || P.radius[i] < P.radius[smallest[m]]) smallest[m] = i;
        if (largest[m] == SIZE_MAX || P.radius[i] > P.radius[largest[m]]) largest[m] = i;
    }
    const CoefficientTable coeff(M, world.contactModel);
    auto consider = [&](PairScale pair) {
        if (pair.contactTime < s.contactTime) s.contactTime = pair.contactTime, s.criticalPair = pair.what;
        s.maxOverlapRatio = std::max(s.maxOverlapRatio, pair.overlapRatio);
        s.pairs.push_back(std::move(pair));
    };
    auto worst = [&](PairScale& pair, ContactEstimate e) {
        pair.contactTime = std::min(pair.contactTime, e.duration);
        pair.overlapRatio = std::max(pair.overlapRatio, e.overlapRatio);
    };
    std::set<std::uint16_t> wallMaterials;
    for (const auto& w : world.walls) wallMaterials.insert(w->material());
    for (std::uint16_t a = 0; a < M.size(); ++a) {
        if (!count[a]) continue;
        s.rayleighTime = std::min(s.rayleighTime, rayleigh(P.radius[smallest[a]], M[a]));
        const std::size_t sizesA[] = {smallest[a], largest[a]};
        for (std::uint16_t b = a; b < M.size(); ++b) {
            if (!count[b] || (a == b && count[a] < 2)) continue;
            PairScale pair{M[a].name + " - " + M[b].name, std::numeric_limits<double>::infinity(), 0.0};
            for (std::size_t i : sizesA)
                for (std::size_t j : {smallest[b], largest[b]}) {
                    const double ri = P.radius[i], rj = P.radius[j], mi = P.mass[i], mj = P.mass[j];
                    worst(pair, impact(world.contactModel, coeff(a, b), ri * rj / (ri + rj), mi * mj / (mi + mj),
                                       impactSpeed, 2.0 * std::min(ri, rj)));
                }
            consider(std::move(pair));
        }
        for (std::uint16_t w : wallMaterials) {
            PairScale pair{M[a].name + " - wall (" + M[w].name + ")", std::numeric_limits<double>::infinity(), 0.0};
            for (std::size_t i : sizesA)
                worst(pair,
                      impact(world.contactModel, coeff(a, w), P.radius[i], P.mass[i], impactSpeed, 2.0 * P.radius[i]));
            consider(std::move(pair));
        }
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
