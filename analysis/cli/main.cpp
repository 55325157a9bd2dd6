// pellet-analyze: the analyses of one pellet output (docs/analysis.md). `pellet analyze ARGS`
// runs it with ARGS. Exit codes: 0 done, 2 bad input (an option out of range, a file that is
// not a whole pellet output), 1 anything else.
#include "analyze.hpp"

#include "pellet/analysis/output_file.hpp"

#include "command_line.hpp"

#include <iostream>

namespace {

using pellet::cli::kExitBadInput;

void declareOptions(CLI::App& app, pellet::cli::AnalyzeOptions& o)
{
    app.add_option("output", o.path, "a pellet output file (HDF5)")->required();
    app.add_option("--window", o.window, "average over the last this many seconds [s]")
        ->check(
            [](const std::string& text) -> std::string {
                double v = 0.0;
                return CLI::detail::lexical_cast(text, v) && v > 0.0 && v < 1e9
                           ? ""
                           : "the window is " + text + " s; it must be a positive number of seconds below 1e9";
            },
            "SECONDS");
    app.add_option("--height", o.heightDefinition, "bed height: max_top, top_fraction:F or quantile:Q")
        ->capture_default_str();
    app.add_option("--gravity", o.gravity, "|g| for the weight of the bed [m/s^2]")->capture_default_str();
    app.add_option("--fluid-density", o.fluidDensity, "for the buoyant weight of the bed [kg/m^3] (default 0: dry)")
        ->check(CLI::Range(0.0, 1e5));
    app.add_option("--shell-tolerance", o.shellTolerance, "shell layer half-width [m] (default: d/4)");
    app.add_flag("--plots", o.plots, "also write the pictures (PNG, matplotlib)");
    app.add_flag("--partial", o.partial,
                 "also analyse a run that did not complete but that pellet closed (interrupted or failed), up to "
                 "its last snapshot");
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"pellet analyze: bed height, wall loads and the bed's structure of one output (docs/analysis.md)",
                 "pellet analyze"};
    pellet::cli::AnalyzeOptions options;
    declareOptions(app, options);
    if (const auto code = pellet::cli::parseArguments(app, argc, argv)) return *code;
    try {
        return pellet::cli::analyze(options);
    } catch (const pellet::analysis::AnalysisError& e) {
        std::cerr << "error: " << e.what() << std::endl;
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << std::endl;
        return 1;
    }
}
