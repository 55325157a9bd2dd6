#pragma once
// Where a fluid model meets the particles (docs/ARCHITECTURE.md, "One fluid step"): a 3D model
// reads the particles' drag per cell and returns its pressure gradient and viscous stress per
// cell; a layered model (plug, axial) reads the drag as layer totals and returns fields uniform
// over each layer, which the coupling then filters in 1D (exact for such fields, and far cheaper
// than the 3D filter). Each model names its layout; the coupling asks it, never the model's kind.
#include "interpolate.hpp"
#include "model.hpp"
#include "void_fraction.hpp"

#include <span>
#include <vector>

namespace pellet::fluid {

class ExchangeLayout {
public:
    virtual ~ExchangeLayout() = default;
    /// The particles' mean drag over the last interval, spread with the deposit's weights and
    /// filter into `spread`, which `exchange` then shows the model.
    virtual void spreadDrag(VoidFraction& voids, std::span<const Vec3> perParticle, std::vector<Vec3>& spread,
                            ExchangeState& exchange) const = 0;
    /// A model's field as the particles sample it: through the transposed filter, so that the
    /// particles' share of a force and the fluid's add up.
    virtual void prepareSampling(VoidFraction& voids, const Grid& grid, const std::vector<Vec3>& field,
                                 std::vector<Vec3>& sampled) const = 0;
    /// The number of values of a sampled field.
    virtual std::size_t sampledSize(const Grid& grid) const = 0;
    /// A sampled field at a particle's interpolation stencil.
    virtual Vec3 sample(const Stencil& s, const std::vector<Vec3>& sampled, const Grid& grid) const = 0;
};

/// Per cell (the 3D models).
const ExchangeLayout& cellExchange();
/// Per axial layer (the layered models).
const ExchangeLayout& layerExchange();

} // namespace pellet::fluid
