#pragma once
// The one-row summary of `pellet analyze` (OUTPUT.analysis.csv), which a sweep's results.csv
// repeats per case: the contract between the analysis and the sweeps.

#include <string>
#include <vector>

namespace pellet::cli {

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

} // namespace pellet::cli
