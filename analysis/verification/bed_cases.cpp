// The verification cases of beds and gases (docs/verification.md): the energy of an elastic
// gas and of a settling bed, the packing fraction of a poured bed, Janssen's saturation of the
// bottom load in a silo.
#include "cases.hpp"
#include "checks.hpp"

#include <algorithm>
#include <cstdio>

namespace pellet::verification {

namespace {

/// Hertz elastic energy (8/15) E* sqrt(R*) delta^(5/2) of every touching contact (one material).
double hertzEnergy(const World& w)
{
    const Material& m = w.materials[0];
    const double eStar = m.youngsModulus / (2.0 * (1.0 - m.poissonRatio * m.poissonRatio));
    const auto& P = w.particles;
    const auto& L = w.pairs();
    double u = 0.0;
    for (std::size_t i = 0; i + 1 < L.offset.size(); ++i)
        for (auto p = L.offset[i]; p < L.offset[i + 1]; ++p)
            if (L.overlap[p] > 0.0) {
                const double rj = P.radius[L.partner[p]];
                const double rEff = P.radius[i] * rj / (P.radius[i] + rj);
                u += 8.0 / 15.0 * eStar * std::sqrt(rEff) * std::pow(L.overlap[p], 2.5);
            }
    for (const auto& c : w.wallContacts())
        for (std::size_t s = 0; s < c.size(); ++s)
            if (c.overlap[s] > 0.0)
                u += 8.0 / 15.0 * eStar * std::sqrt(P.radius[c.particle[s]]) * std::pow(c.overlap[s], 2.5);
    return u;
}

/// The largest |E(t) / E0 - 1| (or the largest E(t) / E0 - 1 when signed) over a run.
double energyDrift(World& w, std::size_t steps, bool signedGain)
{
    w.initialize();
    const double e0 = w.kineticEnergy() + hertzEnergy(w);
    double worst = signedGain ? -1.0 : 0.0;
    for (std::size_t k = 0; k < steps; ++k) {
        if (!w.advance()) throw std::runtime_error(*w.failure());
        const double d = (w.kineticEnergy() + hertzEnergy(w)) / e0 - 1.0;
        worst = std::max(worst, signedGain ? d : std::abs(d));
    }
    return worst;
}

struct Bed {
    double solidFraction, top, bottomLoad, weight;
};

/// Settles a poured scene and measures its interior solid fraction and bottom load.
Bed settle(const std::string& scene, double margin, bool box)
{
    Session s = runScene(gSource / "scenarios/cases/verification" / scene, {});
    if (s.outcome.status != RunStatus::Completed) throw std::runtime_error(s.outcome.message);
    const World& w = *s.scene.world;
    const auto& P = w.particles;
    Bed b{};
    for (std::size_t i = 0; i < P.size(); ++i) {
        b.top = std::max(b.top, P.position[i].z + P.radius[i]);
        b.weight += 9.81 * P.mass[i];
    }
    for (std::size_t k = 0; k < w.walls.size(); ++k)
        if (auto* plane = dynamic_cast<const PlaneWall*>(w.walls[k].get()); plane && plane->normal().z > 0.5)
            b.bottomLoad = -w.wallLoads()[k].total().z;
    if (box) { // interior of the 16 mm box, above the rough base (fixed particles)
        double base = 0.0;
        for (std::size_t i = 0; i < P.size(); ++i)
            if (P.flags[i] & kFlagFixed) base = std::max(base, P.position[i].z + P.radius[i]);
        const double d = 2.0 * P.radius[0], lo = margin * d, hi = 0.016 - margin * d;
        const double zLo = base + 2.0 * d, zHi = b.top - 3.0 * d;
        double volume = 0.0;
        for (std::size_t i = 0; i < P.size(); ++i) {
            const Vec3& x = P.position[i];
            if (!(P.flags[i] & kFlagFixed) && x.x > lo && x.x < hi && x.y > lo && x.y < hi && x.z > zLo && x.z < zHi)
                volume += 4.0 / 3.0 * kPi * std::pow(P.radius[i], 3);
        }
        b.solidFraction = volume / ((hi - lo) * (hi - lo) * (zHi - zLo));
    }
    return b;
}

} // namespace

Results energy(bool quick)
{
    Results r;
    const std::size_t steps = quick ? 10000 : 100000;
    double elasticDrift;
    {
        Scene s = load("energy_elastic_gas.toml");
        elasticDrift = energyDrift(*s.world, steps, false);
        r.checks.push_back(abs("elastic frictionless gas, 1000 spheres, " + std::to_string(steps) + " steps",
                               "max |E/E0 - 1|", 0.0, elasticDrift, 1e-4, "energy conservation (issue 3 bound)"));
    }
    {
        Scene s = load("energy_friction_gas.toml");
        const double gain = energyDrift(*s.world, steps / 2, true);
        // Friction only dissipates: no gain beyond the integrator's own error of the elastic gas.
        r.checks.push_back(abs("gas with friction 0.5 and e = 1", "max (KE + U_n)/E0 - 1, gain only", 0.0,
                               std::max(gain, 0.0), std::max(elasticDrift, 1e-12),
                               "no energy gain at grazing impacts"));
    }
    {
        Scene s = load("momentum_cloud.toml");
        World& w = *s.world;
        w.initialize();
        const Vec3 p0 = w.momentum(), l0 = w.angularMomentum();
        double pScale = 0.0, lScale = 0.0;
        for (std::size_t i = 0; i < w.particles.size(); ++i) {
            pScale += w.particles.mass[i] * norm(w.particles.velocity[i]);
            lScale += w.particles.mass[i] * norm(w.particles.position[i]) * norm(w.particles.velocity[i]);
        }
        std::size_t contacts = 0;
        for (int k = 0; k < 3000; ++k) {
            if (!w.advance()) throw std::runtime_error(*w.failure());
            contacts += w.touchingPairs();
        }
        // Round-off: 1e-12 of the scale is about 1e4 ulps, summed over all contacts and steps.
        r.checks.push_back(abs("300 colliding spheres, friction, rolling, no walls", "|P - P0| / sum m|v|", 0.0,
                               norm(w.momentum() - p0) / pScale, 1e-12, "momentum conservation"));
        r.checks.push_back(abs("300 colliding spheres, friction, rolling, no walls", "|L - L0| / sum m|x||v|", 0.0,
                               norm(w.angularMomentum() - l0) / lScale, 1e-12, "angular momentum conservation"));
        r.checks.push_back(atLeast("300 colliding spheres, friction, rolling, no walls",
                                   "contact-steps (it did collide)", 1000.0, double(contacts), "precondition"));
    }
    return r;
}

Results packing(bool quick)
{
    Results r;
    if (quick) return r;
    const std::string source =
        "Silbert et al., Phys. Rev. E 65, 031304 (2002): random packings of monodisperse spheres "
        "poured under gravity";
    const Bed frictionless = settle("packing_frictionless.toml", 3.5, true);
    // About 0.64 (random close packing) without friction: 0.62-0.66 accepted.
    r.checks.push_back(abs("poured bed, 3500 spheres on a rough base, mu = 0", "interior solid fraction", 0.64,
                           frictionless.solidFraction, 0.02, source));
    const Bed friction = settle("packing_friction.toml", 3.5, true);
    // 0.55-0.60 with mu = 0.5.
    r.checks.push_back(abs("poured bed, 3500 spheres on a rough base, mu = 0.5", "interior solid fraction", 0.575,
                           friction.solidFraction, 0.025, source));
    return r;
}

Results janssen(bool quick)
{
    Results r;
    if (quick) return r;
    const double D = 0.010, muWall = 0.5;
    Curve c{"janssen", "fill height H [m]", "bottom load / weight", {}, {}, {}};
    std::vector<double> K, load, weights;
    for (int n : {1000, 2000, 3000}) {
        // Settle (first stage), then lower the bottom (second stage) and average its load over the
        // last 40 % of the lowering, when the bed slides steadily along the whole wall.
        Scene sc = loadPrepared(gSource / "scenarios/cases/verification" / ("janssen_" + std::to_string(n) + ".toml"),
                                {}, PluginSetup::All);
        World& w = *sc.world;
        const std::vector<Stage> settleOnly(sc.stages.begin(), sc.stages.begin() + 1);
        if (runStages(w, settleOnly, false, {}).status != RunStatus::Completed) throw std::runtime_error(*w.failure());
        const Stage& lower = sc.stages.at(1);
        w.walls[std::size_t(lower.movingWall)]->setVelocity(lower.wallVelocity);
        const auto steps = std::uint64_t(lower.duration / w.settings.dt);
        double loadSum = 0.0;
        for (std::uint64_t k = 0; k < steps; ++k) {
            if (!w.advance()) throw std::runtime_error(*w.failure());
            if (10 * k >= 6 * steps) loadSum -= w.wallLoads()[std::size_t(lower.movingWall)].total().z;
        }
        const double bottomLoad = loadSum / double(steps - (6 * steps + 9) / 10);
        double weight = 0.0, H = 0.0;
        for (std::size_t i = 0; i < w.particles.size(); ++i) {
            weight += 9.81 * w.particles.mass[i];
            H = std::max(H, w.particles.position[i].z + w.particles.radius[i] - w.walls[0]->displacement().z);
        }
        const Bed b{0.0, H, bottomLoad, weight};
        const double f = b.bottomLoad / b.weight;
        // Solve (lambda/H)(1 - exp(-H/lambda)) = f for lambda (increasing in lambda) by bisection.
        double lo = 1e-4 * H, hi = 1e4 * H;
        for (int k = 0; k < 200; ++k) {
            const double mid = std::sqrt(lo * hi);
            ((mid / H) * (1.0 - std::exp(-H / mid)) < f ? lo : hi) = mid;
        }
        K.push_back(D / (4.0 * muWall * lo));
        load.push_back(b.bottomLoad);
        weights.push_back(weight);
        c.x.push_back(H);
        c.measured.push_back(f);
    }
    double mean = 0.0;
    for (double k : K) mean += k / double(K.size());
    const double lambda = D / (4.0 * muWall * mean);
    for (double H : c.x) c.expected.push_back((lambda / H) * (1.0 - std::exp(-H / lambda)));
    r.curves.push_back(c);
    // Saturation: the share of the weight added from 1000 to 3000 spheres that the wall carries
    // (a column without wall friction: 0), against Janssen's with the fitted K. The tolerance is
    // what the 20 % allowed on K (below) moves it by. The ratio of the two increments would not
    // do: the one from 2000 to 3000 is about 1 % of the weight, below the loads' run-to-run spread.
    auto wallShare = [&](const std::vector<double>& f) {
        return 1.0 - (weights[2] * f[2] - weights[0] * f[0]) / (weights[2] - weights[0]);
    };
    r.checks.push_back(abs("Janssen, D = 10 d, mu = 0.5",
                           "share of the weight added from 1000 to 3000 spheres carried by the wall",
                           wallShare(c.expected), wallShare(c.measured), 0.05,
                           "saturation of the base load (Janssen 1895, with the fitted K)"));
    for (std::size_t k = 0; k < K.size(); ++k)
        // One K describes all fills: each within 20 % of the mean (the DEM tube is only 10 d wide).
        r.checks.push_back(rel("Janssen, D = 10 d, mu = 0.5, N = " + std::to_string(1000 * (k + 1)), "fitted K", mean,
                               K[k], 0.2, "one Janssen K for every fill height"));
    return r;
}

} // namespace pellet::verification
