#pragma once
/// @file placement.hpp
/// The deepest overlaps of the initial placement, between particles and with the walls: a
/// scene that starts with spheres inside each other or inside a wall fails at its first steps
/// (or flies apart), and its time step is not the cause.

#include "pellet/engine/world.hpp"

#include <cstddef>
#include <string>

namespace pellet {

struct InitialOverlaps {
    double pairRatio = 0.0; ///< the deepest particle-particle overlap / the smaller diameter
    std::size_t pairA = 0, pairB = 0;
    double pairSpeed = 0.0; ///< the speed at which that pair would part [m/s]
    double wallRatio = 0.0; ///< the deepest particle-wall overlap / the diameter
    std::size_t wallParticle = 0, wall = 0;
    double wallSpeed = 0.0; ///< the speed at which it would leave the wall [m/s]
};

/// Over every pair (a hash of cells of the largest diameter) and every particle-wall contact.
InitialOverlaps initialOverlaps(const World& w);

/// A line for the deepest overlaps above `threshold` (of the diameter), or "".
std::string describeOverlaps(const World& w, const InitialOverlaps& o, double threshold);

} // namespace pellet
