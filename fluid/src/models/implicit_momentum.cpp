#include "implicit_momentum.hpp"

namespace pellet::fluid {

void ImplicitMomentum::assemble(const MomentumStep& st, const std::vector<Vec3>& u)
{
    const Grid& g = st.grid;
    const std::size_t n = g.size();
    const double area = g.cellSize() * g.cellSize();
    const ViscousStencil& S = st.viscous;
    mA.resize(n);
    mB.resize(n);
    forCells(n, [&](std::size_t c) {
        const double V = g.openVolume(c);
        const double inertia = V * (st.eps[c] / st.dt + (st.dragRate.empty() ? 0.0 : st.dragRate[c]));
        double diag = inertia + V * S.diag[c];
        std::array<double, 6> off;
        for (std::size_t f = 0; f < 6; ++f) off[f] = -V * S.face[c][f];
        Vec3 b = inertia * u[c] + V * st.source[c];
        const double inletVelocity = st.inflow / st.eps[c];
        b.z += V * S.inlet[c] * inletVelocity; // the viscous term's inlet value
        if (addUpwindAdvection(g, st.flux, c, diag, off)) b.z += st.inflow * g.openFraction()[c] * area * inletVelocity;
        mA.diag[c] = diag;
        mA.off[c] = off;
        mA.neighbor[c] = S.neighbor[c];
        mB[c] = b;
    });
}

int ImplicitMomentum::solve(const MomentumStep& step, std::vector<Vec3>& u, double tolerance)
{
    assemble(step, u);
    return solveBiCGStab(mA, mB, u, tolerance, mWork, "implicit momentum predictor");
}

} // namespace pellet::fluid
