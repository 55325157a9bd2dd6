#pragma once
// `pellet analyze`: the analyses of one output, printed and written next to it (docs/analysis.md).

#include <string>
#include <vector>

namespace pellet::cli {

struct AnalyzeOptions {
    std::string path;    ///< a complete pellet output (HDF5)
    double window = 2.0; ///< average over the last this many seconds [s]
    std::string heightDefinition = "top_fraction:0.05";
    double gravity = 9.81;       ///< |g| for the weight of the bed [m/s^2]
    double fluidDensity = 0.0;   ///< for the buoyant weight [kg/m^3]
    double shellTolerance = 0.0; ///< shell layer half-width [m]; 0: d/4
    bool plots = false;          ///< also write the pictures
};

/// The columns of an analysis's one-row summary (OUTPUT.analysis.csv and the JSON's "summary";
/// a sweep's results.csv): H and H_std the bed height's mean and std over the window [m],
/// dp_over_weight the fluid's dp A / W', support_over_weight (F_zb + F_zw) / W', the wall loads
/// [N], chi the structure index, regime its name, psi6 and shell_six the shell's mean psi6 and
/// its six-neighbour fraction.
inline const std::vector<std::string>& summaryColumns()
{
    static const std::vector<std::string> columns{"H",    "H_std",  "dp_over_weight", "support_over_weight",
                                                  "F_zb", "F_nw",   "F_tw",           "F_zw",
                                                  "chi",  "regime", "psi6",           "shell_six"};
    return columns;
}

/// Writes OUTPUT.analysis.json, OUTPUT.analysis.md and OUTPUT.analysis.csv (and the pictures with `plots`); returns
/// the exit code. Throws pellet::analysis::AnalysisError for a file that is not a whole output.
int analyze(const AnalyzeOptions& options);

} // namespace pellet::cli
