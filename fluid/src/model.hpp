#pragma once
// The interface between the coupling and a fluid model (docs/fluid.md, "Fluid models").
// The coupling owns the grid, the void fraction and the exchange; a model turns them into
// the cell fields the particles feel.
#include "pellet/engine/plugin.hpp"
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
    /// Model A: the fluid feels -eps grad p and the particles -V_p grad p; model B (CFDEM's
    /// "B", Zhou et al. 2010's set II): the fluid -grad p, the particles the Archimedes force
    /// and a drag divided by eps (docs/fluid.md, "Model A and model B").
    enum class Formulation { A, B } formulation = Formulation::A;
    double superficialVelocity(double t) const;
};

class ExchangeLayout;
const ExchangeLayout& cellExchange();

/// Per-cell fields the particles see.
struct CellFields {
    std::vector<Vec3> velocity;                                  ///< interstitial fluid velocity [m/s]
    std::vector<Vec3> pressureGradient;                          ///< grad p, hydrostatic part included [Pa/m]
    std::vector<Vec3> viscousStress;                             ///< div tau, the deviatoric stress divergence [N/m^3]
    std::vector<double> turbulentKineticEnergy, dissipationRate; ///< k, e with k-epsilon (else empty)
};

/// What the coupling hands a model each fluid step.
struct ExchangeState {
    const std::vector<double>* voidFraction = nullptr;         ///< per cell, at the end of the step
    const std::vector<double>* previousVoidFraction = nullptr; ///< per cell, at its start
    /// The mean drag the fluid gave the particles over the last interval [N]: per cell, or for a
    /// layered model per axial layer (the other is null).
    const std::vector<Vec3>* dragOnParticles = nullptr;
    const std::vector<Vec3>* dragOnLayers = nullptr;
    /// 3D models: the particles' drag coefficients K per cell [kg/s], spread like the drag: the
    /// drag's rate of change with the fluid velocity, for an implicit drag in the predictor.
    const std::vector<double>* dragCoefficient = nullptr;
};

/// Diagnostics a model reports after each step.
struct ModelReport {
    double pressureDrop = 0.0;        ///< p(inlet) - p(outlet) minus the hydrostatic part [Pa]
    double superficialVelocity = 0.0; ///< at the inlet [m/s]
    int iterations = 0;               ///< linear or nonlinear iterations of the step
    double continuityResidual = 0.0;  ///< max |div(eps u) + d eps/dt| V_c over the inflow [-]
    double predictorSeconds = 0.0, pressureSeconds = 0.0, turbulenceSeconds = 0.0;
    int predictorSteps = 0, predictorEvaluations = 0,
        predictorLinearIterations = 0; ///< of this step (ARKStep counts are cumulative since the last ReInit)
};

class FluidModel {
public:
    virtual ~FluidModel() = default;
    virtual std::string name() const = 0;
    /// Where the model reads the exchanged drag and where the fields it returns for the
    /// particles live: per cell, or per axial layer for a layered model (exchange_layout.hpp).
    virtual const ExchangeLayout& exchangeLayout() const { return cellExchange(); }
    /// Whether the model uses ExchangeState::dragCoefficient (spreading it costs a 3D filter).
    virtual bool usesDragCoefficient() const { return false; }
    /// Whether the model solves FluidProperties::Formulation::B (else it refuses it at set-up).
    virtual bool solvesModelB() const { return false; }
    /// Sets the fields at time t (fluid at rest or the initial inflow).
    virtual void initialize(const Grid& grid, const FluidProperties& fluid, double t, CellFields& fields) = 0;
    /// The model's own state beyond the fields, for a checkpoint, and its restore (after
    /// initialize()): a restarted run then continues bitwise.
    virtual PluginState saveState() const { return {}; }
    virtual void restoreState(const PluginState& /*state*/) {}
    /// Advances the fluid from t to t + dt.
    virtual ModelReport advance(const Grid& grid, const FluidProperties& fluid, double t, double dt,
                                const ExchangeState& exchange, CellFields& fields) = 0;
};

/// The plug model: U(t)/eps per cell along the axis, pressure gradient from each axial
/// layer's momentum balance; no field solve.
std::unique_ptr<FluidModel> makePlugModel();

/// The axial model: area-averaged 1D continuity and momentum with artificial compressibility,
/// advanced by ARKStep (acoustic coupling implicit).
struct AxialSettings {
    double soundSpeed = 10.0; ///< artificial sound speed c [m/s]
    double gradDiv = -1.0;    ///< grad-div coefficient gamma [m^2/s]; < 0: 2 c L / pi
    double relativeTolerance = 1e-4;
    double absoluteTolerance = 1e-6;
    bool voidFractionRate = true;
    enum class WallFriction { Pipe, None } wallFriction = WallFriction::Pipe;
};
std::unique_ptr<FluidModel> makeAxialModel(const AxialSettings& settings);

/// The 3D volume-averaged incompressible equations (model A or B), fractional step: momentum
/// predictor by SUNDIALS ARKStep (IMEX: viscous terms implicit, GMRES matrix-free; advection,
/// pressure gradient, gravity and the exchanged drag explicit) or by one backward-Euler step
/// (everything that depends on u implicit, BiCGStab), then a variable-coefficient pressure
/// equation by preconditioned conjugate gradients (two-level or multigrid preconditioner). Collocated cells, face
/// fluxes with a Rhie-Chow correction.
struct VolumeAveragedSettings {
    double relativeTolerance = 1e-4;
    double absoluteTolerance = 1e-6; ///< [m/s]
    double pressureTolerance = 1e-9; ///< PCG residual relative to the right-hand side
    bool multigridPressure = false;  ///< PCG preconditioned by multigrid (else two levels)
    bool voidFractionRate = true;    ///< keep d eps/dt in the continuity equation
    /// ImexRk: ARKStep, advection explicit; ImplicitEuler: one backward-Euler step, all implicit.
    enum class Predictor { ImexRk, ImplicitEuler } predictor = Predictor::ImexRk;
    int order = 3;                                 ///< of the ARK method (2 to 5)
    int predictorSteps = 0;                        ///< fixed ARK steps per fluid step; 0: adaptive
    double gradDiv = 0.0;                          ///< grad-div coefficient gamma [m^2/s]; 0: off
    bool implicitDrag = false;                     ///< the drag's dependence on u implicit in the predictor
    bool kEpsilon = false;                         ///< the k-epsilon eddy viscosity (else laminar)
    double inletIntensity = 0.05;                  ///< k-epsilon: turbulence intensity of the inflow
    double inletLength = 0.0;                      ///< k-epsilon: its length scale [m]; 0: 0.07 D_h
    double initialK = -1.0, initialEpsilon = -1.0; ///< k-epsilon: initial fields; < 0: the inflow's
};
std::unique_ptr<FluidModel> makeVolumeAveragedModel(const VolumeAveragedSettings& settings);

} // namespace pellet::fluid
