// The coupling's exchange layouts (fluid/src/exchange_layout.hpp): the layer layout must give the
// layered models what the cell layout gives the 3D model, summed over each layer: the same drag
// per layer, and for a field uniform over each layer the same value at every particle.
#include "exchange_layout.hpp"
#include "interpolate.hpp"
#include "void_fraction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace pellet;
using namespace pellet::fluid;

TEST(ExchangeLayout, TheLayerLayoutGivesTheCellLayoutsLayerTotalsAndSamples)
{
    Region pipe;
    pipe.shape = Region::Shape::Cylinder;
    pipe.radius = 0.0127, pipe.zMin = 0.0, pipe.zMax = 0.12;
    const Grid g(pipe, 2.94e-3);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vec3> position, force;
    std::vector<double> radius;
    for (int k = 0; k < 60; ++k) {
        const double r = 2.94e-3, rho = (0.0127 - r) * std::sqrt(u(rng)), phi = 6.283185307 * u(rng);
        position.push_back({rho * std::cos(phi), rho * std::sin(phi), r + 0.05 * u(rng)});
        radius.push_back(r);
        force.push_back({1e-3 * std::sin(double(k)), 2e-3 * std::cos(double(k)), 1e-3 + 1e-4 * double(k)});
    }
    VoidSettings s;
    s.filterLength = 5.88e-3;
    VoidFraction voids(g, s);
    voids.map(position, radius);

    std::vector<Vec3> perCell, perLayer;
    ExchangeState cells, layers;
    cellExchange().spreadDrag(voids, force, perCell, cells);
    layerExchange().spreadDrag(voids, force, perLayer, layers);
    EXPECT_EQ(cells.dragOnParticles, &perCell);
    EXPECT_EQ(cells.dragOnLayers, nullptr);
    EXPECT_EQ(layers.dragOnLayers, &perLayer);
    EXPECT_EQ(layers.dragOnParticles, nullptr);
    ASSERT_EQ(perLayer.size(), std::size_t(g.layers()));
    std::vector<Vec3> sums(perLayer.size());
    for (std::size_t c = 0; c < perCell.size(); ++c) sums[std::size_t(g.layer(c))] += perCell[c];
    Vec3 total, totalLayers;
    for (std::size_t l = 0; l < sums.size(); ++l) {
        total += sums[l], totalLayers += perLayer[l];
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(sums[l][d], perLayer[l][d], 1e-12);
    }
    Vec3 forces;
    for (const Vec3& f : force) forces += f;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(totalLayers[d], forces[d], 1e-14); // the drag is conserved

    // A pressure gradient varying along z only: sampled per cell and per layer, the same.
    std::vector<Vec3> field(g.size()), sampledCells, sampledLayers;
    for (std::size_t c = 0; c < field.size(); ++c) {
        const double l = double(g.layer(c));
        field[c] = {0.1 * l, std::cos(0.3 * l), l > 20 ? 1e4 : -9810.0};
    }
    cellExchange().prepareSampling(voids, g, field, sampledCells);
    layerExchange().prepareSampling(voids, g, field, sampledLayers);
    EXPECT_EQ(sampledCells.size(), cellExchange().sampledSize(g));
    EXPECT_EQ(sampledLayers.size(), layerExchange().sampledSize(g));
    for (const Vec3& x : position) {
        const Stencil st = trilinear(g, x);
        const Vec3 a = cellExchange().sample(st, sampledCells, g), b = layerExchange().sample(st, sampledLayers, g);
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(a[d], b[d], 1e-8 * 1e4);
    }
}
