// The plug model (docs/fluid.md, "Fluid models: plug"). The fluid crosses every axial layer
// with the inlet's superficial velocity U(t), interstitially U/eps in each cell. Each layer's
// steady momentum balance (model A, no advection, no wall shear) gives its pressure gradient:
//     0 = -eps_l dp/dz + eps_l rho_f g_z - f_l,   f_l = (drag on the layer's particles)/V_l,
// so dp/dz = rho_f g_z - f_l/eps_l, uniform over the layer.
#include "../model.hpp"

namespace pellet::fluid {

namespace {

class PlugModel final : public FluidModel {
public:
    std::string name() const override { return "plug"; }

    void initialize(const Grid& grid, const FluidProperties& fluid, double t, CellFields& fields) override
    {
        const std::vector<double> ones(grid.size(), 1.0);
        const std::vector<Vec3> none(grid.size());
        advance(grid, fluid, t, 0.0, {&ones, &ones, &none}, fields);
    }

    ModelReport advance(const Grid& grid, const FluidProperties& fluid, double t, double dt, const ExchangeState& ex,
                        CellFields& fields) override
    {
        const std::size_t n = grid.size();
        const auto& eps = *ex.voidFraction;
        const auto& drag = *ex.dragOnParticles;
        const double U = fluid.superficialVelocity(t + dt);
        const int L = grid.layers();
        std::vector<double> volume(std::size_t(L), 0.0), fluidVolume(std::size_t(L), 0.0), dragZ(std::size_t(L), 0.0);
        for (std::size_t c = 0; c < n; ++c) {
            const auto l = std::size_t(grid.layer(c));
            volume[l] += grid.openVolume(c);
            fluidVolume[l] += eps[c] * grid.openVolume(c);
            dragZ[l] += drag[c].z;
        }
        fields.velocity.resize(n);
        fields.pressureGradient.resize(n);
        fields.viscousStress.assign(n, Vec3{});
        ModelReport report;
        report.superficialVelocity = U;
        std::vector<double> dpdz(static_cast<std::size_t>(L));
        for (int l = 0; l < L; ++l) {
            const auto k = std::size_t(l);
            const double epsLayer = fluidVolume[k] / volume[k];
            const double dynamic = dragZ[k] / volume[k] / epsLayer; // -(dp/dz - rho g_z)
            dpdz[k] = fluid.density * fluid.gravity.z - dynamic;
            report.pressureDrop += dynamic * grid.cellSize();
        }
        for (std::size_t c = 0; c < n; ++c) {
            fields.velocity[c] = {0.0, 0.0, U / eps[c]};
            fields.pressureGradient[c] = {fluid.density * fluid.gravity.x, fluid.density * fluid.gravity.y,
                                          dpdz[std::size_t(grid.layer(c))]};
        }
        return report;
    }
};

} // namespace

std::unique_ptr<FluidModel> makePlugModel() { return std::make_unique<PlugModel>(); }

} // namespace pellet::fluid
