#include "cases.hpp"
#include "checks.hpp"

#include "session.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace pellet::verification {

namespace {

const std::string kChungOoi = "Chung & Ooi, Granular Matter 13 (2011) 643";

/// The effective properties of the contact between particle 0 and particle 1 (or wall 0).
struct Pair {
    double eStar, rEff, mEff;
};
Pair pairOf(const World& w, bool wall)
{
    const auto& P = w.particles;
    const Material& a = w.materials[P.material[0]];
    const Material& b = w.materials[wall ? w.walls[0]->material() : P.material[1]];
    Pair p;
    p.eStar = 1.0 / ((1 - a.poissonRatio * a.poissonRatio) / a.youngsModulus +
                     (1 - b.poissonRatio * b.poissonRatio) / b.youngsModulus);
    p.rEff = wall ? P.radius[0] : P.radius[0] * P.radius[1] / (P.radius[0] + P.radius[1]);
    p.mEff = wall ? P.mass[0] : P.mass[0] * P.mass[1] / (P.mass[0] + P.mass[1]);
    return p;
}

struct Hertz {
    double overlap, force, duration;
};
/// Elastic Hertz impact at relative normal speed v (Hertz theory, exact).
Hertz hertz(const Pair& p, double v)
{
    const double d = std::pow(15.0 * p.mEff * v * v / (16.0 * p.eStar * std::sqrt(p.rEff)), 0.4);
    return {d, 4.0 / 3.0 * p.eStar * std::sqrt(p.rEff) * std::pow(d, 1.5), 2.9433 * d / v};
}

struct Impact {
    double maxOverlap = 0.0, maxForce = 0.0, duration = 0.0;
    std::vector<Vec3> v, omega; // after, by id
};

/// Steps an initialised-on-demand world until the contacts that formed have opened again.
Impact runImpact(World& w, std::size_t maxSteps)
{
    w.initialize();
    Impact out;
    bool touched = false;
    for (std::size_t k = 0; k < maxSteps; ++k) {
        if (!w.advance()) throw std::runtime_error("verification run failed: " + *w.failure());
        double overlap = 0.0, force = 0.0;
        for (std::size_t p = 0; p < w.pairs().overlap.size(); ++p) {
            overlap = std::max(overlap, w.pairs().overlap[p]);
            force = std::max(force, w.pairs().normalForce[p]);
        }
        for (const auto& c : w.wallContacts())
            for (std::size_t i = 0; i < c.overlap.size(); ++i) {
                overlap = std::max(overlap, c.overlap[i]);
                force = std::max(force, c.normalForce[i]);
            }
        if (overlap > 0.0) {
            touched = true;
            out.duration += w.settings.dt;
            out.maxOverlap = std::max(out.maxOverlap, overlap);
            out.maxForce = std::max(out.maxForce, force);
        } else if (touched) {
            break;
        }
    }
    for (std::uint32_t i : w.particles.indexById()) {
        out.v.push_back(w.particles.velocity[i]);
        out.omega.push_back(w.particles.omega[i]);
    }
    return out;
}

void setInteraction(World& w, double e, double mu)
{
    for (std::uint16_t a = 0; a < w.materials.size(); ++a)
        for (std::uint16_t b = 0; b < w.materials.size(); ++b) {
            Interaction in = w.materials.interaction(a, b);
            in.restitution = e;
            in.friction = mu;
            w.materials.setInteraction(a, b, in);
        }
}

// 0.5 %: the tolerance for the elastic impacts; at 1000 steps per contact the time
// discretisation contributes below 0.1 %.
constexpr double kHertzTol = 5e-3;

Results elasticImpact(const std::string& scene, const std::string& bench, bool wall, double speed, Hertz published)
{
    Scene s = load(scene);
    const Pair pair = pairOf(*s.world, wall);
    const Hertz exact = hertz(pair, speed);
    const Impact got = runImpact(*s.world, 100000);
    Results r;
    r.checks.push_back(rel(bench, "F_max [N] (analytic)", exact.force, got.maxForce, kHertzTol,
                           "Hertz theory (Johnson, Contact Mechanics, 1985)"));
    r.checks.push_back(rel(bench, "delta_max [m] (analytic)", exact.overlap, got.maxOverlap, kHertzTol,
                           "Hertz theory (Johnson, Contact Mechanics, 1985)"));
    r.checks.push_back(rel(bench, "t_c [s] (analytic)", exact.duration, got.duration, kHertzTol,
                           "Hertz theory (Johnson, Contact Mechanics, 1985)"));
    r.checks.push_back(rel(bench, "F_max [N] (published)", published.force, got.maxForce, kHertzTol, kChungOoi));
    r.checks.push_back(
        rel(bench, "delta_max [m] (published)", published.overlap, got.maxOverlap, kHertzTol, kChungOoi));
    r.checks.push_back(rel(bench, "t_c [s] (published)", published.duration, got.duration, kHertzTol, kChungOoi));
    const double vAfter = wall ? got.v[0].x : got.v[0].x - got.v[1].x;
    // Elastic: the rebound speed equals the impact speed (energy is conserved).
    r.checks.push_back(abs(bench, "restitution (e = 1)", 1.0, vAfter / speed, 1e-6, "energy conservation"));
    return r;
}

} // namespace

