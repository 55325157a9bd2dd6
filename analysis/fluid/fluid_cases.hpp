#pragma once
// Coupled runs of the reference bed with one setting changed: the minimum-fluidization sweep
// and the stability table of docs/fluid-verification.md (pellet-fluid-report), and the tests
// that assert on the same runs.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pellet::fluidcases {

/// One variant of scenarios/cases/fluidized_bed.toml: a short protocol (settle, ramp, hold).
struct BedVariant {
    std::string label;
    double inletVelocity = 0.132;  ///< [m/s]
    double cellSize = 2.94e-3;     ///< [m]
    double particleDensity = 2330; ///< [kg/m^3]
    int couplingInterval = 50;
    std::string model = "plug";
    std::string deposit = "divided";
    std::string forceUpdate = "every_step";
    bool overlap = false; ///< the fluid step solved while the DEM advances the next interval
    long seed = 20261212; ///< of the random insertion
    std::string drag = "gidaspow";
    double filterLength = 0.0;                   ///< [m], 0: the default (one diameter)
    double settle = 0.6, ramp = 0.3, hold = 1.5; ///< [s]
    double averageOver = 1.0;                    ///< the last this many seconds [s]
    /// Further [fluid] keys and their TOML values (the model's own settings).
    std::vector<std::pair<std::string, std::string>> fluidKeys;
};

struct BedResult {
    bool completed = false;
    std::string failure;        ///< the run's diagnosis when it failed
    double pressureRatio = 0.0; ///< mean dp A / W' over the window
    double height = 0.0;        ///< mean max(z + r) [m]
    double heightSpread = 0.0;  ///< its standard deviation over the window [m]
    double minVoidFraction = 1.0;
    double maxClippedCells = 0.0;
    double maxOverlapRatio = 0.0;
    double bottomSupport = 0.0;       ///< mean load on the bottom plane / W'
    double maxExchangeMismatch = 0.0; ///< max |cells' drag - particles' drag| / |particles' drag|, every step
    double maxContinuityResidual = 0.0;
    std::size_t aboveOutlet = 0; ///< particles within a diameter of the outlet screen at the end (entrained)
    double wallSeconds = 0.0;
    double simulated = 0.0;
    /// Mean void fraction of the bed, 1 - N V_p / (A H) with H the mean max(z + r).
    double bedVoidFraction = 0.0;
    std::uint64_t stateHash = 0; ///< of the particles at the end
};

BedResult runBed(const BedVariant& v);

/// U_mf from a dp(U) curve: Ergun's form a U + b U^2 fitted to the points below 0.8 W'/A,
/// intersected with the plateau dp A/W' = 1. Empty when there are too few points below.
std::optional<double> minimumFluidization(const std::vector<double>& U, const std::vector<double>& ratio);

} // namespace pellet::fluidcases
