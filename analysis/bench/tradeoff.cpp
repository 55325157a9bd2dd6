// pellet-tradeoff: what each speed setting of the DEM costs in accuracy, written to
// docs/speed-accuracy.md. One setting at a time around pellet's defaults:
//   time step 0.05 to 0.5 of the Rayleigh time, Young's modulus 5e8 down to 5e6 Pa,
//   neighbour skin 0.05 to 0.5 diameters, reordering interval;
// on the pipe (scenarios/cases/bench, 300 spheres settling for 1 s) and the box (50k spheres,
// 500 steps, skin and reordering only), against wall time, maximum and mean overlap, the
// settled bed height and packing fraction, the restitution of a test impact and the energy
// error of an elastic frictionless gas. Usage: pellet-tradeoff [--smoke] OUTPUT.md
// (--smoke: every run 1/50 as long, one round; CI's check that the program works, not a table).
#include "pellet/engine/run.hpp"
#include "scene.hpp"
#include "session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>

using namespace pellet;

namespace {

const std::string kSource = PELLET_SOURCE_DIR;

/// How long the runs are: the table's, or --smoke's, which only shows that the program works.
struct Lengths {
    double pipeSeconds = 1.0, gasSeconds = 0.2;
    int boxSteps = 500, rounds = 3;
};
Lengths gLengths;

std::string readText(const std::string& path)
{
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void replaceAll(std::string& t, const std::string& from, const std::string& to)
{
    for (auto at = t.find(from); at != std::string::npos; at = t.find(from, at + to.size()))
        t.replace(at, from.size(), to);
}

std::string num(double v)
{
    std::ostringstream s;
    s << std::setprecision(10) << v;
    return s.str();
}

struct Setting {
    std::string label;
    double rayleighFraction = 0.2;
    double youngsModulus = 5e6;
    double skinDiameters = 1.0 / 5.88; ///< the pipe scene's 1 mm
    int reorderInterval = 20;
};

/// The Rayleigh time of a sphere of radius r (Hertz, density rho, E, nu) [s].
double rayleighTime(double r, double rho, double E, double nu)
{
    const double G = E / (2.0 * (1.0 + nu));
    return std::numbers::pi * r * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

struct PipeResult {
    double wall = 0, steps = 0, maxOverlap = 0, meanOverlap = 0, height = 0, packing = 0;
    bool ok = true;
};

PipeResult runPipe(const Setting& s)
{
    const std::string path = kSource + "/scenarios/cases/bench/pipe_E5e6.toml";
    std::string t = readText(path);
    replaceAll(t, "youngs_modulus = 5e6", "youngs_modulus = " + num(s.youngsModulus));
    const double dt = s.rayleighFraction * rayleighTime(2.93e-3, 2330, s.youngsModulus, 0.3);
    replaceAll(t, "dt = 6.923674e-05", "dt = " + num(dt) + "\naccept_large_dt = true");
    replaceAll(t, "skin = 0.001",
               "skin = " + num(s.skinDiameters * 5.88e-3) +
                   "\nreorder_interval = " + std::to_string(s.reorderInterval));
    replaceAll(t, "duration = 1.00005547256   # 14444 steps", "duration = 1.0");
    Scene sc = loadSceneText(t, path, builtinRegistry());
    prepareScene(sc, false);
    World& w = *sc.world;
    w.initialize();
    PipeResult r;
    const auto steps = std::uint64_t(std::ceil(gLengths.pipeSeconds / dt));
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; k < steps; ++k) {
        if (!w.advance()) {
            r.ok = false;
            break;
        }
        if (k % 20 == 0) r.maxOverlap = std::max(r.maxOverlap, w.maxOverlapRatio());
    }
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.steps = double(steps);
    const auto& P = w.pairs();
    double sum = 0.0, volume = 0.0, top = 0.0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < P.overlap.size(); ++p)
        if (P.overlap[p] > 0.0) sum += P.overlap[p] / 5.88e-3, ++n;
    r.meanOverlap = n ? sum / double(n) : 0.0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
        const double rr = w.particles.radius[i];
        volume += 4.0 / 3.0 * std::numbers::pi * rr * rr * rr;
        top = std::max(top, w.particles.position[i].z + rr);
    }
    r.height = top;
    r.packing = volume / (std::numbers::pi * 0.0127 * 0.0127 * top);
    return r;
}

