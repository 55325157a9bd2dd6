#pragma once
/// @file bed.hpp
/// Bed height and wall loads (docs/analysis.md).
///
/// Bed height, measured from the bottom plane (the first plane wall whose normal points up, or
/// z = 0), by one of three definitions:
/// - `max_top`: the top of the highest particle, max(z + r) (the research group's
///   post-processing code, as described in docs/study.md);
/// - `top_fraction` f: the mean of z + r over the highest fraction f of the particles (default
///   0.05), which a single particle thrown up does not move;
/// - `quantile` q: the height below which a fraction q of the particle centres lies.

#include "pellet/analysis/output_file.hpp"

#include <string>

namespace pellet::analysis {

struct BedHeightDefinition {
    enum Kind { MaxTop, TopFraction, Quantile } kind = TopFraction;
    double fraction = 0.05;                                    ///< f for TopFraction, q for Quantile
    static BedHeightDefinition parse(const std::string& text); ///< "max_top", "top_fraction:0.05", "quantile:0.9"
    std::string describe() const;
};

/// Height of the bottom: the point of the first upward plane wall, else 0.
double bottomLevel(const std::vector<WallInfo>& walls);
double bedHeight(const Snapshot& s, const BedHeightDefinition& d, double bottom);

struct MeanStd {
    double mean = 0.0, std = 0.0;
    std::size_t samples = 0;
};
MeanStd meanStd(const std::vector<double>& values);

/// The wall loads of the study (docs/study.md), as the support the walls
/// give the bed (minus the loads they receive): F_zb from the bottom plane; from the lateral
/// cylinder the total normal push F_nw, the tangential force F_tw (magnitude) and its vertical
/// part F_zw. Averaged over the samples with time >= from.
struct WallLoads {
    MeanStd bottomVertical, wallNormal, wallTangential, wallVertical;
};
WallLoads wallLoads(const OutputFile& f, double from);

} // namespace pellet::analysis
