#pragma once
// `pellet analyze` (the executable pellet-analyze, which `pellet analyze` runs): the analyses of one
// output, printed and written next to it (docs/analysis.md).

#include <string>

namespace pellet::cli {

struct AnalyzeOptions {
    std::string path;    ///< a complete pellet output (HDF5)
    double window = 2.0; ///< average over the last this many seconds [s]
    std::string heightDefinition = "top_fraction:0.05";
    double gravity = 9.81;       ///< |g| for the weight of the bed [m/s^2]
    double fluidDensity = 0.0;   ///< for the buoyant weight [kg/m^3]
    double shellTolerance = 0.0; ///< shell layer half-width [m]; 0: d/4
    bool plots = false;          ///< also write the pictures
    bool partial = false;        ///< also a run that pellet closed after an interruption or failure
};

/// Writes OUTPUT.analysis.json, OUTPUT.analysis.md and OUTPUT.analysis.csv (and the pictures with `plots`); returns
/// the exit code. Throws pellet::analysis::AnalysisError for a file that is not a whole output.
int analyze(const AnalyzeOptions& options);

} // namespace pellet::cli