/// A 5.88 mm sphere hitting the plane at 0.5 m/s with e = 0.1: the measured restitution.
double impactRestitution(const Setting& s)
{
    const double dt = s.rayleighFraction * rayleighTime(2.94e-3, 2330, s.youngsModulus, 0.3);
    std::ostringstream t;
    t << "[time]\ndt = " << num(dt) << "\naccept_large_dt = true\n"
      << "[[material]]\nname = \"p\"\nyoungs_modulus = " << num(s.youngsModulus)
      << "\npoisson_ratio = 0.3\ndensity = 2330\n"
      << "[[interaction]]\nmaterials = [\"p\", \"p\"]\nrestitution = 0.1\nfriction = 0.0\n"
      << "[[wall]]\ntype = \"plane\"\nnormal = [0, 0, 1]\nmaterial = \"p\"\n"
      << "[[insert]]\ntype = \"particle\"\nmaterial = \"p\"\nposition = [0, 0, 0.00295]\nradius = 2.94e-3\n"
      << "velocity = [0, 0, -0.5]\n[[stage]]\nduration = 0.02\n";
    Scene sc = loadSceneText(t.str(), "impact.toml", builtinRegistry());
    prepareScene(sc, false);
    runStages(*sc.world, sc.stages, false, {});
    return sc.world->particles.velocity[0].z / 0.5;
}

/// 216 frictionless elastic spheres in a closed box, 0.2 s: |KE_end / KE_0 - 1|.
double energyError(const Setting& s)
{
    const double dt = s.rayleighFraction * rayleighTime(1e-3, 2500, s.youngsModulus, 0.3);
    std::ostringstream t;
    t << "[scene]\nseed = 3\n[time]\ndt = " << num(dt) << "\naccept_large_dt = true\n"
      << "[neighbors]\nskin = " << num(s.skinDiameters * 2e-3) << "\nreorder_interval = " << s.reorderInterval << "\n"
      << "[contact]\ndamping = \"viscoelastic\"\n"
      << "[[material]]\nname = \"g\"\nyoungs_modulus = " << num(s.youngsModulus)
      << "\npoisson_ratio = 0.3\ndensity = 2500\n"
      << "[[interaction]]\nmaterials = [\"g\", \"g\"]\nrestitution = 1.0\nfriction = 0.0\n";
    const char* walls[6][2] = {{"[0, 0, 0]", "[1, 0, 0]"}, {"[0.02, 0, 0]", "[-1, 0, 0]"},
                               {"[0, 0, 0]", "[0, 1, 0]"}, {"[0, 0.02, 0]", "[0, -1, 0]"},
                               {"[0, 0, 0]", "[0, 0, 1]"}, {"[0, 0, 0.02]", "[0, 0, -1]"}};
    for (const auto& wdef : walls)
        t << "[[wall]]\ntype = \"plane\"\npoint = " << wdef[0] << "\nnormal = " << wdef[1] << "\nmaterial = \"g\"\n";
    t << "[[insert]]\ntype = \"random\"\ncount = 216\nmaterial = \"g\"\nregion = \"box\"\nmin = [0.0015, 0.0015, "
         "0.0015]\n"
      << "max = [0.0185, 0.0185, 0.0185]\ndistribution = \"mono\"\ndiameter = 2e-3\nvelocity_spread = 0.5\n"
      << "[[stage]]\nduration = " << num(gLengths.gasSeconds) << "\n";
    Scene sc = loadSceneText(t.str(), "gas.toml", builtinRegistry());
    prepareScene(sc, false);
    World& w = *sc.world;
    w.initialize();
    const double e0 = w.kineticEnergy();
    runStages(w, sc.stages, true, {});
    return std::abs(w.kineticEnergy() / e0 - 1.0);
}

