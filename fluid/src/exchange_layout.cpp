#include "exchange_layout.hpp"

namespace pellet::fluid {

namespace {

class CellExchange final : public ExchangeLayout {
public:
    void spreadDrag(VoidFraction& voids, std::span<const Vec3> perParticle, std::vector<Vec3>& spread,
                    ExchangeState& exchange) const override
    {
        voids.spread(perParticle, spread);
        exchange.dragOnParticles = &spread;
    }
    void prepareSampling(VoidFraction& voids, const Grid&, const std::vector<Vec3>& field,
                         std::vector<Vec3>& sampled) const override
    {
        sampled = field;
        voids.adjoint(sampled);
    }
    std::size_t sampledSize(const Grid& grid) const override { return grid.size(); }
    Vec3 sample(const Stencil& s, const std::vector<Vec3>& sampled, const Grid&) const override
    {
        return fluid::sample(s, sampled);
    }
};

class LayerExchange final : public ExchangeLayout {
public:
    void spreadDrag(VoidFraction& voids, std::span<const Vec3> perParticle, std::vector<Vec3>& spread,
                    ExchangeState& exchange) const override
    {
        voids.spreadLayers(perParticle, spread);
        exchange.dragOnLayers = &spread;
    }
    void prepareSampling(VoidFraction& voids, const Grid& grid, const std::vector<Vec3>& field,
                         std::vector<Vec3>& sampled) const override
    {
        // The field is uniform over each layer: one value a layer, filtered in 1D.
        const std::size_t perLayer = grid.cellsPerLayer(), layers = std::size_t(grid.layers());
        sampled.resize(layers);
        for (std::size_t l = 0; l < layers; ++l) sampled[l] = field[l * perLayer];
        voids.adjointLayers(sampled);
    }
    std::size_t sampledSize(const Grid& grid) const override { return std::size_t(grid.layers()); }
    Vec3 sample(const Stencil& s, const std::vector<Vec3>& sampled, const Grid& grid) const override
    {
        return sampleByLayer(s, sampled, grid.cellsPerLayer());
    }
};

} // namespace

const ExchangeLayout& cellExchange()
{
    static const CellExchange layout;
    return layout;
}

const ExchangeLayout& layerExchange()
{
    static const LayerExchange layout;
    return layout;
}

} // namespace pellet::fluid
