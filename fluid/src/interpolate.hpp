#pragma once
// Trilinear interpolation of cell-centred fields to a point; cells outside the fluid region
// are left out and the remaining weights renormalised (docs/fluid.md, "Coupling").
#include "pellet/fluid/grid.hpp"

#include <array>
#include <cmath>

namespace pellet::fluid {

struct Stencil {
    std::array<std::int32_t, 8> cell{};
    std::array<double, 8> weight{};
    int count = 0;
};

inline Stencil trilinear(const Grid& g, const Vec3& x)
{
    const double h = g.cellSize();
    const Vec3 shifted = x - Vec3{0.5 * h, 0.5 * h, 0.5 * h};
    const auto q = g.cellOf(shifted);
    const Vec3 lo = g.cellLow(q);
    const double fx = (shifted.x - lo.x) / h, fy = (shifted.y - lo.y) / h, fz = (shifted.z - lo.z) / h;
    Stencil s;
    double sum = 0.0;
    for (int k = 0; k < 8; ++k) {
        const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
        const std::int32_t c = g.find(q[0] + dx, q[1] + dy, q[2] + dz);
        if (c < 0) continue;
        const double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy) * (dz ? fz : 1 - fz);
        s.cell[std::size_t(s.count)] = c;
        s.weight[std::size_t(s.count)] = w;
        ++s.count;
        sum += w;
    }
    if (sum > 0.0)
        for (int k = 0; k < s.count; ++k) s.weight[std::size_t(k)] /= sum;
    else {
        // Every neighbour is outside (a point in a corner cell): take its own cell.
        const std::int32_t c = g.cellAt(x);
        if (c >= 0) s = Stencil{{c}, {1.0}, 1};
    }
    return s;
}

/// The cell that holds x alone, as CFDEM's force models sample without their `interpolation`
/// switch; empty outside the fluid region.
inline Stencil centreCell(const Grid& g, const Vec3& x)
{
    const std::int32_t c = g.cellAt(x);
    return c < 0 ? Stencil{} : Stencil{{c}, {1.0}, 1};
}

template <class Field> auto sample(const Stencil& s, const Field& f)
{
    using T = std::decay_t<decltype(f[0])>;
    T out{};
    for (int k = 0; k < s.count; ++k) out += s.weight[std::size_t(k)] * f[std::size_t(s.cell[std::size_t(k)])];
    return out;
}

/// The same for a field uniform over each layer, given per layer (cells are stored layer by
/// layer): the same sum, without reading a per-cell copy.
template <class Field> auto sampleByLayer(const Stencil& s, const Field& perLayer, std::size_t cellsPerLayer)
{
    using T = std::decay_t<decltype(perLayer[0])>;
    T out{};
    for (int k = 0; k < s.count; ++k)
        out += s.weight[std::size_t(k)] * perLayer[std::size_t(s.cell[std::size_t(k)]) / cellsPerLayer];
    return out;
}

} // namespace pellet::fluid
