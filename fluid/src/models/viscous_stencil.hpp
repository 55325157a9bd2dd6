#pragma once
// The volume_averaged model's viscous operator, div(eps nu grad u) or nu lap u, as coefficients
// over each cell's open volume. They change only with eps and nu_t, so the model rebuilds them
// once per fluid step, not in each product of a Krylov solver.
#include <array>
#include <cstdint>
#include <vector>

namespace pellet::fluid {

struct ViscousStencil {
    std::vector<std::array<double, 6>> face;            ///< a_f / V_c (0: no neighbour)
    std::vector<std::array<std::uint32_t, 6>> neighbor; ///< the cell itself where none
    std::vector<double> diag;                           ///< (sum_f a_f + a_inlet + a_wall) / V_c
    std::vector<double> inlet;                          ///< a_inlet / V_c (bottom cells, else 0)
};

} // namespace pellet::fluid
