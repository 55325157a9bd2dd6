#pragma once
/// @file periodic.hpp
/// Periodic boundaries: along the flagged axes the box [low, high) repeats without end, and a
/// separation is taken to the nearest image. Positions are wrapped into the box at each
/// neighbour-list build (between builds they may stray by less than half the skin).

#include "pellet/engine/vec3.hpp"

#include <array>
#include <cmath>

namespace pellet {

struct Periodic {
    std::array<bool, 3> axis{};
    Vec3 low, high;

    bool any() const { return axis[0] || axis[1] || axis[2]; }
    double length(int k) const { return high[k] - low[k]; }
    /// The separation a - b to the nearest image of b.
    Vec3 image(Vec3 d) const
    {
        for (int k = 0; k < 3; ++k)
            if (axis[std::size_t(k)]) d[k] -= length(k) * std::nearbyint(d[k] / length(k));
        return d;
    }
    /// x moved into the box along the periodic axes.
    Vec3 wrap(Vec3 x) const
    {
        for (int k = 0; k < 3; ++k)
            if (axis[std::size_t(k)]) {
                x[k] -= length(k) * std::floor((x[k] - low[k]) / length(k));
                if (x[k] >= high[k]) x[k] = low[k]; // round-off at the upper face
            }
        return x;
    }
};

} // namespace pellet