bool Check::passed() const { return std::isfinite(measured) && error() <= tolerance; }
double Check::error() const
{
    switch (kind) {
    case Relative:
        return std::abs(measured / expected - 1.0);
    case Absolute:
        return std::abs(measured - expected);
    case AtLeast:
        return std::max(0.0, expected - measured);
    }
    return kNaN;
}

void Results::add(const Results& r)
{
    checks.insert(checks.end(), r.checks.begin(), r.checks.end());
    curves.insert(curves.end(), r.curves.begin(), r.curves.end());
}

void setSourceDir(const std::filesystem::path& dir) { gSource = dir; }

Results chungOoi1()
{
    Results r = elasticImpact("chung_ooi_1_glass.toml", "Chung & Ooi 1, glass spheres", false, 20.0,
                              {274.1e-6, 10.70e3, 40.3e-6});
    r.add(elasticImpact("chung_ooi_1_limestone.toml", "Chung & Ooi 1, limestone spheres", false, 20.0,
                        {368.3e-6, 7.11e3, 54.2e-6}));
    return r;
}

Results chungOoi2()
{
    Results r = elasticImpact("chung_ooi_2_aluminium.toml", "Chung & Ooi 2, Al sphere on rigid wall", true, 0.2,
                              {49.7e-6, 11.37e3, 0.732e-3});
    r.add(elasticImpact("chung_ooi_2_magnesium.toml", "Chung & Ooi 2, Mg sphere on rigid wall", true, 0.2,
                        {52.1e-6, 7.23e3, 0.767e-3}));
    return r;
}

Results chungOoi3()
{
    // Viscoelastic damping reproduces e to 1e-7 in the continuous ODE and the non-attractive
    // (Thornton 2013) one to 1e-3 for e <= 0.9 (Thornton, Cummins & Cleary 2013): 1e-3 is the bound.
    Results r;
    for (auto damping : {NormalDamping::Viscoelastic, NormalDamping::NonAttractive}) {
        const std::string name = damping == NormalDamping::Viscoelastic ? "viscoelastic" : "non-attractive";
        Curve c{"chung_ooi_3_" + name, "requested e", "measured e (3.9 m/s)", {}, {}, {}};
        for (double e : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}) {
            for (double v : {0.01, 3.9, 10.0}) {
                Scene s = load("chung_ooi_3.toml");
                World& w = *s.world;
                w.contactModel.damping = damping;
                setInteraction(w, e, 0.0);
                setVelocity(w, 0, {-v, 0, 0}, {});
                // 2000 steps per contact at this speed.
                w.settings.dt = hertz(pairOf(w, true), v).duration / 2000.0;
                const Impact got = runImpact(w, 400000);
                const double measured = got.v[0].x / v;
                if (v == 3.9) {
                    c.x.push_back(e);
                    c.measured.push_back(measured);
                    c.expected.push_back(e);
                }
                // The polynomial of the non-attractive law is poor between 0.9 and 1 (0.98 -> 0.972);
                // at e = 1 it has no damping and is exact.
                if (damping == NormalDamping::NonAttractive && e > 0.9 && e < 1.0) continue;
                r.checks.push_back(abs("Chung & Ooi 3, " + name + ", v = " + std::to_string(v).substr(0, 4) + " m/s",
                                       "restitution for e = " + std::to_string(e).substr(0, 3), e, measured, 1e-3,
                                       "requested value; the Tsuji et al. (1992) damping is exact for it"));
            }
        }
        r.curves.push_back(c);
    }
    return r;
}