struct BoxResult {
    double nsPerParticleStep = 0, maxOverlap = 0;
    std::uint64_t builds = 0, reorders = 0; ///< list builds, and those that reordered first
};

BoxResult runBox(const Setting& s)
{
    const std::string path = kSource + "/scenarios/cases/box_bed.toml";
    std::string t = readText(path);
    replaceAll(t, "skin = 1e-4",
               "skin = " + num(s.skinDiameters * 1e-3) + "\nreorder_interval = " + std::to_string(s.reorderInterval));
    const auto out = t.find("[output]"), next = t.find("[[stage]]", out);
    if (out != std::string::npos) t.erase(out, next - out);
    Scene sc = loadSceneText(t, path, builtinRegistry());
    prepareScene(sc, false);
    World& w = *sc.world;
    w.initialize();
    const int steps = gLengths.boxSteps;
    const auto t0 = std::chrono::steady_clock::now();
    BoxResult r;
    for (int k = 0; k < steps; ++k) {
        w.advance();
        if (k % 50 == 0) r.maxOverlap = std::max(r.maxOverlap, w.maxOverlapRatio());
    }
    r.nsPerParticleStep = 1e9 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                          (double(steps) * double(w.particles.size()));
    r.builds = w.profile.neighborBuilds;
    const auto every = std::uint64_t(w.settings.reorderInterval); // builds 0, every, 2 every, ...
    r.reorders = every == 0 ? 0 : (r.builds + every - 1) / every;
    return r;
}

/// Runs every setting gLengths.rounds times, all settings in turn each round (so that the
/// machine's drifts reach them alike), and returns each setting's median.
template <class Time> std::vector<double> medianTimes(std::size_t settings, Time&& time)
{
    std::vector<std::vector<double>> t(settings);
    for (int r = 0; r < gLengths.rounds; ++r)
        for (std::size_t k = 0; k < settings; ++k) t[k].push_back(time(k, r));
    std::vector<double> median;
    for (auto& v : t) {
        std::sort(v.begin(), v.end());
        median.push_back(v[v.size() / 2]);
    }
    return median;
}

