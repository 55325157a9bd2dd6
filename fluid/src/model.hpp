#pragma once
// The interface between the coupling and a fluid model (docs/fluid.md, "Fluid models").
// The coupling owns the grid, the void fraction and the exchange; a model turns them into
// the cell fields the particles feel.
#include "pellet/engine/vec3.hpp"
#include "pellet/fluid/grid.hpp"

#include <memory>
#include <string>
#include <vector>

namespace pellet::fluid {

/// Fluid properties and the inflow, shared by every model.
struct FluidProperties {
    double density = 1000.0;   ///< [kg/m^3]
    double viscosity = 1e-3;   ///< dynamic [Pa s]
    Vec3 gravity{0, 0, -9.81}; ///< [m/s^2]
    double inletVelocity = 0;  ///< superficial velocity U reached after the ramp [m/s]
    double startTime = 0;      ///< the inflow starts here [s]
    double rampTime = 0;       ///< and rises linearly to U over this time [s]
    double superficialVelocity(double t) const;
};

/// Per-cell fields the particles see.
struct CellFields {
    std::vector<Vec3> velocity;         ///< interstitial fluid velocity [m/s]
    std::vector<Vec3> pressureGradient; ///< grad p, hydrostatic part included [Pa/m]
    std::vector<Vec3> viscousStress;    ///< div tau, the deviatoric stress divergence [N/m^3]
};

/// What the coupling hands a model each fluid step.
struct ExchangeState {
    const std::vector<double>* voidFraction = nullptr; ///< per cell
    const std::vector<Vec3>* dragOnParticles =
        nullptr; ///< mean drag the fluid gave the particles in each cell over the last interval [N]
};

/// Diagnostics a model reports after each step.
struct ModelReport {
    double pressureDrop = 0.0;        ///< p(inlet) - p(outlet) minus the hydrostatic part [Pa]
    double superficialVelocity = 0.0; ///< at the inlet [m/s]
    int iterations = 0;               ///< linear or nonlinear iterations of the step
};

class FluidModel {
public:
    virtual ~FluidModel() = default;
    virtual std::string name() const = 0;
    /// Sets the fields at time t (fluid at rest or the initial inflow).
    virtual void initialize(const Grid& grid, const FluidProperties& fluid, double t, CellFields& fields) = 0;
    /// Advances the fluid from t to t + dt.
    virtual ModelReport advance(const Grid& grid, const FluidProperties& fluid, double t, double dt,
                                const ExchangeState& exchange, CellFields& fields) = 0;
};

/// The plug model: U(t)/eps per cell along the axis, pressure gradient from each axial
/// layer's momentum balance; no field solve.
std::unique_ptr<FluidModel> makePlugModel();

} // namespace pellet::fluid