Results chungOoi4()
{
    const double V = 3.9, mu = 0.092, e = 0.98, R = 2.5e-3;
    Results r;
    Curve et{"chung_ooi_4_tangential_restitution", "incidence angle [deg]", "e_t = V_t'/V_t", {}, {}, {}};
    Curve spin{"chung_ooi_4_spin", "incidence angle [deg]", "omega' [rad/s]", {}, {}, {}};
    for (int i = 1; i <= 17; ++i) {
        const double deg = 5.0 * i, th = deg * kPi / 180.0;
        Scene s = load("chung_ooi_4.toml");
        setVelocity(*s.world, 0, {V * std::sin(th), 0, -V * std::cos(th)}, {});
        const Impact got = runImpact(*s.world, 400000);
        const double etMeasured = got.v[0].x / (V * std::sin(th));
        const bool sliding = std::tan(th) > 3.5 * mu * (1 + e);
        const double etTheory = 1.0 - mu * (1 + e) / std::tan(th);
        const double spinTheory = 2.5 * mu * (1 + e) * V * std::cos(th) / R;
        et.x.push_back(deg);
        et.measured.push_back(etMeasured);
        et.expected.push_back(sliding ? etTheory : kNaN);
        spin.x.push_back(deg);
        spin.measured.push_back(got.omega[0].y);
        spin.expected.push_back(sliding ? spinTheory : kNaN);
        if (!sliding || deg < 40) continue; // 35 deg is on the edge of the branch (32.5 deg)
        // 1 %: the bound for the gross-sliding branch (rigid-body theory).
        r.checks.push_back(rel("Chung & Ooi 4, " + std::to_string(int(deg)) + " deg", "e_t", etTheory, etMeasured, 0.01,
                               "rigid-body sliding (Chung & Ooi 2011; Thornton et al. 2011)"));
        r.checks.push_back(rel("Chung & Ooi 4, " + std::to_string(int(deg)) + " deg", "omega' [rad/s]", spinTheory,
                               got.omega[0].y, 0.01, "rigid-body sliding (Chung & Ooi 2011; Thornton et al. 2011)"));
    }
    r.curves.push_back(et);
    r.curves.push_back(spin);
    return r;
}

Results chungOoi5()
{
    const double Vn = 5.0, mu = 0.3, R = 10e-6;
    Results r;
    Curve recoil{"chung_ooi_5_recoil", "psi = V_t/(mu V_n)", "V_s'/(mu V_n')", {}, {}, {}};
    Curve spin{"chung_ooi_5_spin", "psi = V_t/(mu V_n)", "R omega'/(mu V_n)", {}, {}, {}};
    for (double psi : {0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 14.0}) {
        Scene s = load("chung_ooi_5.toml");
        setVelocity(*s.world, 0, {psi * mu * Vn, 0, -Vn}, {});
        const Impact got = runImpact(*s.world, 400000);
        const double vnAfter = got.v[0].z;
        const double slip = got.v[0].x - R * got.omega[0].y; // contact point, below the centre
        const double measuredRecoil = slip / (mu * vnAfter), measuredSpin = R * got.omega[0].y / (mu * Vn);
        const bool sliding = psi > 7.0;
        recoil.x.push_back(psi);
        recoil.measured.push_back(measuredRecoil);
        recoil.expected.push_back(sliding ? psi - 7.0 : kNaN);
        spin.x.push_back(psi);
        spin.measured.push_back(measuredSpin);
        spin.expected.push_back(sliding ? 5.0 : kNaN);
        if (!sliding) continue;
        const std::string b = "Chung & Ooi 5, psi = " + std::to_string(int(psi));
        r.checks.push_back(rel(b, "V_s'/(mu V_n')", psi - 7.0, measuredRecoil, 0.01,
                               "rigid-body sliding (Chung & Ooi 2011; Thornton et al. 2011)"));
        r.checks.push_back(rel(b, "R omega'/(mu V_n)", 5.0, measuredSpin, 0.01,
                               "rigid-body sliding (Chung & Ooi 2011; Thornton et al. 2011)"));
    }
    r.curves.push_back(recoil);
    r.curves.push_back(spin);
    return r;
}

