// The plug model (docs/fluid.md, "Fluid models: plug"). The fluid crosses every axial layer
// with the inlet's superficial velocity U(t), interstitially U/eps in each cell. Each layer's
// steady momentum balance (model A, no advection, no wall shear) gives its pressure gradient:
//     0 = -eps_l dp/dz + eps_l rho_f g_z - f_l,   f_l = (drag on the layer's particles)/V_l,
// so dp/dz = rho_f g_z - f_l/eps_l, uniform over the layer.
#include "../exchange_layout.hpp"
#include "../model.hpp"

namespace pellet::fluid {

namespace {

class PlugModel final : public FluidModel {
public:
    std::string name() const override { return "plug"; }
    const ExchangeLayout& exchangeLayout() const override { return layerExchange(); }
    bool solvesModelB() const override { return true; }

    void initialize(const Grid& grid, const FluidProperties& fluid, double t, CellFields& fields) override
    {
        const std::vector<double> ones(grid.size(), 1.0);
        const std::vector<Vec3> none(std::size_t(grid.layers()));
        ExchangeState ex;
        ex.voidFraction = ex.previousVoidFraction = &ones;
        ex.dragOnLayers = &none;
        advance(grid, fluid, t, 0.0, ex, fields);
    }

    ModelReport advance(const Grid& grid, const FluidProperties& fluid, double t, double dt, const ExchangeState& ex,
                        CellFields& fields) override
    {
        const std::size_t n = grid.size(), perLayer = grid.cellsPerLayer();
        const auto& eps = *ex.voidFraction;
        const auto& drag = *ex.dragOnLayers;
        const double U = fluid.superficialVelocity(t + dt);
        fields.velocity.resize(n);
        fields.pressureGradient.resize(n);
        if (fields.viscousStress.size() != n) fields.viscousStress.assign(n, Vec3{}); // none, ever
        ModelReport report;
        report.superficialVelocity = U;
        // Cells are stored layer by layer: layer l is the index range [l perLayer, (l+1) perLayer).
        for (std::size_t l = 0, c0 = 0; l < std::size_t(grid.layers()); ++l, c0 += perLayer) {
            double fluidVolume = 0.0, volume = 0.0;
            for (std::size_t c = c0; c < c0 + perLayer; ++c) {
                fluidVolume += eps[c] * grid.openVolume(c);
                volume += grid.openVolume(c);
            }
            const double epsLayer = fluidVolume / volume;
            // -(dp/dz - rho g_z): model A's layer balance -eps dp/dz + eps rho g_z - f = 0, model B's
            // -dp/dz + rho g_z - f = 0.
            const bool modelB = fluid.formulation == FluidProperties::Formulation::B;
            const double dynamic = drag[l].z / volume / (modelB ? 1.0 : epsLayer);
            report.pressureDrop += dynamic * grid.cellSize();
            const Vec3 gradient{fluid.density * fluid.gravity.x, fluid.density * fluid.gravity.y,
                                fluid.density * fluid.gravity.z - dynamic};
            for (std::size_t c = c0; c < c0 + perLayer; ++c) {
                fields.velocity[c] = {0.0, 0.0, U / eps[c]};
                fields.pressureGradient[c] = gradient;
            }
        }
        return report;
    }
};

} // namespace

std::unique_ptr<FluidModel> makePlugModel() { return std::make_unique<PlugModel>(); }

} // namespace pellet::fluid
