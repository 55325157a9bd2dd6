// pellet-fluid-report: the minimum-fluidization sweep and the fluid stability table, written
// to docs/fluid-verification.md. Usage: pellet-fluid-report OUTPUT.md
#include "fluid_cases.hpp"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

using namespace pellet::fluidcases;

namespace {

std::string number(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string row(const BedVariant& v, const BedResult& r)
{
    std::ostringstream s;
    s << std::setprecision(3) << "| " << v.label << " | " << (r.completed ? "yes" : "**no**: " + r.failure) << " | "
      << r.pressureRatio << " | " << r.height * 100 << " | " << r.minVoidFraction << " | " << r.maxClippedCells << " | "
      << r.maxOverlapRatio << " | " << r.aboveOutlet << " | " << r.wallSeconds << " |";
    return s.str();
}

/// dp(U) and U_mf.
void minimumFluidizationSection(std::ostream& md)
{
    md << "## Pressure drop against U, and U_mf\n\n| U [m/s] | dp A / W' | H [cm] |\n|---|---|---|\n";
    std::vector<double> U, ratio;
    for (const double u : {0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.1, 0.132}) {
        BedVariant v;
        v.label = "U = " + std::to_string(u);
        v.inletVelocity = u;
        const BedResult r = runBed(v);
        U.push_back(u);
        ratio.push_back(r.pressureRatio);
        md << std::setprecision(3) << "| " << u << " | " << r.pressureRatio << " | " << r.height * 100 << " |\n";
        std::cerr << "U = " << u << ": " << r.pressureRatio << "\n";
    }
    const auto umf = minimumFluidization(U, ratio);
    md << "\nU_mf (Ergun's form a U + b U^2 fitted below 0.8 W'/A, meeting the plateau): "
       << (umf ? std::to_string(*umf) + " m/s" : std::string("not found")) << "; the reference band is "
       << "0.045-0.06 m/s (Wen-Yu 0.0505, Ergun with eps 0.40-0.45 0.049-0.059; Wen & Yu 1966, Ergun 1952).\n\n";
}

/// Stability at the extremes: one setting at a time around the reference.
void stabilityAtTheExtremesSection(std::ostream& md)
{
    md << "## Stability at the extremes\n\n"
       << "| variant | completed | dp A / W' | H [cm] | min eps | max clipped cells | max overlap / d | at the outlet "
          "| wall s |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    std::vector<BedVariant> variants;
    for (const double ratioCell : {0.3, 0.5, 1.0, 2.0, 3.0}) {
        BedVariant v;
        v.label = "cell/particle " + std::to_string(ratioCell).substr(0, 3);
        v.cellSize = ratioCell * 5.88e-3;
        variants.push_back(v);
    }
    for (const double u : {0.02, 0.3, 0.6}) {
        BedVariant v;
        v.label = "U = " + std::to_string(u).substr(0, 4) + " m/s";
        v.inletVelocity = u;
        variants.push_back(v);
    }
    for (const double rho : {1050.0, 1500.0}) {
        BedVariant v;
        v.label =
            "particle density " + std::to_string(int(rho)) + " (ratio " + std::to_string(rho / 1000).substr(0, 4) + ")";
        v.particleDensity = rho;
        variants.push_back(v);
    }
    for (const int k : {1, 10, 200}) {
        BedVariant v;
        v.label = "coupling interval " + std::to_string(k);
        v.couplingInterval = k;
        variants.push_back(v);
    }
    // The other models at the reference and at the extremes that stress a field solve most.
    for (const char* model : {"axial", "volume_averaged"}) {
        BedVariant v;
        v.model = model;
        v.label = std::string(model) + ", reference";
        variants.push_back(v);
        if (v.model == "volume_averaged") continue; // about 50x slower than real time: one row
        for (const double ratioCell : {0.3, 3.0}) { // the reference is 0.5
            BedVariant c = v;
            c.label = std::string(model) + ", cell/particle " + std::to_string(ratioCell).substr(0, 3);
            c.cellSize = ratioCell * 5.88e-3;
            variants.push_back(c);
        }
        BedVariant fast = v, light = v, coarse = v;
        fast.label = std::string(model) + ", U = 0.6 m/s", fast.inletVelocity = 0.6;
        light.label = std::string(model) + ", particle density 1050", light.particleDensity = 1050;
        coarse.label = std::string(model) + ", coupling interval 200", coarse.couplingInterval = 200;
        variants.insert(variants.end(), {fast, light, coarse});
    }
    for (const auto& v : variants) {
        const BedResult r = runBed(v);
        md << row(v, r) << "\n";
        std::cerr << v.label << ": " << (r.completed ? "ok" : r.failure) << "\n";
    }
    md << "\nThe reference is the plug model, U = 0.132 m/s, cells of d/2, density 2330 kg/m^3, 50 DEM\n"
       << "steps per fluid step. 'at the outlet': particles within a diameter of the outlet screen\n"
       << "(z = 0.45 m) at the end, i.e. entrained. W' is the buoyant weight for the run's density; the\n"
       << "axial model's dp also carries its wall friction.\n";
}

/// The drag laws' expansion, against the homogeneous equilibrium of each law.
void dragLawExpansionSection(std::ostream& md)
{
    md << "\n## Bed expansion of each drag law (U = 0.132 m/s, 3 d filter)\n\n"
       << "The pipe bed, whose top and packed bottom make it inhomogeneous (the periodic homogeneous\n"
       << "bed is a test: docs/fluid.md, \"The periodic homogeneous bed\"). eps\n"
       << "from the mean max(z + r) over 2 s.\n\n| law | eps (pellet, pipe) | eps (homogeneous, §2.5) | H [cm] "
          "|\n|---|---|---|---|\n";
    const std::pair<const char*, double> laws[] = {{"gidaspow", 0.742}, {"wen_yu", 0.584},    {"di_felice", 0.609},
                                                   {"rong", 0.635},     {"koch_hill", 0.603}, {"beetstra", 0.624},
                                                   {"tang", 0.534},     {"tenneti", 0.553}};
    for (const auto& [law, eps] : laws) {
        BedVariant v;
        v.label = law;
        v.drag = law;
        v.filterLength = 3 * 5.88e-3;
        v.hold = 3.0;
        v.averageOver = 2.0;
        const BedResult r = runBed(v);
        md << std::setprecision(3) << "| " << law << " | "
           << (r.completed ? std::to_string(r.bedVoidFraction).substr(0, 5) : "failed: " + r.failure) << " | " << eps
           << " | " << r.height * 100 << " |\n";
        std::cerr << law << ": " << r.bedVoidFraction << "\n";
    }
}

/// What the coupling's speed knobs cost: the reference protocol, a longer hold.
void couplingSpeedKnobsSection(std::ostream& md)
{
    md << "\n## The coupling's speed knobs and what they cost\n\n"
       << "The reference case as the main job runs it (settle 1 s, ramp 0.8 s), held 10 s; H and dp\n"
       << "averaged over the last 8 s; sd: the standard deviation of H(t) over that window (the\n"
       << "fluctuation, not the uncertainty of the mean). The last row repeats the first with another\n"
       << "insertion seed: the spread of 8-s means between two equivalent runs, against which the\n"
       << "knobs' effects are to be read. `deposit`: exact sphere-cell overlaps or 29 sub-volumes;\n"
       << "`force_update`: fields sampled every DEM step, or at fluid steps only and held (the drag\n"
       << "stays implicit in v); k: DEM steps per fluid step; `overlap`: each fluid step solved while\n"
       << "the DEM advances the next interval (fields one interval older). Their speed:\n"
       << "analysis/bench/results/.\n\n"
       << "| deposit | force_update | k | overlap | seed | H [cm] | sd [cm] | dp A / W' |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    struct Knobs {
        const char* deposit;
        const char* forceUpdate;
        int k;
        long seed;
        bool overlap = false;
    };
    for (const Knobs& kn :
         {Knobs{"exact", "every_step", 50, 20261212}, Knobs{"divided", "every_step", 50, 20261212},
          Knobs{"exact", "fluid_step", 50, 20261212}, Knobs{"divided", "fluid_step", 50, 20261212},
          Knobs{"divided", "fluid_step", 100, 20261212}, Knobs{"divided", "fluid_step", 200, 20261212},
          Knobs{"divided", "fluid_step", 50, 20261212, true}, Knobs{"exact", "every_step", 50, 7}}) {
        BedVariant v;
        v.deposit = kn.deposit;
        v.forceUpdate = kn.forceUpdate;
        v.couplingInterval = kn.k;
        v.seed = kn.seed;
        v.overlap = kn.overlap;
        v.settle = 1.0, v.ramp = 0.8, v.hold = 10.0, v.averageOver = 8.0;
        const BedResult r = runBed(v);
        md << std::setprecision(3) << "| " << kn.deposit << " | " << kn.forceUpdate << " | " << kn.k << " | "
           << (kn.overlap ? "yes" : "no") << " | " << kn.seed << " | "
           << (r.completed ? "" : "failed: " + r.failure + " ") << r.height * 100 << " | " << r.heightSpread * 100
           << " | " << r.pressureRatio << " |\n";
        std::cerr << kn.deposit << " " << kn.forceUpdate << " " << kn.k << ": H " << r.height << "\n";
    }
}

/// The volume_averaged model's own speed knobs: a shorter hold, as its reference runs slower than real time.
void volumeAveragedSpeedKnobsSection(std::ostream& md)
{
    md << "\n## The volume_averaged model's speed knobs and what they cost\n\n"
       << "The reference case with `model = \"volume_averaged\"` (settle 1 s, ramp 0.8 s), held 4 s; H and\n"
       << "dp averaged over the last 3 s, sd as above; `overlap = true` in every row. Cells of d/2 or d;\n"
       << "predictor: ARKStep's steps chosen by its error control (the model's defaults, order 3,\n"
       << "relative tolerance 1e-4), one fixed step of the order-2 method per fluid step\n"
       << "(`predictor_steps = 1`, `order = 2`) or one backward-Euler step (`predictor = \"implicit_euler\"`);\n"
       << "the pressure equation's PCG tolerance and preconditioner (two levels, or multigrid: mg); k: DEM\n"
       << "steps per fluid step. The last ARK row repeats the one before with another insertion seed. 'x real\n"
       << "time': simulated over wall seconds of this report's run (all cores; the recorded speeds are\n"
       << "in analysis/bench/results/).\n\n"
       << "| cells | predictor | pressure tolerance | k | seed | H [cm] | sd [cm] | dp A / W' | x real time |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    enum class Predictor { Adaptive, Fixed, ImplicitEuler };
    struct Solver {
        double cell;
        Predictor predictor;
        double pressureTolerance;
        int k;
        long seed;
        bool multigrid = false;
    };
    const double half = 2.94e-3, whole = 5.88e-3;
    for (const Solver& so :
         {Solver{half, Predictor::Adaptive, 1e-9, 50, 20261212}, Solver{half, Predictor::Fixed, 1e-6, 50, 20261212},
          Solver{half, Predictor::ImplicitEuler, 1e-6, 50, 20261212, true},
          Solver{whole, Predictor::Adaptive, 1e-9, 50, 20261212}, Solver{whole, Predictor::Fixed, 1e-6, 50, 20261212},
          Solver{whole, Predictor::Fixed, 1e-6, 100, 20261212}, Solver{whole, Predictor::Fixed, 1e-6, 100, 7},
          Solver{whole, Predictor::ImplicitEuler, 1e-6, 100, 20261212},
          Solver{whole, Predictor::ImplicitEuler, 1e-6, 200, 20261212},
          Solver{whole, Predictor::ImplicitEuler, 1e-6, 400, 20261212}}) {
        BedVariant v;
        v.model = "volume_averaged";
        v.forceUpdate = "fluid_step";
        v.overlap = true;
        v.cellSize = so.cell;
        v.couplingInterval = so.k;
        v.seed = so.seed;
        v.settle = 1.0, v.ramp = 0.8, v.hold = 4.0, v.averageOver = 3.0;
        v.fluidKeys = {{"pressure_tolerance", number(so.pressureTolerance)}};
        if (so.predictor == Predictor::Fixed)
            v.fluidKeys.insert(v.fluidKeys.end(), {{"predictor_steps", "1"}, {"order", "2"}});
        if (so.predictor == Predictor::ImplicitEuler) v.fluidKeys.push_back({"predictor", "\"implicit_euler\""});
        if (so.multigrid) v.fluidKeys.push_back({"pressure_preconditioner", "\"multigrid\""});
        const BedResult r = runBed(v);
        const char* predictor = so.predictor == Predictor::Adaptive ? "adaptive, order 3"
                                : so.predictor == Predictor::Fixed  ? "1 fixed step, order 2"
                                                                    : "implicit Euler";
        md << std::setprecision(3) << "| " << (so.cell < 4e-3 ? "d/2" : "d") << " | " << predictor << " | "
           << so.pressureTolerance << (so.multigrid ? " (mg)" : "") << " | " << so.k << " | " << so.seed << " | "
           << (r.completed ? "" : "failed: " + r.failure + " ") << r.height * 100 << " | " << r.heightSpread * 100
           << " | " << r.pressureRatio << " | " << r.simulated / r.wallSeconds << " |\n";
        std::cerr << "volume_averaged " << so.cell << " " << predictor << " " << so.k << ": H " << r.height << "\n";
    }
}

} // namespace

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::cerr << "usage: pellet-fluid-report OUTPUT.md\n";
        return 2;
    }
    std::ostringstream md;
    md << "# Fluid verification: minimum fluidization and stability at the extremes\n\n"
       << "Generated by `build/release/analysis/fluid/pellet-fluid-report docs/fluid-verification.md`\n"
       << "from variants of scenarios/cases/fluidized_bed.toml (plug model, divided deposit, Gidaspow;\n"
       << "settle 0.6 s, ramp 0.3 s, hold 1.5 s, averages over the last second). Do not edit by hand.\n\n";

    minimumFluidizationSection(md);
    stabilityAtTheExtremesSection(md);
    dragLawExpansionSection(md);
    couplingSpeedKnobsSection(md);
    volumeAveragedSpeedKnobsSection(md);
    std::ofstream out(argv[1]);
    out << md.str();
    return out ? 0 : 1;
}