namespace {
/// Tests 6 and 8: a spinning sphere (id 0) lands on a plane or a heavy sphere at 0.2 m/s.
Results spinningImpact(const std::string& scene, const std::string& bench, const std::string& curveName)
{
    const double Vn = 0.2, mu = 0.4, e = 0.5, R = 0.10;
    Results r;
    Curve c{curveName, "x = 3.5 mu (1+e) V_n / V_s", "beta_t = -V_s'/V_s", {}, {}, {}};
    for (double x : {0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 1.2, 1.5, 2.0, 3.0, 5.0, 10.0}) {
        const double vs = 3.5 * mu * (1 + e) * Vn / x; // slip speed of the contact point before
        Scene s = load(scene);
        setVelocity(*s.world, 0, {0, 0, -Vn}, {0, vs / R, 0});
        const Impact got = runImpact(*s.world, 400000);
        const double slipBefore = -vs, slipAfter = got.v[0].x - R * got.omega[0].y;
        const double beta = -slipAfter / slipBefore;
        c.x.push_back(x);
        c.measured.push_back(beta);
        c.expected.push_back(x < 1.0 ? x - 1.0 : kNaN);
        if (x >= 0.75) continue; // near x = 1 the sliding branch meets the compliant one
        r.checks.push_back(rel(bench + ", x = " + std::to_string(x).substr(0, 3), "beta_t", x - 1.0, beta, 0.01,
                               "rigid-body sliding (Chung & Ooi 2011; Thornton et al. 2011)"));
    }
    r.curves.push_back(c);
    return r;
}
} // namespace

Results chungOoi6() { return spinningImpact("chung_ooi_6.toml", "Chung & Ooi 6", "chung_ooi_6_beta"); }
Results chungOoi8() { return spinningImpact("chung_ooi_8.toml", "Chung & Ooi 8", "chung_ooi_8_beta"); }

Results chungOoi7()
{
    Results r;
    for (double w0 : {0.5, 5.0, 10.0, 23.0}) {
        Scene s = load("chung_ooi_7.toml");
        setVelocity(*s.world, 0, {-0.2, 0, 0}, {0, 0, w0});
        setVelocity(*s.world, 1, {0.2, 0, 0}, {0, 0, -w0});
        const Impact got = runImpact(*s.world, 400000);
        const std::string b = "Chung & Ooi 7, omega = " + std::to_string(w0).substr(0, 4) + " rad/s";
        // No slip at the contact: spins unchanged and no tangential velocity, to round-off.
        r.checks.push_back(
            rel(b, "omega'", w0, got.omega[0].z, 1e-9, "equal contact-point velocities (Chung & Ooi 2011, test 7)"));
        r.checks.push_back(abs(b, "V_t' [m/s]", 0.0, got.v[0].y, 1e-12, "equal contact-point velocities"));
        r.checks.push_back(abs(b, "normal restitution", 0.5, (got.v[0].x - got.v[1].x) / 0.4, 1e-3, "requested e"));
    }
    return r;
}

