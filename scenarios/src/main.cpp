// The `pellet` command: run, check, bench, analyze, sweep, info. Exit codes: 0 done, 2 bad input (nothing run,
// nothing written), 3 the run failed (diagnosis printed, output left as *.partial),
// 130 interrupted, 1 any other error.

#include "command_line.hpp"
#include "duration.hpp"
#include "info.hpp"
#include "json.hpp"
#include "session.hpp"
#include "sweep.hpp"
#include "sweep_plan.hpp"
#include "table_check.hpp"

#include "pellet/fluid/drag.hpp"

#include "pellet/plugins/builtin.hpp"

#include <CLI/CLI.hpp>
#include <hdf5.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

using namespace pellet;
using pellet::cli::json;

namespace {

using cli::kExitBadInput, cli::kExitFailed, cli::kExitInterrupted;

std::string hex(std::uint64_t h)
{
    std::ostringstream s;
    s << std::hex << std::setw(16) << std::setfill('0') << h;
    return s.str();
}

void printScales(std::ostream& o, const Scene& sc)
{
    const World& w = *sc.world;
    const auto& s = sc.scales;
    o << std::setprecision(4);
    o << "  particles          " << w.particles.size() << " (" << w.materials.size() << " materials, " << w.walls.size()
      << " walls)\n"
      << "  contact law        "
      << (w.contactModel.normal == NormalLaw::Hertz ? "hertz_mindlin" : "linear_spring_dashpot") << "\n"
      << "  dt                 " << w.settings.dt << " s" << (sc.requestedDt ? " (requested)" : " (automatic)") << "\n"
      << "  Rayleigh time t_R  " << s.rayleighTime << " s  (dt = " << w.settings.dt / s.rayleighTime << " t_R)\n"
      << "  contact time t_c   " << s.contactTime << " s at " << sc.policy.impactSpeed << " m/s, " << s.criticalPair
      << "  (" << s.contactTime / w.settings.dt << " steps per contact)\n"
      << "  max overlap        " << 100 * s.maxOverlapRatio << " % of d expected at " << sc.policy.impactSpeed
      << " m/s\n";
    if (s.pairs.size() > 1)
        for (const auto& p : s.pairs)
            o << "    " << std::left << std::setw(34) << p.what << std::right << " t_c " << p.contactTime
              << " s, overlap " << 100 * p.overlapRatio << " % of d\n";
    o << "  stability limit    " << stableTimeStepLimit(s) << " s\n"
      << "  skin               " << w.settings.skin << " m\n";
    for (const auto& plugin : w.plugins)
        for (const auto& [label, text] : plugin->summary())
            o << "  " << std::left << std::setw(19) << label << std::right << text << "\n";
    if (s.maxOverlapRatio > 0.1)
        std::cerr << "warning: at " << sc.policy.impactSpeed << " m/s the expected overlap is "
                  << 100 * s.maxOverlapRatio
                  << " % of the diameter: the contact law is outside its range (above 50 % a run stops); stiffen "
                     "the material or check [time] impact_speed\n";
}

/// An upper bound of the run's memory: the process as loaded (libraries, the scene, its
/// particles: its peak resident size now), plus what the run adds per particle
/// (runBytesPerParticle), per particle near a wall its wall slot (~130 B), and 16 MiB of threads
/// and file caches. Measured (2 cores,
/// one thread): 2 spheres 57.5 MiB estimated, 46 MiB peak; the 50 000-sphere box bed with its
/// output 137.7 MiB estimated, 112 MiB peak; the 200 000-sphere bed (2 threads) 376.7 and 313.
double memoryEstimate(const Scene& sc)
{
    const World& w = *sc.world;
    const auto& P = w.particles;
    double slots = 0.0;
    for (const auto& wall : w.walls)
        for (std::size_t i = 0; i < P.size(); ++i) slots += wall->near(P.position[i], P.radius[i] + w.settings.skin);
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const double loaded = 1024.0 * double(u.ru_maxrss);
    const double runBuffers = 16.0 * 1048576.0; // worker threads' stacks, HDF5's caches
    return loaded + runBuffers + double(P.size()) * runBytesPerParticle(P, sc.hasOutput) + 130.0 * slots;
}

/// --set KEY=VALUE pairs (the first '=' splits them).
Overrides overridesOf(const std::vector<std::string>& sets)
{
    Overrides out;
    for (const auto& s : sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0)
            throw SceneError("--set " + s + ": expected KEY=VALUE, as --set fluid.inlet_velocity=0.1");
        out.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    }
    return out;
}

