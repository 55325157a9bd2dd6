#pragma once
/// @file regime.hpp
/// The structure index chi and the regime classifier (docs/analysis.md, "Structure index and
/// regimes").
///
/// Over the final window of snapshots:
/// - mobility m_k: the fraction of particles that moved more than 0.1 d between snapshots k-1
///   and k; M = mean of m_k;
/// - caged fraction f: the fraction of all particles that stay in the wall layer (centre within
///   the shell tolerance of r = R - d/2) in every snapshot of the window and never move more than
///   0.1 d between snapshots; chi = 1 - f (1: no particle caged in a static shell, as in a
///   fluidized bed; 0: every particle caged, a complete crystal-like shell);
/// - hollowness: the fraction of particles that are not in the core (centre farther than d
///   inside r = R - d/2), at the last snapshot.

#include "pellet/analysis/output_file.hpp"

#include <string>
#include <vector>

namespace pellet::analysis {

struct RegimeInputs {
    double shellTolerance = 0.0; ///< [m]; 0: a quarter of the mean diameter
};

struct Regime {
    double structureIndex = 1.0; ///< chi
    double cagedFraction = 0.0;
    double mobility = 0.0; ///< M
    double mobilityMin = 0.0, mobilityMax = 0.0;
    double hollowness = 0.0;
    double heightRise = 0.0; ///< top_fraction bed height, last minus first of the window [m]
    std::string name;        ///< fixed bed, fluidized, metastable, crystal-like shell, entrained
    std::string reason;
};

/// Classifies the snapshots (in time order, at least two) of one run's final window.
Regime classify(const std::vector<Snapshot>& window, const WallInfo& cylinder, double bottom,
                const RegimeInputs& in = {});

} // namespace pellet::analysis