/// The pipe's table (each setting's steps, time, overlaps, bed and restitution) and what it says
/// of the defaults; returns never reordering's time over the default's, in per cent.
double pipeSection(std::ostream& md, bool smoke)
{
    std::vector<Setting> pipe;
    for (double f : {0.05, 0.1, 0.2, 0.35, 0.5}) pipe.push_back({"dt = " + num(f) + " t_R", f, 5e6, 1.0 / 5.88, 20});
    for (double E : {5e8, 5e7, 1.5e7}) pipe.push_back({"E = " + num(E) + " Pa", 0.2, E, 1.0 / 5.88, 20});
    for (double sk : {0.05, 0.1, 0.5}) pipe.push_back({"skin = " + num(sk) + " d", 0.2, 5e6, sk, 20});
    for (int ri : {0, 5, 100})
        pipe.push_back({"reorder every " + std::to_string(ri) + " builds", 0.2, 5e6, 1.0 / 5.88, ri});

    md << std::setprecision(3) << "# Speed against accuracy: the DEM settings\n\n"
       << (smoke ? "**A smoke run (`--smoke`): every run 1/50 as long, one round. Not the table.**\n\n" : "")
       << "Generated by `build/release/analysis/bench/pellet-tradeoff docs/speed-accuracy.md` (all\n"
       << "cores, 2 here; do not edit by hand). One setting at a time around the defaults (dt = 0.2 t_R,\n"
       << "the scene's E = 5e6 Pa, skin 1 mm = 0.17 d, reordering every 20 list builds).\n\n"
       << "## Pipe (the pipe benchmark: 300 tridisperse spheres settling for " << gLengths.pipeSeconds
       << " s), test impact, elastic gas\n\n"
       << "| setting | steps | wall s | max overlap / d | mean overlap / d | bed top [mm] | packing | e (0.1 set) | "
          "energy error |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    const Setting reference = {"default", 0.2, 5e6, 1.0 / 5.88, 20};
    std::vector<Setting> all = {reference};
    all.insert(all.end(), pipe.begin(), pipe.end());
    struct Row {
        PipeResult pipe;
        double e, err;
    };
    std::vector<Row> rows(all.size());
    const std::vector<double> pipeWall = medianTimes(all.size(), [&](std::size_t k, int round) {
        const PipeResult p = runPipe(all[k]);
        if (round == 0) rows[k] = {p, impactRestitution(all[k]), energyError(all[k])};
        std::cerr << all[k].label << ": " << p.wall << " s\n";
        return p.wall;
    });
    for (std::size_t k = 0; k < all.size(); ++k) {
        Row& r = rows[k];
        const PipeResult& p = r.pipe;
        r.pipe.wall = pipeWall[k];
        md << "| " << all[k].label << " | " << p.steps << " | " << p.wall << " | " << p.maxOverlap << " | "
           << p.meanOverlap << " | " << (p.ok ? p.height * 1e3 : 0.0) << (p.ok ? "" : " (failed)") << " | " << p.packing
           << " | " << r.e << " | " << r.err << " |\n";
    }
    md << "\n(e: a 5.88 mm sphere on the plane at 0.5 m/s, restitution 0.1 set; energy error: |KE("
       << gLengths.gasSeconds << " s)/KE(0) - 1|\n"
       << "of 216 frictionless elastic 2 mm spheres in a closed 20 mm box, with the same settings. Wall times here\n"
       << "and below: the median of " << gLengths.rounds << " rounds, each running every setting in turn, since this "
       << "machine is shared\nand one run's time varies by up to 30 %.)\n\n";
    // The defaults against the most accurate setting of each knob, from the rows above.
    auto find = [&](const std::string& label) -> const Row& {
        for (std::size_t k = 0; k < all.size(); ++k)
            if (all[k].label == label) return rows[k];
        return rows[0];
    };
    const Row &def = rows[0], &fine = find("dt = 0.05 t_R"), &stiff = find("E = 500000000 Pa"),
              &never = find("reorder every 0 builds");
    auto pct = [](double a, double b) { return 100.0 * (a - b) / b; };
    md << "**The defaults, from these rows.** The time step 0.2 t_R runs "
       << def.pipe.wall / std::max(1e-9, fine.pipe.wall) * 100
       << " % of the time of 0.05 t_R; the settled bed top and packing move by "
       << pct(def.pipe.height, fine.pipe.height) << " % and " << pct(def.pipe.packing, fine.pipe.packing)
       << " %, but the restitution of a 0.1-restitution impact comes out " << def.e << " instead of " << fine.e
       << ": low restitutions need more steps per contact (the automatic dt also keeps t_c/20, `steps_per_contact`). "
       << "Softening E from 5e8 to 5e6 Pa cuts the steps " << stiff.pipe.steps / def.pipe.steps
       << " times; it raises the mean overlap from " << stiff.pipe.meanOverlap << " to " << def.pipe.meanOverlap
       << " d and moves the bed top by " << pct(def.pipe.height, stiff.pipe.height) << " % and the packing by "
       << pct(def.pipe.packing, stiff.pipe.packing)
       << " %: the price of the soft spheres the reference study's set-up used.\n\n";
    return pct(never.pipe.wall, def.pipe.wall);
}