int check(const std::string& path, const Overrides& overrides)
{
    RunOptions opt;
    opt.overrides = overrides;
    // The plugins that write no files are set up as a run would set them up (the fluid checks its
    // grid and settings against the particles there); outputs and checkpoints are not, so that
    // check writes nothing.
    Scene sc = loadPrepared(path, opt, PluginSetup::AllButWriters);
    std::cout << path << ": valid\n";
    printScales(std::cout, sc);
    double total = 0.0;
    for (const auto& st : sc.stages) total += st.duration;
    std::cout << "  stages             " << sc.stages.size() << ", at most " << total
              << " s = " << std::uint64_t(total / sc.world->settings.dt) << " steps\n"
              << "  memory estimate    " << memoryEstimate(sc) / 1048576.0 << " MiB (at most)\n"
              << "  output             " << (sc.hasOutput ? sc.outputPath.string() : "(none)") << "\n";
    return 0;
}

void onSignal(int) { stopRequested() = true; }

/// The fluid's line: seconds per fluid step of each phase, per active cell and per particle
/// (interpolation: per DEM step and particle).
void printFluidBench(const pellet::fluid::FluidTimings& t)
{
    const double steps = double(std::max<std::uint64_t>(1, t.fluidSteps));
    const double cells = double(std::max<std::size_t>(1, t.cells)), np = double(std::max<std::size_t>(1, t.particles));
    std::cout << std::setprecision(4) << "bench fluid cells=" << t.cells << " particles=" << t.particles
              << " fluid_steps=" << t.fluidSteps;
    const std::pair<const char*, double> phases[] = {{"deposit", t.deposit},   {"filter", t.filter},
                                                     {"exchange", t.exchange}, {"predictor", t.predictor},
                                                     {"pressure", t.pressure}, {"turbulence", t.turbulence}};
    for (const auto& [name, s] : phases)
        std::cout << " " << name << "_ms=" << 1e3 * s / steps << " " << name
                  << "_ns_per_cell=" << 1e9 * s / steps / cells << " " << name
                  << "_ns_per_particle=" << 1e9 * s / steps / np;
    std::cout << " interpolation_ns_per_particle_step="
              << 1e9 * t.interpolation / double(std::max<std::uint64_t>(1, t.demSteps)) / np
              << " predictor_evaluations_per_step=" << double(t.predictorEvaluations) / steps
              << " pressure_iterations_per_step=" << double(t.pressureIterations) / steps << std::endl;
}

/// One line per run: what the benchmark programs and the side-by-side script parse.
int bench(const std::string& path, std::size_t threads, std::uint64_t steps, int repeat, const std::string& output,
          const Overrides& overrides)
{
    for (int k = 0; k < repeat; ++k) {
        const BenchResult r = benchScene(
            path, steps, output.empty() ? std::nullopt : std::optional<std::filesystem::path>(output), overrides);
        rusage u{};
        getrusage(RUSAGE_SELF, &u);
        const double ps = double(r.particles) * double(r.steps);
        std::cout << std::setprecision(4) << "bench scene=" << std::filesystem::path(path).stem().string()
                  << " N=" << r.particles << " threads=" << threads << " steps=" << r.steps
                  << " loop_s=" << r.loopSeconds << " particle_steps_per_s=" << ps / r.loopSeconds
                  << " contact_evals_per_s=" << r.meanTouchingPairs * double(r.steps) / r.loopSeconds;
        for (int p = 0; p < Profile::Count; ++p)
            std::cout << " ns_" << Profile::phaseName(p) << "=" << 1e9 * r.profile.seconds(p) / ps;
        std::cout << " ns_total=" << 1e9 * r.loopSeconds / ps << " peak_mem_MB=" << double(u.ru_maxrss) / 1024.0
                  << " neighbor_builds=" << r.neighborBuilds << " contacts_final=" << r.finalTouchingPairs
                  << " pairs_listed_final=" << r.finalListedPairs << " ke_final=" << r.finalKineticEnergy
                  << " hash=" << hex(r.stateHash) << std::endl;
        if (r.fluid) printFluidBench(*r.fluid);
    }
    return 0;
}

