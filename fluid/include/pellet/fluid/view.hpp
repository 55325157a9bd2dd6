#pragma once
/// @file view.hpp
/// Read access to a running fluid plugin's grid and cell fields (for tests, probes and field
/// outputs): dynamic_cast a World's plugin to FluidView.
#include "pellet/engine/vec3.hpp"
#include "pellet/fluid/grid.hpp"

#include <cstdint>
#include <vector>

namespace pellet::fluid {

/// Wall seconds of the coupling's phases since the start, and what they worked on.
struct FluidTimings {
    double deposit = 0, filter = 0, exchange = 0, interpolation = 0;
    double model = 0, predictor = 0, pressure = 0, turbulence = 0; ///< the model's whole step, and its parts
    std::uint64_t fluidSteps = 0, demSteps = 0;
    std::uint64_t predictorEvaluations = 0, pressureIterations = 0; ///< summed over the fluid steps
    std::size_t cells = 0, particles = 0;
};

class FluidView {
public:
    virtual FluidTimings timings() const = 0;
    virtual ~FluidView() = default;
    virtual const Grid& grid() const = 0;
    virtual const std::vector<double>& voidFraction() const = 0;
    virtual const std::vector<Vec3>& velocity() const = 0;         ///< interstitial [m/s]
    virtual const std::vector<Vec3>& pressureGradient() const = 0; ///< [Pa/m]
};

} // namespace pellet::fluid
