#pragma once
// The standard k-epsilon eddy-viscosity model (Launder & Spalding 1974) in volume-averaged form,
// for the volume_averaged fluid model (docs/fluid.md, "Turbulence"). With alpha the void
// fraction and F the face volume fluxes of alpha u:
//   d(alpha k)/dt + div(F k) = div(alpha (nu + nu_t/sigma_k) grad k) + alpha (G - e)
//   d(alpha e)/dt + div(F e) = div(alpha (nu + nu_t/sigma_e) grad e) + alpha (C1 G e/k - C2 e^2/k)
//   nu_t = C_mu k^2 / e,   G = 2 nu_t S:S.
// Advanced once per fluid step after the projection, either by explicit sub-steps (upwind
// advection, diffusion, production; the sinks implicit, which keeps k and e positive; the steps
// limited by the advective and diffusive Courant numbers) or, with `implicitTransport`, by one
// backward-Euler step with advection, diffusion and the sinks implicit (one M-matrix system
// per field, solved by BiCGStab; positive for any step). Walls:
// equilibrium wall functions (the log law gives u_tau in each wall cell, k and e follow).
#include "../model.hpp"
#include "stencil_solver.hpp"

#include <array>
#include <vector>

namespace pellet::fluid {

struct KEpsilonSettings {
    double inletIntensity = 0.05;   ///< I: k_in = 1.5 (I U)^2
    double inletLength = 0.0;       ///< l: e_in = C_mu^(3/4) k_in^(3/2) / l [m]; 0: 0.07 D_h
    double initialK = -1.0;         ///< [m^2/s^2]; < 0: the inlet's value
    double initialEpsilon = -1.0;   ///< [m^2/s^3]; < 0: the inlet's value
    bool implicitTransport = false; ///< one backward-Euler step per fluid step (else explicit sub-steps)
};

class KEpsilon {
public:
    static constexpr double Cmu = 0.09, C1 = 1.44, C2 = 1.92, sigmaK = 1.0, sigmaE = 1.3;
    static constexpr double kappa = 0.41, E = 9.8; ///< log law u+ = ln(E y+)/kappa

    KEpsilon(const Grid& grid, const KEpsilonSettings& settings, double hydraulicDiameter);
    void initialize(const FluidProperties& fluid, double t);
    /// Advances k and e over dt with the cell velocities u, the face fluxes of alpha u (through
    /// +x, +y, +z faces, as the model keeps them) and the void fraction at the step's end and start.
    void advance(const FluidProperties& fluid, double t, double dt, const std::vector<Vec3>& u,
                 const std::vector<std::array<double, 3>>& flux, const std::vector<double>& alpha,
                 const std::vector<double>& alphaOld);

    const std::vector<double>& eddyViscosity() const { return mNut; } ///< nu_t per cell [m^2/s]
    /// Kinematic wall conductance per cell [m/s]: the wall's shear is -g |A_w| u (u_tau^2 / |u_P|).
    const std::vector<double>& wallConductance() const { return mWall; }
    const std::vector<double>& k() const { return mK; }
    const std::vector<double>& epsilon() const { return mE; }
    /// k, e, nu_t and the wall conductance: what a checkpoint carries.
    std::array<std::vector<double>*, 4> state() { return {&mK, &mE, &mNut, &mWall}; }

private:
    double inletK(const FluidProperties& fluid, double t) const;
    double inletEpsilon(const FluidProperties& fluid, double t) const;
    void updateWalls(const FluidProperties& fluid, const std::vector<Vec3>& u);
    void advanceExplicit(const FluidProperties& fluid, double t, double dt, const std::vector<Vec3>& u,
                         const std::vector<std::array<double, 3>>& flux, const std::vector<double>& alpha,
                         const std::vector<double>& alphaOld);
    void advanceImplicit(const FluidProperties& fluid, double t, double dt, const std::vector<Vec3>& u,
                         const std::vector<std::array<double, 3>>& flux, const std::vector<double>& alpha,
                         const std::vector<double>& alphaOld);
    void updateViscosity();
    /// 2 S:S of cell c from central differences of u.
    double strainRate2(const std::vector<Vec3>& u, std::size_t c) const;

    const Grid& mGrid;
    KEpsilonSettings mSettings;
    double mLength;
    std::vector<double> mK, mE, mNut, mWall;
    std::vector<char> mWallCell;
    StencilMatrix mA; ///< implicitTransport: the system of one field
    std::vector<double> mB, mProduction, mKOld, mEOld;
    BiCGStabWork<double> mWork;
};

} // namespace pellet::fluid