/// The end-of-run summary: steps and rates, energy, contacts, wall loads, phases, the output.
void printSummary(const Scene& sc, const RunOutcome& o, std::uint64_t firstStep)
{
    const World& w = *sc.world;
    const double steps = double(w.step - firstStep); // taken by this run, for its rates
    std::cout << std::setprecision(6) << "summary\n"
              << "  steps              " << w.step
              << (firstStep == 0 ? std::string() : " (" + std::to_string(w.step - firstStep) + " in this run)")
              << " in " << o.wallSeconds << " s wall (" << steps / o.wallSeconds << " steps/s, "
              << steps * double(w.particles.size()) / o.wallSeconds << " particle-steps/s)\n"
              << "  kinetic energy     " << w.kineticEnergy() << " J\n"
              << "  contacts           " << w.touchingPairs() << " particle-particle\n";
    for (std::size_t k = 0; k < w.walls.size(); ++k) {
        const Vec3 f = w.wallLoads()[k].total();
        std::cout << "  wall " << k << " load        [" << f.x << ", " << f.y << ", " << f.z << "] N  ("
                  << w.walls[k]->describe() << ")\n";
    }
    std::cout << "  neighbour builds   " << w.profile.neighborBuilds << "\n  phases [s]        ";
    for (int p = 0; p < Profile::Count; ++p) std::cout << " " << Profile::phaseName(p) << " " << w.profile.seconds(p);
    std::cout << "\n  state hash         " << hex(w.stateHash()) << "\n";
    if (sc.hasOutput)
        std::cout << "  output             "
                  << (o.status == RunStatus::Completed ? sc.outputPath.string()
                                                       : sc.outputPath.string() + ".partial (incomplete)")
                  << "\n";
}

int run(const std::string& path, const std::string& out, const std::string& restart, bool quiet,
        const std::string& logPath, std::size_t threads, const Overrides& overrides)
{
    std::ofstream log; // opened once the scene is loaded: a bad scene leaves no log behind
    RunOptions opt;
    opt.overrides = overrides;
    if (!out.empty()) opt.outputPath = out;
    if (!restart.empty()) opt.restartFrom = restart;
    opt.progress = [&](const Progress& p) {
        if (!quiet)
            std::cerr << std::setprecision(4) << "[pellet] " << p.stage << "  t = " << p.time << " s (stage ends by "
                      << p.stageEnd << " s)  step " << p.step << "  " << std::setprecision(3) << p.stepsPerSecond
                      << " steps/s  KE " << p.kineticEnergy << " J  ETA " << cli::durationText(p.etaSeconds)
                      << std::endl;
        if (log)
            log << "{\"event\":\"progress\",\"stage\":" << json(p.stage) << ",\"time\":" << p.time
                << ",\"step\":" << p.step << ",\"steps_per_second\":" << p.stepsPerSecond
                << ",\"kinetic_energy\":" << p.kineticEnergy << ",\"eta_seconds\":" << p.etaSeconds << "}" << std::endl;
    };

    Scene sc = loadPrepared(path, opt, PluginSetup::All);
    if (!logPath.empty()) {
        log.open(logPath);
        if (!log) throw SceneError(logPath + ": cannot write the log file");
    }
    World& w = *sc.world;
    if (!out.empty() && !sc.hasOutput)
        std::cerr << "warning: " << path << " has no [output] table: no output file is written ('--out " << out
                  << "' names only the files that follow it, as the checkpoint's); add [output] for one\n";
    if (!quiet) {
        std::cout << "pellet " << pelletVersion() << ": " << path
                  << (restart.empty() ? "" : " (restart from " + restart + ")") << ", " << threads << " thread"
                  << (threads == 1 ? "" : "s") << "\n";
        printScales(std::cout, sc);
        std::cout << std::flush;
    }
    if (log)
        log << "{\"event\":\"start\",\"scene\":" << json(path) << ",\"particles\":" << w.particles.size()
            << ",\"dt\":" << w.settings.dt << ",\"threads\":" << threads << "}" << std::endl;

    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const std::uint64_t firstStep = w.step; // a restart continues the step count
    const RunOutcome o = runStages(w, sc.stages, opt.restartFrom.has_value(), opt.progress, 2.0);
    if (!quiet || o.status != RunStatus::Completed) {
        std::ostream& os = o.status == RunStatus::Completed ? std::cout : std::cerr;
        os << std::setprecision(6) << (o.status == RunStatus::Failed ? "error: run failed: " : "") << o.message << "\n";
        // Never the dt that just failed: at most half of it; none when a plugin caused it.
        if (o.status == RunStatus::Failed && o.smallerStepMayHelp)
            os << "  suggested dt: " << std::min(automaticTimeStep(sc.scales, sc.policy), 0.5 * w.settings.dt)
               << " s (now " << w.settings.dt << " s)\n";
    }
    if (!quiet) printSummary(sc, o, firstStep);
    if (log)
        log << "{\"event\":\"finish\",\"status\":"
            << json(o.status == RunStatus::Completed ? "completed"
                    : o.status == RunStatus::Failed  ? "failed"
                                                     : "interrupted")
            << ",\"message\":" << json(o.message) << ",\"steps\":" << w.step << ",\"wall_seconds\":" << o.wallSeconds
            << ",\"state_hash\":\"" << hex(w.stateHash()) << "\"}" << std::endl;
    // A log that could not be written whole (a full disk) is an error of its own.
    if (!logPath.empty() && !log) {
        std::cerr << "error: cannot write the log file " << logPath << " (the disk is full or it is not writable)\n";
        if (o.status == RunStatus::Completed) return 1;
    }
    switch (o.status) {
    case RunStatus::Completed:
        return 0;
    case RunStatus::Failed:
        return kExitFailed;
    case RunStatus::Interrupted:
        return kExitInterrupted;
    }
    return 1;
}

