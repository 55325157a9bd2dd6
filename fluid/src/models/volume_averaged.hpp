#pragma once
// The 3D volume-averaged model's class (the equations: volume_averaged.cpp), its members defined
// by phase: volume_averaged.cpp set-up, state and the fluid step's order; volume_averaged_momentum.cpp
// the momentum predictor (ARKStep's right-hand sides or one implicit-Euler step, viscous and
// grad-div terms, the implicit drag); volume_averaged_projection.cpp the pressure projection and
// the fields handed to the coupling.
#include "../fast_reductions.hpp"
#include "../model.hpp"
#include "../pressure.hpp"
#include "../stopwatch.hpp"
#include "imex.hpp"
#include "implicit_momentum.hpp"
#include "k_epsilon.hpp"

#include "pellet/engine/parallel.hpp"

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace pellet::fluid {

inline void checkSundials(int flag, const char* what)
{
    if (flag < 0)
        throw std::runtime_error(std::string("volume_averaged: SUNDIALS ") + what + " failed (" + std::to_string(flag) +
                                 ")");
}

class VolumeAveraged final : public FluidModel {
public:
    explicit VolumeAveraged(const VolumeAveragedSettings& s) : mSettings(s)
    {
        checkSundials(SUNContext_Create(nullptr, &mCtx), "context");
    }
    ~VolumeAveraged() override
    {
        mArk.reset();
        if (mGmres) SUNLinSolFree(mGmres);
        if (mY) N_VDestroy(mY);
        SUNContext_Free(&mCtx);
    }
    std::string name() const override { return "volume_averaged"; }
    bool solvesModelB() const override { return true; }
    bool usesDragCoefficient() const override { return mSettings.implicitDrag; }

    void initialize(const Grid& grid, const FluidProperties& fluid, double t, CellFields& fields) override;

    // The velocity, the accumulated pressure and its gradient, the face fluxes, the integrator's
    // step size and the turbulence fields.
    PluginState saveState() const override;
    void restoreState(const PluginState& s) override;

    void createImexPredictor(double t);

    static double hydraulicDiameter(const Region& r)
    {
        if (r.shape == Region::Shape::Cylinder) return 2.0 * r.radius;
        const double a = r.boxMax.x - r.boxMin.x, b = r.boxMax.y - r.boxMin.y;
        return 2.0 * a * b / (a + b);
    }

    ModelReport advance(const Grid& grid, const FluidProperties& fluid, double t, double dt, const ExchangeState& ex,
                        CellFields& fields) override;

private:
    // --- geometry helpers -------------------------------------------------------------
    double area() const { return mGrid->cellSize() * mGrid->cellSize(); }
    bool modelB() const { return mFluid.formulation == FluidProperties::Formulation::B; }
    /// What multiplies grad p and g in the momentum of eps u: eps (model A) or 1 (model B).
    double pressureWeight(std::size_t c) const { return modelB() ? 1.0 : mEps[c]; }
    /// Model A's coefficients follow eps; model B's do not, and are assembled once.
    void assemblePressure(bool first = false)
    {
        if (!modelB())
            mPressure->assemble(mEps);
        else if (first)
            mPressure->assemble(std::vector<double>(mEps.size(), 1.0));
    }
    /// Cross-section fraction of cell c (the open fraction of its axial faces).
    double section(std::size_t c) const
    {
        return mGrid->openFraction()[c]; // layers are whole: the volume fraction is the area fraction
    }
    bool bottom(std::size_t c) const { return mGrid->layer(c) == 0; }
    bool topLayer(std::size_t c) const { return mGrid->layer(c) == mGrid->layers() - 1; }
    Vec3 inflowVelocity(std::size_t c, double t) const { return {0.0, 0.0, mFluid.superficialVelocity(t) / mEps[c]}; }

    void setInitialFluxes(double t)
    {
        for (std::size_t c = 0; c < mGrid->size(); ++c) mFlux[c] = {0.0, 0.0, 0.0};
        for (std::size_t c = 0; c < mGrid->size(); ++c)
            if (mGrid->neighbors(c)[5] >= 0 || topLayer(c))
                mFlux[c][2] = mFluid.superficialVelocity(t) * section(c) * area();
    }

    void packState()
    {
        double* y = N_VGetArrayPointer(mY);
        for (std::size_t c = 0; c < mGrid->size(); ++c)
            for (int d = 0; d < 3; ++d) y[3 * c + std::size_t(d)] = mEps[c] * mU[c][d];
    }
    void unpackState()
    {
        const double* y = N_VGetArrayPointer(mY);
        for (std::size_t c = 0; c < mGrid->size(); ++c)
            for (int d = 0; d < 3; ++d) mU[c][d] = y[3 * c + std::size_t(d)] / mEps[c];
    }

    // --- viscosity: molecular, plus the eddy viscosity with k-epsilon ------------------
    double cellViscosity(std::size_t c, double nu) const
    {
        return mTurbulence ? nu + mTurbulence->eddyViscosity()[c] : nu;
    }
    double faceViscosity(std::size_t c, std::size_t m, double nu) const
    {
        return mTurbulence ? nu + 0.5 * (mTurbulence->eddyViscosity()[c] + mTurbulence->eddyViscosity()[m]) : nu;
    }
    /// Kinematic wall conductance [m/s]: nu / distance, or the wall function's.
    double wallConductance(std::size_t c, double nu) const
    {
        return mTurbulence ? mTurbulence->wallConductance()[c] : nu / mGrid->wallDistance(c);
    }

    // --- momentum: one backward-Euler step (predictor = "implicit_euler") ---------------
    /// Returns the linear solver's iterations.
    int implicitEulerStep(double t, double dt);

    // --- momentum: explicit part (advection, pressure, gravity, exchanged drag) ---------
    static int explicitRhs(sunrealtype t, N_Vector yv, N_Vector dv, void* self)
    {
        static_cast<VolumeAveraged*>(self)->explicitPart(t, N_VGetArrayPointer(yv), N_VGetArrayPointer(dv));
        return 0;
    }
    void explicitPart(double t, const double* y, double* dy);

    // --- momentum: implicit part (viscous, no slip at walls, inflow Dirichlet) ----------
    static int implicitRhs(sunrealtype t, N_Vector yv, N_Vector dv, void* self)
    {
        auto& m = *static_cast<VolumeAveraged*>(self);
        m.viscousPart(t, N_VGetArrayPointer(yv), N_VGetArrayPointer(dv), m.mViscousEps);
        if (m.mSettings.implicitDrag) m.addImplicitDrag(N_VGetArrayPointer(yv), N_VGetArrayPointer(dv));
        if (m.mSettings.gradDiv > 0.0) m.addGradDiv(t, N_VGetArrayPointer(yv), N_VGetArrayPointer(dv));
        return 0;
    }

    /// The drag on the fluid is -f - beta (u - u^n): f, the particles' drag over the interval, is
    /// explicit (the exchange), and its change with the fluid velocity since the step's start is
    /// implicit, which keeps a stiff drag (beta dt_f / (rho eps) above about 2) stable.
    void addImplicitDrag(const double* y, double* dy) const;

    /// Grad-div stabilisation: d(eps u)/dt += gamma grad D with D = div(eps u) + d eps/dt the
    /// continuity residual of the predicted field (face fluxes from the mean of the two cells;
    /// the inflow given, the outlet open). Zero for a field that conserves mass, it damps the
    /// divergent modes the projection would otherwise remove in one kick (Olshanskii & Reusken
    /// 2004). Affine in y, so it belongs to the linear implicit part.
    void addGradDiv(double t, const double* y, double* dy);
    /// div(eps nu grad u) (withEps) or nu lap u (for div tau), with no slip on the lateral wall
    /// (its area in the cell at its distance from the centre, or the wall function's u_tau^2/|u|).
    void buildViscous(ViscousStencil& S, bool withEps) const;
    /// The predictor's stencil (with eps) and 1/eps, once eps has changed.
    void rebuildViscous();
    /// dy = the stencil applied to u = y / eps (the inflow velocity U(t)/eps at the inlet).
    void viscousPart(double t, const double* y, double* dy, const ViscousStencil& S);

    /// Jacobi preconditioner of I - gamma J for the viscous part: the diagonal of J is
    /// -(sum of the cell's viscous coefficients) / (V_c eps_c), the same for every component.
    static int viscousSetup(sunrealtype, N_Vector, N_Vector, sunbooleantype, sunbooleantype* jcur, sunrealtype,
                            void* self)
    {
        auto& m = *static_cast<VolumeAveraged*>(self);
        m.mViscousDiag.resize(m.mGrid->size());
        for (std::size_t c = 0; c < m.mGrid->size(); ++c) {
            const double drag = m.mSettings.implicitDrag && !m.mDragRate.empty() ? m.mDragRate[c] : 0.0;
            m.mViscousDiag[c] = -(m.mViscousEps.diag[c] + drag) * m.mInverseEps[c];
        }
        *jcur = SUNTRUE;
        return 0;
    }
    static int viscousJacobi(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z, sunrealtype gamma, sunrealtype,
                             int, void* self)
    {
        auto& m = *static_cast<VolumeAveraged*>(self);
        const double* a = N_VGetArrayPointer(r);
        double* b = N_VGetArrayPointer(z);
        for (std::size_t c = 0; c < m.mGrid->size(); ++c) {
            const double inv = 1.0 / (1.0 - gamma * m.mViscousDiag[c]);
            for (std::size_t d = 0; d < 3; ++d) b[3 * c + d] = a[3 * c + d] * inv;
        }
        return 0;
    }

    // --- projection ------------------------------------------------------------------
    /// Cell gradient of a cell field: the mean of the two face differences per direction
    /// (one-sided at walls and the inlet, the outlet's p = 0 h/2 above the top cells).
    Vec3 cellGradient(const std::vector<double>& q, std::size_t c) const;

    /// Face fluxes from u* with the Rhie-Chow correction, the pressure equation, the
    /// corrections. Returns the PCG iterations.
    int project(double t, double dt, const std::vector<double>& epsOld);

    /// Net outflow of eps u from cell c plus V_c d eps/dt [m^3/s].
    double divergence(std::size_t c, double t, double dt, const std::vector<double>& epsOld) const;

    double continuityResidual(double t, double dt, const std::vector<double>& epsOld) const;

    double pressureDrop() const;

    void updateFields(CellFields& fields);

    VolumeAveragedSettings mSettings;
    SUNContext mCtx = nullptr;
    std::optional<ImexIntegrator> mArk;
    SUNLinearSolver mGmres = nullptr;
    N_Vector mY = nullptr;
    std::unique_ptr<PressureEquation> mPressure;
    std::unique_ptr<KEpsilon> mTurbulence; ///< null when laminar
    const Grid* mGrid = nullptr;
    FluidProperties mFluid;
    double mTime = 0.0;
    std::vector<double> mEps, mP, mViscousDiag, mResidual, mInverseEps;
    ViscousStencil mViscousEps, mViscousPlain;
    std::vector<Vec3> mVelocityScratch, mVelocityAtStart;
    std::vector<double> mDragRate;     ///< beta_c / (rho V_c) of the implicit drag [1/s]
    const std::vector<double> mNoRate; ///< the explicit drag's (none)
    std::vector<Vec3> mSource;         ///< implicit_euler: the explicit part per cell
    // Work arrays kept between fluid steps: fields of 3e5 values, allocated afresh each step,
    // came back from the allocator as new pages, and their first touch cost 10 % of the step.
    std::vector<double> mRhs, mPhi;            ///< the projection's b and phi
    std::vector<double> mStressIn, mStressOut; ///< eps u and its Laplacian, flat (3 n)
    ImplicitMomentum mImplicitMomentum;
    const std::vector<double>* mEpsOld = nullptr; ///< eps at the start of the fluid step
    double mDt = 1.0;
    std::vector<Vec3> mU, mGradP, mDrag;
    std::vector<std::array<double, 3>> mFlux; ///< volume fluxes of eps u through the +x, +y, +z faces [m^3/s]
};

} // namespace pellet::fluid
