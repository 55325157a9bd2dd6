#pragma once
// `pellet sweep`: every case of a sweep file run as its own `pellet run` in its own folder,
// K at once or spread over MPI ranks, resumable, with one table of results (docs/sweeps.md).

#include <string>

namespace pellet::cli {

struct SweepOptions {
    std::string file;    ///< the sweep file (TOML)
    std::string out;     ///< the sweep's folder
    int jobs = 1;        ///< cases run at once (on each MPI rank)
    bool dryRun = false; ///< list the cases and the estimated CPU hours, run nothing
    bool plots = true;   ///< the sweep file's [[plot]] pictures at the end
};

/// Returns the exit code: 0 every case done, 3 some failed (the others' results written),
/// 130 interrupted (the finished cases kept). Throws SceneError for a bad sweep file or case.
int sweep(const SweepOptions& options);

} // namespace pellet::cli
