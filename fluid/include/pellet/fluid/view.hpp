#pragma once
/// @file view.hpp
/// Read access to a running fluid plugin's grid and cell fields (for tests, probes and field
/// outputs): dynamic_cast a World's plugin to FluidView.
#include "pellet/engine/vec3.hpp"
#include "pellet/fluid/grid.hpp"

#include <vector>

namespace pellet::fluid {

class FluidView {
public:
    virtual ~FluidView() = default;
    virtual const Grid& grid() const = 0;
    virtual const std::vector<double>& voidFraction() const = 0;
    virtual const std::vector<Vec3>& velocity() const = 0;         ///< interstitial [m/s]
    virtual const std::vector<Vec3>& pressureGradient() const = 0; ///< [Pa/m]
};

} // namespace pellet::fluid
