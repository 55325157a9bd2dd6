#pragma once
/// @file shell.hpp
/// The crystal-like shell on the pipe wall (docs/analysis.md): shell particles unwrapped to the
/// plane (arc length s = r_shell theta, height z), periodic in theta; their Delaunay neighbours
/// (the Voronoi tessellation's adjacency, from CGAL's Delaunay triangulation of the points and
/// their images one period to either side, so the seam is invisible); per particle the coordination, the angles between
/// neighbouring bonds and the hexatic order psi6; per snapshot the fractions of 5, 6 and 7 neighbours and the defect
/// density. Particles within one mean diameter of the shell's lowest or highest centre are edge
/// cells: tessellated, but left out of every statistic (their neighbours are cut off).

#include "pellet/analysis/output_file.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace pellet::analysis {

struct ShellPoints {
    double period = 0.0;      ///< 2 pi r_shell [m]
    double shellRadius = 0.0; ///< r_shell = R - d/2 [m]
    double meanDiameter = 0.0;
    std::vector<std::array<double, 2>> point; ///< (s, z), s in [0, period)
    std::vector<std::uint32_t> id;            ///< particle ids
};

/// The particles whose centres lie within `tolerance` [m] of r = R - d/2 from the axis of the
/// cylinder wall (the mean diameter d of the snapshot), unwrapped; the axis must be vertical.
ShellPoints unwrapShell(const Snapshot& s, const WallInfo& cylinder, double tolerance);

struct ShellCell {
    std::vector<std::uint32_t> neighbors;    ///< indices into the shell points
    std::vector<double> bondAngles;          ///< angles between consecutive bonds, sorted by direction [rad]
    double psi6 = 0.0;                       ///< |mean exp(6 i phi)| over the bonds
    std::vector<std::array<double, 2>> cell; ///< Voronoi polygon, relative to the point
    bool edge = false;
};

struct ShellStatistics {
    std::size_t cells = 0; ///< interior (non-edge) cells
    double fraction5 = 0.0, fraction6 = 0.0, fraction7 = 0.0, fractionOther = 0.0;
    double meanCoordination = 0.0, coordinationStd = 0.0;
    double meanPsi6 = 0.0;
    double defectDensity = 0.0; ///< interior cells with other than 6 neighbours per unit area [1/m^2]
};

struct ShellTessellation {
    std::vector<ShellCell> cells;
    ShellStatistics stats;
};

/// Delaunay neighbours of points periodic in x (period) and free in z.
ShellTessellation tessellate(const ShellPoints& shell);

/// The Delaunay adjacency (CGAL) of points in [0, px) x R, periodic in x: neighbours of each point.
std::vector<std::vector<std::uint32_t>> periodicDelaunay(const std::vector<std::array<double, 2>>& points, double px);

} // namespace pellet::analysis