Results slidingToRolling()
{
    const double v0 = 1.0, mu = 0.1, g = 9.81;
    const double tRoll = 2 * v0 / (7 * mu * g);
    Results r;
    // Two time steps and two tangential stiffnesses (k_t/k_n = 2(1-nu)/(2-nu) through nu).
    for (auto [dt, nu] : {std::pair{1e-5, 0.3}, std::pair{4e-6, 0.3}, std::pair{1e-5, 0.45}}) {
        Scene s = load("sliding_rolling.toml");
        World& w = *s.world;
        if (nu != 0.3) {
            MaterialTable m;
            m.add({"glass", w.materials[0].youngsModulus, nu, w.materials[0].density});
            m.setInteraction(0, 0, w.materials.interaction(0, 0));
            w.materials = m;
        }
        w.settings.dt = dt;
        w.initialize();
        const double R = w.particles.radius[0];
        double rolledAt = -1.0;
        while (w.time < 1.5 * tRoll) {
            if (!w.advance()) throw std::runtime_error(*w.failure());
            const double slip = w.particles.velocity[0].x - R * w.particles.omega[0].y;
            if (rolledAt < 0 && slip < 1e-3 * v0) rolledAt = w.time;
        }
        const std::string b = "sliding to rolling, dt = " + std::to_string(dt).substr(0, 7) +
                              " s, nu = " + std::to_string(nu).substr(0, 4);
        r.checks.push_back(rel(b, "v_final / v0", 5.0 / 7.0, w.particles.velocity[0].x / v0, 0.01,
                               "rigid-body theory: a sphere sliding on a plane"));
        r.checks.push_back(
            rel(b, "t_roll [s]", tRoll, rolledAt, 0.01, "rigid-body theory: a sphere sliding on a plane"));
    }
    return r;
}

Results rollingResistance()
{
    Results r;
    {
        Scene s = load("rolling_constant_torque.toml");
        World& w = *s.world;
        w.initialize();
        const double v0 = w.particles.velocity[0].x, muR = w.materials.interaction(0, 0).rollingFriction, g = 9.81;
        const double distance = v0 * v0 / (2 * (5.0 / 7.0) * muR * g);
        const double x0 = w.particles.position[0].x;
        const double tStop = v0 / ((5.0 / 7.0) * muR * g);
        while (w.time < 1.3 * tStop)
            if (!w.advance()) throw std::runtime_error(*w.failure());
        r.checks.push_back(rel("constant-torque rolling resistance", "stop distance [m]", distance,
                               w.particles.position[0].x - x0, 0.01, "rigid body: s = v0^2 / (2 (5/7) mu_r g)"));
        r.checks.push_back(abs("constant-torque rolling resistance", "speed at rest [m/s]", 0.0,
                               w.particles.velocity[0].x, 1e-5, "at rest after t_stop, no creep or chatter"));
    }
    for (std::string which : {"hold", "roll"}) {
        Scene s = load("rolling_incline_" + which + ".toml");
        World& w = *s.world;
        w.initialize();
        const double x0 = w.particles.position[0].x, R = w.particles.radius[0];
        while (w.time < 0.5)
            if (!w.advance()) throw std::runtime_error(*w.failure());
        const double moved = w.particles.position[0].x - x0;
        if (which == "hold") // the spring's elastic give only: well below a radius
            r.checks.push_back(abs("spring-dashpot rolling, incline below its angle", "displacement / R after 0.5 s",
                                   0.0, moved / R, 0.01, "static: tan(theta) < mu_r"));
        else // rolls on at nearly (5/7) g (sin - mu_r cos) t^2 / 2: several radii in 0.5 s
            r.checks.push_back(atLeast("spring-dashpot rolling, incline above its angle",
                                       "displacement / R after 0.5 s", 1.0, moved / R, "rolls: tan(theta) > mu_r"));
    }
    return r;
}

Results all(bool quick)
{
    Results r = chungOoi1();
    for (auto f : {chungOoi2, chungOoi3, chungOoi4, chungOoi5, chungOoi6, chungOoi7, chungOoi8, slidingToRolling,
                   rollingResistance})
        r.add(f());
    r.add(energy(quick));
    r.add(packing(quick));
    r.add(janssen(quick));
    return r;
}

} // namespace pellet::verification