/// `pellet analyze ARGS` becomes pellet-analyze ARGS (the analyses are their own program, so
/// that the engine's command does not depend on them); returns only if it cannot be run.
int runAnalyzer(const std::vector<std::string>& args)
{
    const auto analyzer = cli::executableDir() / "pellet-analyze";
    std::vector<std::string> words{analyzer.string()};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    execv(analyzer.c_str(), argv.data());
    std::cerr << "error: cannot run " << analyzer.string() << " (" << std::strerror(errno)
              << "), which `pellet analyze` runs: build the target pellet-analyze or install pellet\n";
    return 1;
}

} // namespace

namespace {

/// Everything the command line sets, for every subcommand.
struct CommandLine {
    std::string scene, out, restart, log;
    std::size_t threads = 0;
    bool quiet = false, markdown = false, sweepKeys = false;
    std::vector<std::string> sets;
    std::uint64_t steps = 0;
    int repeat = 1;
    std::string benchOutput;
    bool noPlots = false;
    cli::SweepOptions sweep;
    CLI::App *run = nullptr, *check = nullptr, *bench = nullptr, *analyze = nullptr, *sweepCmd = nullptr,
             *info = nullptr;
};

void addSetOption(CLI::App* cmd, CommandLine& c)
{
    cmd->add_option("--set", c.sets,
                    "KEY=VALUE: override a scene key (dotted path, e.g. fluid.inlet_velocity=0.1, "
                    "insert.0.count=300, stage.fluidized.duration=5; value in TOML, a bare word a string); "
                    "repeatable")
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void declareRunCheckBench(CLI::App& app, CommandLine& c)
{
    c.run = app.add_subcommand("run", "run a scene");
    c.run->add_option("scene", c.scene, "scene file (TOML)")->required();
    c.run->add_option("--threads", c.threads, "worker threads (default: all cores)");
    c.run->add_option("--out", c.out, "output file (overrides [output] file)");
    c.run->add_option("--restart", c.restart, "continue from this checkpoint file");
    c.run->add_flag("--quiet", c.quiet, "print nothing but errors");
    c.run->add_option("--log", c.log, "write a machine-readable log (JSON lines) to this file");
    addSetOption(c.run, c);
    c.check = app.add_subcommand("check", "validate a scene and print its derived numbers");
    c.check->add_option("scene", c.scene, "scene file (TOML)")->required();
    addSetOption(c.check, c);
    c.bench = app.add_subcommand("bench", "time a scene's step loop (outputs off) and print one line per run");
    c.bench->add_option("scene", c.scene, "scene file (TOML)")->required();
    c.bench->add_option("--threads", c.threads, "worker threads (default: all cores)");
    c.bench->add_option("--steps", c.steps, "steps to time (default: the scene's stages)");
    c.bench->add_option("--repeat", c.repeat, "runs, each from the initial state")->check(CLI::Range(1, 1000));
    addSetOption(c.bench, c);
    c.bench->add_option("--output", c.benchOutput,
                        "write the scene's outputs and checkpoints to this file while timing (ns_output)");
}

void declareAnalyzeSweepInfo(CLI::App& app, CommandLine& c)
{
    // pellet-analyze, beside this executable, parses and checks the options (its --help lists them).
    c.analyze = app.add_subcommand("analyze", "bed height and wall loads of an output (docs/analysis.md)");
    c.analyze->prefix_command()->allow_extras()->set_help_flag();
    c.sweepCmd = app.add_subcommand("sweep", "run every case of a sweep file, resumable (docs/sweeps.md)");
    c.sweepCmd->add_option("sweep", c.sweep.file, "sweep file (TOML)")->required();
    c.sweepCmd->add_option("--out", c.sweep.out, "the sweep's folder: a folder per case, results.csv")->required();
    c.sweepCmd->add_option("--jobs", c.sweep.jobs, "cases run at once (on each MPI rank)")->check(CLI::Range(1, 4096));
    c.sweepCmd->add_flag("--dry-run", c.sweep.dryRun, "print the cases and the estimated CPU hours; run nothing");
    c.sweepCmd->add_flag("--no-plots", c.noPlots, "skip the sweep file's [[plot]] pictures");
    c.info = app.add_subcommand("info", "version and registered plugins");
    c.info->add_flag("--markdown", c.markdown, "print the TOML reference as Markdown");
    c.info->add_flag("--sweep", c.sweepKeys, "the sweep file's keys instead of the scene's");
}

/// Runs the parsed subcommand; errors propagate to main, which maps them to exit codes.
int dispatch(CommandLine& c)
{
    if (*c.info) {
        cli::printInfo(c.markdown, c.sweepKeys);
        return 0;
    }
    if (*c.sweepCmd) {
        c.sweep.plots = !c.noPlots;
        return cli::sweep(c.sweep);
    }
    if (c.threads == 0) c.threads = std::size_t(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, c.threads);
    if (*c.check) return check(c.scene, overridesOf(c.sets));
    if (*c.bench) return bench(c.scene, c.threads, c.steps, c.repeat, c.benchOutput, overridesOf(c.sets));
    if (*c.analyze) return runAnalyzer(c.analyze->remaining());
    return run(c.scene, c.out, c.restart, c.quiet, c.log, c.threads, overridesOf(c.sets));
}

} // namespace

int main(int argc, char** argv)
{
    // HDF5 closes its files at exit, and crashes there on a file whose close failed (a full
    // disk): pellet closes every file it writes itself and checks it, so that clean-up is off.
    H5dont_atexit();
    // Over a file-size limit (ulimit -f) a write fails with EFBIG, reported like a full disk,
    // instead of the signal killing the run without a word.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App app{"pellet: a CPU-only discrete element method engine"};
    app.require_subcommand(1);
    CommandLine c;
    declareRunCheckBench(app, c);
    declareAnalyzeSweepInfo(app, c);
    if (const auto code = pellet::cli::parseArguments(app, argc, argv)) return *code;
    try {
        return dispatch(c);
    } catch (const SceneError& e) {
        std::cerr << "error: " << e.what() << std::endl;
        return kExitBadInput;
    } catch (const SetupError& e) {
        std::cerr << "error: " << c.scene << ": " << e.what() << std::endl;
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << std::endl;
        return 1;
    }
}
