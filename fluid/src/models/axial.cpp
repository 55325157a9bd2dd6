// The axial model (docs/fluid.md, "axial"): area-averaged 1D continuity and momentum along the
// pipe, with the pressure-velocity coupling made an ODE by artificial compressibility:
//   dp'/dt         = -rho c^2 [ dj/dz + d eps/dt ]
//   dj/dt          = -(eps/rho) dp'/dz - f/rho - (tau_w P/A)/rho - d(j^2/eps)/dz
// with p' = p - rho g_z (z - z_outlet) the pressure without its hydrostatic part (which
// balances eps g exactly; keeping it in the state would drown the dynamic part, 0.1 Pa against
// 2 kPa, in the integrator's relative tolerance)
// on layers (p at layer centres, the superficial velocity j on the faces between them; j = U(t)
// at the inlet, p = 0 at the outlet). ARKStep IMEX: the acoustic coupling (stiff, c/h dt_f of
// order 1-10) implicit with a direct band solve; gravity, the exchanged drag, wall friction and advection
// explicit. A grad-div term gamma d/dz (dj/dz + d eps/dt) in the momentum (implicit) damps the
// acoustic modes (gamma = 2 c L / pi damps the slowest critically) and vanishes when continuity
// holds. As c grows the solution tends to the incompressible one (residual reported).
#include "../exchange_layout.hpp"
#include "../model.hpp"
#include "imex.hpp"

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace pellet::fluid {

namespace {

void check(int flag, const char* what)
{
    if (flag < 0)
        throw std::runtime_error(std::string("axial: SUNDIALS ") + what + " failed (" + std::to_string(flag) + ")");
}

class Axial final : public FluidModel {
public:
    explicit Axial(const AxialSettings& s) : mSettings(s) { check(SUNContext_Create(nullptr, &mCtx), "context"); }
    ~Axial() override
    {
        mArk.reset();
        if (mGmres) SUNLinSolFree(mGmres);
        if (mBand) SUNMatDestroy(mBand);
        if (mY) N_VDestroy(mY);
        SUNContext_Free(&mCtx);
    }
    std::string name() const override { return "axial"; }
    const ExchangeLayout& exchangeLayout() const override { return layerExchange(); }

    void initialize(const Grid& grid, const FluidProperties& fluid, double t, CellFields& fields) override
    {
        mGrid = &grid;
        mFluid = fluid;
        L = grid.layers();
        h = grid.cellSize();
        area = grid.region().crossSection();
        perimeter = grid.region().shape == Region::Shape::Cylinder
                        ? 2.0 * std::numbers::pi * grid.region().radius
                        : 2.0 * (grid.region().boxMax.x - grid.region().boxMin.x + grid.region().boxMax.y -
                                 grid.region().boxMin.y);
        hydraulicDiameter = 4.0 * area / perimeter;
        gamma = mSettings.gradDiv >= 0.0
                    ? mSettings.gradDiv
                    : 2.0 * mSettings.soundSpeed * (grid.region().zMax - grid.region().zMin) / std::numbers::pi;
        mEpsLayer.assign(std::size_t(L), 1.0);
        mEpsOld = mEpsLayer;
        mDrag.assign(std::size_t(L), 0.0);
        // Interleaved, p'_0, j_1, p'_1, j_2, ..., p'_{L-1}, j_L: the implicit Jacobian is then a
        // band of half-width 2, solved directly (SUNDIALS band solver, difference quotients).
        mY = N_VNew_Serial(sunindextype(2 * L), mCtx);
        double* y = N_VGetArrayPointer(mY);
        for (int l = 0; l < L; ++l) {
            y[P(l)] = 0.0;
            y[J(l + 1)] = fluid.superficialVelocity(t);
        }
        mArk.emplace("axial", explicitRhs, implicitRhs, this, t, mY, mCtx, mSettings.relativeTolerance,
                     mSettings.absoluteTolerance);
        mBand = SUNBandMatrix(sunindextype(2 * L), 2, 2, mCtx);
        mGmres = SUNLinSol_Band(mY, mBand, mCtx);
        mArk->check(ARKStepSetLinearSolver(mArk->memory(), mGmres, mBand), "linear solver");
        mArk->check(ARKStepSetLinear(mArk->memory(), 0), "linear implicit part");
        mTime = t;
        fill(fields);
    }

    // The integrator's state (p' and j interleaved) and its step size.
    PluginState saveState() const override
    {
        const double* y = N_VGetArrayPointer(mY);
        return {{"y", std::vector<double>(y, y + 2 * L)}, {"last_step", {mArk->lastStep()}}};
    }
    void restoreState(const PluginState& s) override
    {
        const auto y = s.find("y"), last = s.find("last_step");
        if (y == s.end() || y->second.size() != std::size_t(2 * L) || last == s.end() || last->second.size() != 1)
            throw std::runtime_error("the checkpoint's axial state does not match this pipe");
        std::copy(y->second.begin(), y->second.end(), N_VGetArrayPointer(mY));
        mArk->setLastStep(last->second[0]);
    }

    ModelReport advance(const Grid& grid, const FluidProperties& fluid, double t, double dt, const ExchangeState& ex,
                        CellFields& fields) override
    {
        ModelReport report;
        if (dt <= 0.0) return report;
        mFluid = fluid;
        layerAverages(grid, *ex.voidFraction, *ex.previousVoidFraction, *ex.dragOnLayers);
        mDt = dt;
        const auto t0 = std::chrono::steady_clock::now();
        const ImexIntegrator::Counts counts = mArk->advance(t, dt, mY);
        report.predictorSteps = counts.steps;
        report.predictorEvaluations = counts.evaluations;
        report.predictorLinearIterations = counts.linearIterations;
        report.predictorSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        mTime = t + dt;
        const double* y = N_VGetArrayPointer(mY);
        // Continuity: the largest |dj/dz + d eps/dt| over the inflow per unit length.
        double worst = 0.0;
        for (int l = 0; l < L; ++l) worst = std::max(worst, std::abs(continuityAt(y, l, mTime)) * h);
        report.continuityResidual = worst / std::max(1e-30, std::abs(fluid.superficialVelocity(mTime)));
        report.superficialVelocity = fluid.superficialVelocity(mTime);
        // Inlet p': p'_0 extrapolated half a layer down (p' = 0 at the outlet).
        report.pressureDrop = y[P(0)] - 0.5 * h * (L > 1 ? (y[P(1)] - y[P(0)]) / h : 0.0);
        fill(fields);
        return report;
    }

private:
    void layerAverages(const Grid& g, const std::vector<double>& eps, const std::vector<double>& old,
                       const std::vector<Vec3>& drag)
    {
        std::vector<double> volume(std::size_t(L), 0.0);
        std::fill(mEpsLayer.begin(), mEpsLayer.end(), 0.0);
        std::fill(mEpsOld.begin(), mEpsOld.end(), 0.0);
        for (std::size_t c = 0; c < g.size(); ++c) {
            const auto l = std::size_t(g.layer(c));
            volume[l] += g.openVolume(c);
            mEpsLayer[l] += eps[c] * g.openVolume(c);
            mEpsOld[l] += old[c] * g.openVolume(c);
        }
        for (std::size_t l = 0; l < std::size_t(L); ++l) {
            mEpsLayer[l] /= volume[l];
            mEpsOld[l] /= volume[l];
            mDrag[l] = drag[l].z / volume[l]; // [N/m^3]
        }
    }

    double inflow(double t) const { return mFluid.superficialVelocity(t); }
    double flux(const double* y, int face, double t) const { return face == 0 ? inflow(t) : y[J(face)]; }
    double epsFace(int face) const
    {
        if (face <= 0) return mEpsLayer[0];
        if (face >= L) return mEpsLayer[std::size_t(L - 1)];
        return 0.5 * (mEpsLayer[std::size_t(face - 1)] + mEpsLayer[std::size_t(face)]);
    }
    double epsRate(int l) const
    {
        return mSettings.voidFractionRate && mDt > 0.0 ? (mEpsLayer[std::size_t(l)] - mEpsOld[std::size_t(l)]) / mDt
                                                       : 0.0;
    }
    /// Implicit: the acoustic coupling. dp_l = -c^2 (dj/dz)_l ; dj_k = -(eps_k/rho) dp/dz at face k.
    static int implicitRhs(sunrealtype t, N_Vector yv, N_Vector dv, void* self)
    {
        auto& m = *static_cast<Axial*>(self);
        const double* y = N_VGetArrayPointer(yv);
        double* d = N_VGetArrayPointer(dv);
        const double rho = m.mFluid.density, c2 = rho * m.mSettings.soundSpeed * m.mSettings.soundSpeed;
        for (int l = 0; l < m.L; ++l) d[P(l)] = -c2 * (m.flux(y, l + 1, t) - m.flux(y, l, t)) / m.h;
        for (int k = 1; k <= m.L; ++k) {
            const double below = y[P(k - 1)], above = k < m.L ? y[P(k)] : 0.0; // p = 0 at the outlet face
            const double distance = k < m.L ? m.h : 0.5 * m.h;
            d[J(k)] = -(m.epsFace(k) / rho) * (above - below) / distance;
            // grad-div: the continuity residuals of the layers below and above the face
            const double rBelow = m.continuityAt(y, k - 1, t), rAbove = k < m.L ? m.continuityAt(y, k, t) : 0.0;
            d[J(k)] += m.gamma * (rAbove - rBelow) / m.h;
        }
        return 0;
    }
    double continuityAt(const double* y, int l, double t) const
    {
        return (flux(y, l + 1, t) - flux(y, l, t)) / h + epsRate(l);
    }

    /// Explicit: the void fraction's rate, drag, wall friction, advection.
    static int explicitRhs(sunrealtype t, N_Vector yv, N_Vector dv, void* self)
    {
        auto& m = *static_cast<Axial*>(self);
        const double* y = N_VGetArrayPointer(yv);
        double* d = N_VGetArrayPointer(dv);
        const double rho = m.mFluid.density, c2 = rho * m.mSettings.soundSpeed * m.mSettings.soundSpeed;
        for (int l = 0; l < m.L; ++l) d[P(l)] = -c2 * m.epsRate(l);
        auto momentumFlux = [&](int l) { // j^2/eps at layer centre l, upwind of the two faces
            const double jm = 0.5 * (m.flux(y, l, t) + m.flux(y, l + 1, t));
            return jm * jm / m.mEpsLayer[std::size_t(l)];
        };
        for (int k = 1; k <= m.L; ++k) {
            const double j = y[J(k)], e = m.epsFace(k);
            const double drag =
                k < m.L ? 0.5 * (m.mDrag[std::size_t(k - 1)] + m.mDrag[std::size_t(k)]) : m.mDrag[std::size_t(m.L - 1)];
            const double advection = k < m.L ? (momentumFlux(k) - momentumFlux(k - 1)) / m.h : 0.0;
            d[J(k)] = -drag / rho - m.wallShear(j / e) * m.perimeter / (m.area * rho) - advection;
        }
        return 0;
    }

    /// Wall shear stress of the mean interstitial velocity u (signed): laminar 8 mu u / D_h
    /// below Re_D = 2300, Blasius f_D = 0.316 Re^-1/4 above (tau = f_D rho u^2 / 8).
    double wallShear(double u) const
    {
        if (mSettings.wallFriction == AxialSettings::WallFriction::None) return 0.0;
        const double mu = mFluid.viscosity, rho = mFluid.density, D = hydraulicDiameter;
        const double re = rho * std::abs(u) * D / mu;
        if (re < 2300.0) return 8.0 * mu * u / D;
        return 0.316 * std::pow(re, -0.25) * rho * u * std::abs(u) / 8.0;
    }

    void fill(CellFields& f) const
    {
        const Grid& g = *mGrid;
        const double* y = N_VGetArrayPointer(mY);
        f.velocity.resize(g.size());
        f.pressureGradient.resize(g.size());
        f.viscousStress.assign(g.size(), Vec3{});
        for (std::size_t c = 0; c < g.size(); ++c) {
            const int l = g.layer(c);
            const double j = 0.5 * (flux(y, l, mTime) + flux(y, l + 1, mTime));
            f.velocity[c] = {0.0, 0.0, j / mEpsLayer[std::size_t(l)]};
            const double below = l > 0 ? y[P(l - 1)] : y[P(l)], above = l + 1 < L ? y[P(l + 1)] : 0.0;
            const double span = (l > 0 ? h : 0.0) + (l + 1 < L ? h : 0.5 * h);
            f.pressureGradient[c] = {mFluid.density * mFluid.gravity.x, mFluid.density * mFluid.gravity.y,
                                     (above - below) / span + mFluid.density * mFluid.gravity.z};
        }
    }

    AxialSettings mSettings;
    SUNContext mCtx = nullptr;
    std::optional<ImexIntegrator> mArk;
    SUNLinearSolver mGmres = nullptr;
    SUNMatrix mBand = nullptr;
    static int P(int l) { return 2 * l; }     ///< index of p'_l
    static int J(int k) { return 2 * k - 1; } ///< index of j_k, k = 1..L
    N_Vector mY = nullptr;
    const Grid* mGrid = nullptr;
    FluidProperties mFluid;
    int L = 0;
    double h = 0, area = 0, perimeter = 0, hydraulicDiameter = 0, gamma = 0, mTime = 0, mDt = 0;
    std::vector<double> mEpsLayer, mEpsOld, mDrag;
};

} // namespace

std::unique_ptr<FluidModel> makeAxialModel(const AxialSettings& settings) { return std::make_unique<Axial>(settings); }

} // namespace pellet::fluid
