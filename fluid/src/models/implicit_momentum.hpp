#pragma once
// The volume_averaged model's `predictor = "implicit_euler"`: the momentum over one fluid step
// in a single backward-Euler step with every term that depends on u implicit (docs/fluid.md,
// "volume_averaged"). With the face fluxes F of the last projection frozen, upwind advection is
// linear in u, so the step is one linear system per fluid step,
//   (eps_c/dt + r_c) u_c + (1/V_c) sum_f upwind(F_f) u - div(eps nu grad u)_c
//       = (eps_c/dt + r_c) u_c^n + s_c,
// with r_c the implicit drag's rate and s_c the explicit part (gravity, the frozen pressure
// gradient, the exchanged drag, the inflow). The same matrix holds for the three components.
// Its off-diagonals are all <= 0 and it is diagonally dominant wherever the fluxes balance,
// so the step is stable for any Courant number (the explicit advection of the ARK predictor is
// not), at first order in dt, as the fractional step already is.
#include "stencil_solver.hpp"
#include "viscous_stencil.hpp"

#include <array>
#include <vector>

namespace pellet::fluid {

/// What one backward-Euler momentum step needs, all at the step's end except the fluxes.
struct MomentumStep {
    const Grid& grid;
    const std::vector<double>& eps;
    const std::vector<std::array<double, 3>>& flux; ///< volume fluxes through +x, +y, +z [m^3/s]
    const ViscousStencil& viscous;                  ///< div(eps nu grad u)
    const std::vector<double>& dragRate;            ///< r_c [1/s]; empty: no implicit drag
    const std::vector<Vec3>& source;                ///< s_c without the inflow [m/s^2]
    double inflow;                                  ///< superficial inflow velocity [m/s]
    double dt;                                      ///< [s]
};

class ImplicitMomentum {
public:
    /// Solves for u (on entry u^n, also the initial guess), the residual reduced by tolerance;
    /// returns the iterations. Throws std::runtime_error if the solver fails.
    int solve(const MomentumStep& step, std::vector<Vec3>& u, double tolerance);

private:
    void assemble(const MomentumStep& step, const std::vector<Vec3>& u);

    StencilMatrix mA; ///< rows multiplied by V_c [m^3/s]
    std::vector<Vec3> mB;
    BiCGStabWork<Vec3> mWork;
};

} // namespace pellet::fluid