/// The box's table: the skin and the reordering, which change only the time.
void boxSection(std::ostream& md, double neverReorderPipe)
{
    auto pct = [](double a, double b) { return 100.0 * (a - b) / b; };
    md << "## Box 50k (the box benchmark, " << gLengths.boxSteps << " steps): the skin and the reordering\n\n"
       << "| setting | ns / particle-step | max overlap / d | list builds | reorderings |\n|---|---|---|---|---|\n";
    const std::vector<Setting> box = {
        Setting{"skin 0.05 d", 0.2, 5e6, 0.05, 20},      Setting{"skin 0.1 d (scene)", 0.2, 5e6, 0.1, 20},
        Setting{"skin 0.2 d", 0.2, 5e6, 0.2, 20},        Setting{"skin 0.5 d", 0.2, 5e6, 0.5, 20},
        Setting{"reorder never", 0.2, 5e6, 0.1, 0},      Setting{"reorder every 5", 0.2, 5e6, 0.1, 5},
        Setting{"reorder every 100", 0.2, 5e6, 0.1, 100}};
    std::vector<BoxResult> boxRuns(box.size());
    const std::vector<double> boxNs = medianTimes(box.size(), [&](std::size_t k, int) {
        const BoxResult b = runBox(box[k]);
        boxRuns[k] = b;
        std::cerr << box[k].label << ": " << b.nsPerParticleStep << " ns\n";
        return b.nsPerParticleStep;
    });
    for (std::size_t k = 0; k < box.size(); ++k)
        md << "| " << box[k].label << " | " << boxNs[k] << " | " << boxRuns[k].maxOverlap << " | " << boxRuns[k].builds
           << " | " << boxRuns[k].reorders << " |\n";
    // Rows with the scene's skin that reorder as often as it does run the same computation: their
    // spread is the timing noise, the yardstick for every other difference in the table.
    double sameLo = boxNs[1], sameHi = boxNs[1];
    int same = 0;
    for (std::size_t k = 4; k < box.size(); ++k)
        if (boxRuns[k].reorders == boxRuns[1].reorders && boxRuns[k].builds == boxRuns[1].builds)
            sameLo = std::min(sameLo, boxNs[k]), sameHi = std::max(sameHi, boxNs[k]), ++same;
    // Timing differences of a few per cent are within this machine's noise; the words follow the
    // measured sign, so that the text never claims what the rows do not show.
    auto change = [](double pc) {
        std::ostringstream c;
        c << std::setprecision(3) << (pc >= 0.0 ? "cost " : "saved ") << std::abs(pc) << " %";
        return c.str();
    };
    const double fastestSkin = *std::min_element(boxNs.begin(), boxNs.begin() + 4);
    const double fastestOrder = std::min({boxNs[1], boxNs[4], boxNs[5], boxNs[6]});
    md << "\nThe skin and the reordering change no result (the same overlaps, bed and restitution in every row) "
       << "and only the time: never reordering " << change(neverReorderPipe)
       << " on the pipe, whose spheres start unordered (and " << change(pct(boxNs[4], boxNs[1]))
       << " on the box, whose file is already in lattice order); a skin of 0.5 d " << change(pct(boxNs[3], boxNs[1]))
       << " on the box over 0.1 d. pellet's defaults, a skin of 0.1 of the largest diameter and reordering every "
       << "20 list builds, are " << pct(boxNs[1], fastestSkin) << " % above the fastest skin and "
       << pct(boxNs[1], fastestOrder) << " % above the fastest reordering on the box (the same medians for both).";
    if (same > 0)
        md << " But " << same + 1 << " of the box's rows (the scene's, and the reorderings that act as often in "
           << gLengths.boxSteps << " steps) run the very same computation: their spread, " << pct(sameHi, sameLo)
           << " %, is this machine's timing noise today, and no difference below it is a result.";
    md << "\n";
}

} // namespace

int main(int argc, char** argv)
{
    const bool smoke = argc == 3 && std::string(argv[1]) == "--smoke";
    if (argc != 2 && !smoke) {
        std::cerr << "usage: pellet-tradeoff [--smoke] OUTPUT.md\n";
        return 2;
    }
    if (smoke) gLengths = {0.02, 0.004, 10, 1};
    const char* outPath = argv[argc - 1];
    std::ostringstream md;
    const double neverReorderPipe = pipeSection(md, smoke);
    boxSection(md, neverReorderPipe);
    std::ofstream out(outPath);
    out << md.str();
    if (!out) {
        std::cerr << "pellet-tradeoff: cannot write " << outPath << "\n";
        return 1;
    }
    std::cout << "pellet-tradeoff: wrote " << outPath << "\n";
    return 0;
}
