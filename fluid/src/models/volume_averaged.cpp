// The 3D volume-averaged model A (docs/fluid.md, "volume_averaged"). Per cell c of open
// volume V_c, with y = eps u (u interstitial):
//   d(eps u)/dt = -div(eps u u) + div(eps nu grad u) - (eps/rho) grad p + eps g - f/rho
//   d eps/dt + div(eps u) = 0
// Fractional step over one fluid step dt: ARKStep integrates the momentum with p frozen
// (viscous part implicit), then the projection solves
//   sum_f (a_f h eps_f) (phi_n - phi_c) = (rho/dt) [sum_f F*_f + V_c (eps' - eps)/dt]
// with SUNDIALS PCG, corrects the face fluxes exactly and the cell velocities with the cell
// gradient, and p += phi. Inlet: uniform superficial velocity; outlet: p = 0; walls: no slip.
// Model B (model_type = "B"): -(1/rho) grad p + g instead of -(eps/rho) grad p + eps g (the
// particles then feel the drag and Archimedes' force only), so the projection's coefficients
// lose their eps: a_f h (phi_n - phi_c), and u -= (dt / (rho eps)) grad phi.
#include "../fast_reductions.hpp"
#include "../model.hpp"
#include "../pressure.hpp"
#include "imex.hpp"
#include "implicit_momentum.hpp"
#include "k_epsilon.hpp"

#include "pellet/engine/parallel.hpp"

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace pellet::fluid {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void check(int flag, const char* what)
{
    if (flag < 0)
        throw std::runtime_error(std::string("volume_averaged: SUNDIALS ") + what + " failed (" + std::to_string(flag) +
                                 ")");
}

class VolumeAveraged final : public FluidModel {
public:
    explicit VolumeAveraged(const VolumeAveragedSettings& s) : mSettings(s)
    {
        check(SUNContext_Create(nullptr, &mCtx), "context");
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

    void initialize(const Grid& grid, const FluidProperties& fluid, double t, CellFields& fields) override
    {
        mGrid = &grid;
        mFluid = fluid;
        const std::size_t n = grid.size();
        mEps.assign(n, 1.0);
        mU.assign(n, Vec3{0.0, 0.0, fluid.superficialVelocity(t)});
        mP.assign(n, 0.0);
        mFlux.assign(n, {0.0, 0.0, 0.0});
        mDrag.assign(n, Vec3{});
        // Hydrostatic start: p = rho g . (x - x_outlet) makes the first step quiet.
        const double top = grid.region().zMax;
        for (std::size_t c = 0; c < n; ++c) mP[c] = fluid.density * fluid.gravity.z * (grid.center(c).z - top);
        setInitialFluxes(t);
        if (mSettings.predictor == VolumeAveragedSettings::Predictor::ImexRk) createImexPredictor(t);
        mPressure = std::make_unique<PressureEquation>(grid, mSettings.multigridPressure
                                                                 ? PressureEquation::Preconditioner::Multigrid
                                                                 : PressureEquation::Preconditioner::TwoLevel);
        assemblePressure(true);
        if (mSettings.kEpsilon) {
            KEpsilonSettings k;
            k.inletIntensity = mSettings.inletIntensity, k.inletLength = mSettings.inletLength;
            k.initialK = mSettings.initialK, k.initialEpsilon = mSettings.initialEpsilon;
            k.implicitTransport = mSettings.predictor == VolumeAveragedSettings::Predictor::ImplicitEuler;
            mTurbulence = std::make_unique<KEpsilon>(grid, k, hydraulicDiameter(grid.region()));
            mTurbulence->initialize(fluid, t);
        }
        updateFields(fields);
    }

    // The velocity, the accumulated pressure and its gradient, the face fluxes, the integrator's
    // step size and the turbulence fields.
    PluginState saveState() const override
    {
        PluginState s;
        auto flat = [](const auto& v) {
            std::vector<double> out;
            for (const auto& x : v)
                for (int d = 0; d < 3; ++d) out.push_back(x[d]);
            return out;
        };
        s["u"] = flat(mU), s["grad_p"] = flat(mGradP), s["flux"] = flat(mFlux), s["p"] = mP;
        s["last_step"] = {mArk ? mArk->lastStep() : 0.0};
        if (mTurbulence) {
            const auto fields = mTurbulence->state();
            for (std::size_t k = 0; k < fields.size(); ++k) s["turbulence_" + std::to_string(k)] = *fields[k];
        }
        return s;
    }
    void restoreState(const PluginState& s) override
    {
        const std::size_t n = mU.size();
        auto column = [&](const std::string& name, std::size_t size) -> const std::vector<double>& {
            auto it = s.find(name);
            if (it == s.end() || it->second.size() != size)
                throw std::runtime_error("the checkpoint's volume_averaged state has no valid '" + name + "'");
            return it->second;
        };
        auto unflat = [&](const std::vector<double>& v, auto& out) {
            for (std::size_t c = 0; c < n; ++c)
                for (int d = 0; d < 3; ++d) out[c][d] = v[3 * c + std::size_t(d)];
        };
        unflat(column("u", 3 * n), mU), unflat(column("grad_p", 3 * n), mGradP), unflat(column("flux", 3 * n), mFlux);
        mP = column("p", n);
        if (mArk) mArk->setLastStep(column("last_step", 1)[0]);
        if (mTurbulence) {
            const auto fields = mTurbulence->state();
            for (std::size_t k = 0; k < fields.size(); ++k)
                *fields[k] = column("turbulence_" + std::to_string(k), fields[k]->size());
        }
    }

    void createImexPredictor(double t)
    {
        mY = N_VNew_Serial(sunindextype(3 * mGrid->size()), mCtx);
        packState();
        // Before ARKStep and GMRES clone their vectors from mY, so that theirs have them too.
        check(N_VEnableFusedOps_Serial(mY, SUNTRUE), "fused vector operations");
        useFastReductions(mY);
        mArk.emplace("volume_averaged", explicitRhs, implicitRhs, this, t, mY, mCtx, mSettings.relativeTolerance,
                     mSettings.absoluteTolerance);
        void* ark = mArk->memory();
        mGmres = SUNLinSol_SPGMR(mY, SUN_PREC_LEFT, 10, mCtx);
        // Classical Gram-Schmidt: one fused multi-dot per Krylov vector (the modified one's
        // separate dot products took 40 % of the predictor).
        check(SUNLinSol_SPGMRSetGSType(mGmres, SUN_CLASSICAL_GS), "GMRES Gram-Schmidt");
        check(ARKStepSetLinearSolver(ark, mGmres, nullptr), "ARKStepSetLinearSolver");
        check(ARKStepSetLinear(ark, 0), "ARKStepSetLinear"); // the implicit part is linear (affine)
        check(ARKStepSetPreconditioner(ark, viscousSetup, viscousJacobi), "ARKStepSetPreconditioner");
        check(ARKStepSetOrder(ark, mSettings.order), "ARKStepSetOrder");
        mArk->setFixedSteps(mSettings.predictorSteps);
    }

    static double hydraulicDiameter(const Region& r)
    {
        if (r.shape == Region::Shape::Cylinder) return 2.0 * r.radius;
        const double a = r.boxMax.x - r.boxMin.x, b = r.boxMax.y - r.boxMin.y;
        return 2.0 * a * b / (a + b);
    }

    ModelReport advance(const Grid& grid, const FluidProperties& fluid, double t, double dt, const ExchangeState& ex,
                        CellFields& fields) override
    {
        ModelReport report;
        if (dt <= 0.0) return report;
        mFluid = fluid;
        const std::size_t n = grid.size();
        const std::vector<double>& epsOld = *ex.previousVoidFraction;
        mEps = *ex.voidFraction;
        mEpsOld = &epsOld;
        mDt = dt;
        for (std::size_t c = 0; c < n; ++c) mDrag[c] = (*ex.dragOnParticles)[c];
        // Implicit drag: its rate per cell, beta_c / (rho V_c) [1/s], about the step's start u^n.
        if (mSettings.implicitDrag) {
            mDragRate.assign(n, 0.0);
            if (ex.dragCoefficient)
                for (std::size_t c = 0; c < n; ++c)
                    mDragRate[c] = (*ex.dragCoefficient)[c] / (mFluid.density * grid.openVolume(c));
            mVelocityAtStart = mU;
        }
        mTime = t;
        assemblePressure(); // eps changed
        rebuildViscous();

        auto t0 = Clock::now();
        if (mArk) {
            packState();
            const ImexIntegrator::Counts counts = mArk->advance(t, dt, mY);
            report.predictorSteps = counts.steps;
            report.predictorEvaluations = counts.evaluations;
            report.predictorLinearIterations = counts.linearIterations;
            unpackState();
        } else {
            report.predictorLinearIterations = implicitEulerStep(t, dt);
            report.predictorSteps = 1;
            report.predictorEvaluations = 2 * report.predictorLinearIterations; // products with A
        }
        report.predictorSeconds = since(t0);

        t0 = Clock::now();
        report.iterations = project(t + dt, dt, epsOld);
        report.pressureSeconds = since(t0);
        if (mTurbulence) {
            t0 = Clock::now();
            mTurbulence->advance(fluid, t, dt, mU, mFlux, mEps, epsOld);
            report.turbulenceSeconds = since(t0);
        }
        report.continuityResidual = continuityResidual(t + dt, dt, epsOld);
        report.superficialVelocity = fluid.superficialVelocity(t + dt);
        report.pressureDrop = pressureDrop();
        updateFields(fields);
        return report;
    }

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
    int implicitEulerStep(double t, double dt)
    {
        const std::size_t n = mGrid->size();
        const double rho = mFluid.density;
        mSource.resize(n);
        forCells(n, [&](std::size_t c) {
            mSource[c] = pressureWeight(c) * (mFluid.gravity - (1.0 / rho) * mGradP[c]) -
                         (1.0 / (rho * mGrid->openVolume(c))) * mDrag[c];
        });
        const MomentumStep step{*mGrid,
                                mEps,
                                mFlux,
                                mViscousEps,
                                mSettings.implicitDrag ? mDragRate : mNoRate,
                                mSource,
                                mFluid.superficialVelocity(t + dt),
                                dt};
        return mImplicitMomentum.solve(step, mU, mSettings.relativeTolerance);
    }

    // --- momentum: explicit part (advection, pressure, gravity, exchanged drag) ---------
    static int explicitRhs(sunrealtype t, N_Vector yv, N_Vector dv, void* self)
    {
        static_cast<VolumeAveraged*>(self)->explicitPart(t, N_VGetArrayPointer(yv), N_VGetArrayPointer(dv));
        return 0;
    }
    void explicitPart(double t, const double* y, double* dy)
    {
        const Grid& g = *mGrid;
        const std::size_t n = g.size();
        const double rho = mFluid.density;
        auto u = [&](std::size_t c) { return Vec3{y[3 * c], y[3 * c + 1], y[3 * c + 2]} * (1.0 / mEps[c]); };
        forCells(n, [&](std::size_t c) {
            Vec3 r = pressureWeight(c) * (mFluid.gravity - (1.0 / rho) * mGradP[c]) -
                     (1.0 / (rho * g.openVolume(c))) * mDrag[c];
            // Upwind advection with the last projected face fluxes (volume fluxes of eps u).
            Vec3 adv;
            for (int d = 0; d < 3; ++d) {
                const double out = mFlux[c][std::size_t(d)];
                const auto up = g.neighbors(c)[std::size_t(2 * d + 1)];
                if (up >= 0 || (d == 2 && topLayer(c)))
                    adv += out * (out > 0 ? u(c) : (up >= 0 ? u(std::size_t(up)) : u(c)));
                const auto down = g.neighbors(c)[std::size_t(2 * d)];
                if (down >= 0) {
                    const double in = mFlux[std::size_t(down)][std::size_t(d)];
                    adv -= in * (in > 0 ? u(std::size_t(down)) : u(c));
                } else if (d == 2 && bottom(c)) {
                    adv -= mFluid.superficialVelocity(t) * section(c) * area() * inflowVelocity(c, t);
                }
            }
            r -= (1.0 / g.openVolume(c)) * adv;
            for (int d = 0; d < 3; ++d) dy[3 * c + std::size_t(d)] = r[d];
        });
    }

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
    void addImplicitDrag(const double* y, double* dy) const
    {
        for (std::size_t c = 0; c < mGrid->size(); ++c) {
            if (mDragRate[c] == 0.0) continue;
            const Vec3 change = (1.0 / mEps[c]) * Vec3{y[3 * c], y[3 * c + 1], y[3 * c + 2]} - mVelocityAtStart[c];
            for (int d = 0; d < 3; ++d) dy[3 * c + std::size_t(d)] -= mDragRate[c] * change[d];
        }
    }

    /// Grad-div stabilisation: d(eps u)/dt += gamma grad D with D = div(eps u) + d eps/dt the
    /// continuity residual of the predicted field (face fluxes from the mean of the two cells;
    /// the inflow given, the outlet open). Zero for a field that conserves mass, it damps the
    /// divergent modes the projection would otherwise remove in one kick (Olshanskii & Reusken
    /// 2004). Affine in y, so it belongs to the linear implicit part.
    void addGradDiv(double t, const double* y, double* dy)
    {
        const Grid& g = *mGrid;
        const std::size_t n = g.size();
        mResidual.assign(n, 0.0);
        for (std::size_t c = 0; c < n; ++c) {
            double out = 0.0;
            for (int d = 0; d < 3; ++d) {
                const auto up = g.neighbors(c)[std::size_t(2 * d + 1)];
                if (up >= 0) {
                    const double flux = g.faceFraction(c, 2 * d + 1) * area() * 0.5 *
                                        (y[3 * c + std::size_t(d)] + y[3 * std::size_t(up) + std::size_t(d)]);
                    out += flux;
                    mResidual[std::size_t(up)] -= flux / g.openVolume(std::size_t(up));
                } else if (d == 2 && topLayer(c)) {
                    out += section(c) * area() * y[3 * c + 2];
                }
            }
            if (bottom(c)) out -= mFluid.superficialVelocity(t) * section(c) * area();
            mResidual[c] += out / g.openVolume(c);
            if (mSettings.voidFractionRate && mEpsOld) mResidual[c] += (mEps[c] - (*mEpsOld)[c]) / mDt;
        }
        // The residual's gradient, zero beyond walls, inlet and outlet.
        const double h = g.cellSize(), gamma = mSettings.gradDiv;
        for (std::size_t c = 0; c < n; ++c)
            for (int d = 0; d < 3; ++d) {
                const auto lo = g.neighbors(c)[std::size_t(2 * d)], hi = g.neighbors(c)[std::size_t(2 * d + 1)];
                double sum = 0.0;
                int count = 0;
                if (lo >= 0) sum += (mResidual[c] - mResidual[std::size_t(lo)]) / h, ++count;
                if (hi >= 0) sum += (mResidual[std::size_t(hi)] - mResidual[c]) / h, ++count;
                if (count) dy[3 * c + std::size_t(d)] += gamma * sum / count;
            }
    }
    /// div(eps nu grad u) (withEps) or nu lap u (for div tau), with no slip on the lateral wall
    /// (its area in the cell at its distance from the centre, or the wall function's u_tau^2/|u|).
    void buildViscous(ViscousStencil& S, bool withEps) const
    {
        const Grid& g = *mGrid;
        const std::size_t n = g.size();
        const double h = g.cellSize(), nu = mFluid.viscosity / mFluid.density;
        S.face.assign(n, {});
        S.neighbor.assign(n, {});
        S.diag.assign(n, 0.0);
        S.inlet.assign(n, 0.0);
        forCells(n, [&](std::size_t c) {
            const double volume = g.openVolume(c);
            double total = 0.0;
            for (std::size_t f = 0; f < 6; ++f) {
                const auto nb = g.neighbors(c)[f];
                S.neighbor[c][f] = nb >= 0 ? std::uint32_t(nb) : std::uint32_t(c);
                if (nb < 0) continue;
                const double e = withEps ? 0.5 * (mEps[c] + mEps[std::size_t(nb)]) : 1.0;
                const double a = faceViscosity(c, std::size_t(nb), nu) * e * g.faceFraction(c, int(f)) * area() / h;
                S.face[c][f] = a / volume;
                total += a;
            }
            const double ec = withEps ? mEps[c] : 1.0;
            if (bottom(c)) {
                const double a = cellViscosity(c, nu) * ec * section(c) * area() / (0.5 * h);
                S.inlet[c] = a / volume;
                total += a;
            }
            if (g.wallArea(c) > 0.0) total += wallConductance(c, nu) * ec * g.wallArea(c);
            S.diag[c] = total / volume;
        });
    }
    /// The predictor's stencil (with eps) and 1/eps, once eps has changed.
    void rebuildViscous()
    {
        buildViscous(mViscousEps, true);
        mInverseEps.resize(mEps.size());
        for (std::size_t c = 0; c < mEps.size(); ++c) mInverseEps[c] = 1.0 / mEps[c];
    }
    /// dy = the stencil applied to u = y / eps (the inflow velocity U(t)/eps at the inlet).
    void viscousPart(double t, const double* y, double* dy, const ViscousStencil& S)
    {
        const std::size_t n = mGrid->size();
        mVelocityScratch.resize(n);
        forCells(n, [&](std::size_t c) {
            mVelocityScratch[c] = mInverseEps[c] * Vec3{y[3 * c], y[3 * c + 1], y[3 * c + 2]};
        });
        const double inflow = mFluid.superficialVelocity(t);
        forCells(n, [&](std::size_t c) {
            Vec3 sum = -S.diag[c] * mVelocityScratch[c];
            sum.z += S.inlet[c] * inflow * mInverseEps[c];
            for (std::size_t f = 0; f < 6; ++f) sum += S.face[c][f] * mVelocityScratch[S.neighbor[c][f]];
            for (int d = 0; d < 3; ++d) dy[3 * c + std::size_t(d)] = sum[d];
        });
    }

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
    Vec3 cellGradient(const std::vector<double>& q, std::size_t c) const
    {
        const Grid& g = *mGrid;
        const double h = g.cellSize();
        Vec3 grad;
        for (int d = 0; d < 3; ++d) {
            const auto lo = g.neighbors(c)[std::size_t(2 * d)], hi = g.neighbors(c)[std::size_t(2 * d + 1)];
            double sum = 0.0;
            int count = 0;
            if (lo >= 0) sum += (q[c] - q[std::size_t(lo)]) / h, ++count;
            if (hi >= 0)
                sum += (q[std::size_t(hi)] - q[c]) / h, ++count;
            else if (d == 2 && topLayer(c))
                sum += (0.0 - q[c]) / (0.5 * h), ++count;
            grad[d] = count ? sum / count : 0.0;
        }
        return grad;
    }

    /// Face fluxes from u* with the Rhie-Chow correction, the pressure equation, the
    /// corrections. Returns the PCG iterations.
    int project(double t, double dt, const std::vector<double>& epsOld)
    {
        const Grid& g = *mGrid;
        const std::size_t n = g.size();
        const double h = g.cellSize(), rho = mFluid.density;
        forCells(n, [&](std::size_t c) {
            for (int d = 0; d < 3; ++d) {
                const auto nb = g.neighbors(c)[std::size_t(2 * d + 1)];
                if (nb >= 0) {
                    const auto m = std::size_t(nb);
                    const double e = 0.5 * (mEps[c] + mEps[m]);
                    const double un = 0.5 * (mU[c][d] + mU[m][d]);
                    const double rc = (dt / rho) * (0.5 * (mGradP[c][d] + mGradP[m][d]) - (mP[m] - mP[c]) / h);
                    mFlux[c][std::size_t(d)] =
                        g.faceFraction(c, 2 * d + 1) * area() * (e * un + (modelB() ? 1.0 : e) * rc);
                } else if (d == 2 && topLayer(c)) {
                    mFlux[c][2] = section(c) * area() * mEps[c] * mU[c].z;
                } else {
                    mFlux[c][std::size_t(d)] = 0.0;
                }
            }
        });
        std::vector<double> b(n), phiv;
        forCells(n, [&](std::size_t c) { b[c] = (rho / dt) * divergence(c, t, dt, epsOld); });
        const int iterations = mPressure->solve(b, phiv, mSettings.pressureTolerance);
        forCells(n, [&](std::size_t c) {
            for (int d = 0; d < 3; ++d) {
                const auto nb = g.neighbors(c)[std::size_t(2 * d + 1)];
                if (nb >= 0)
                    mFlux[c][std::size_t(d)] -=
                        (dt / rho) * mPressure->coefficient(c, 2 * d + 1) * (phiv[std::size_t(nb)] - phiv[c]);
                else if (d == 2 && topLayer(c))
                    mFlux[c][2] -= (dt / rho) * mPressure->outletCoefficient(c) * (0.0 - phiv[c]);
            }
        });
        forCells(n,
                 [&](std::size_t c) { mU[c] -= (dt / (rho * mEps[c]) * pressureWeight(c)) * cellGradient(phiv, c); });
        forCells(n, [&](std::size_t c) { mP[c] += phiv[c]; });
        return iterations;
    }

    /// Net outflow of eps u from cell c plus V_c d eps/dt [m^3/s].
    double divergence(std::size_t c, double t, double dt, const std::vector<double>& epsOld) const
    {
        const Grid& g = *mGrid;
        double div = mFlux[c][0] + mFlux[c][1] + mFlux[c][2];
        for (int d = 0; d < 3; ++d) {
            const auto lo = g.neighbors(c)[std::size_t(2 * d)];
            if (lo >= 0)
                div -= mFlux[std::size_t(lo)][std::size_t(d)];
            else if (d == 2 && bottom(c))
                div -= mFluid.superficialVelocity(t) * section(c) * area();
        }
        if (mSettings.voidFractionRate) div += g.openVolume(c) * (mEps[c] - epsOld[c]) / dt;
        return div;
    }

    double continuityResidual(double t, double dt, const std::vector<double>& epsOld) const
    {
        double worst = 0.0;
        for (std::size_t c = 0; c < mGrid->size(); ++c) worst = std::max(worst, std::abs(divergence(c, t, dt, epsOld)));
        const double inflow = std::max(1e-30, mFluid.superficialVelocity(t) * mGrid->region().crossSection());
        return worst / inflow;
    }

    double pressureDrop() const
    {
        // Inlet pressure: the bottom cells extrapolated h/2 down, area-weighted; minus the
        // hydrostatic column, p(outlet) = 0.
        double sum = 0.0, weight = 0.0;
        for (std::size_t c = 0; c < mGrid->size(); ++c)
            if (bottom(c)) {
                const double w = section(c);
                sum += w * (mP[c] - 0.5 * mGrid->cellSize() * mGradP[c].z);
                weight += w;
            }
        const double L = mGrid->region().zMax - mGrid->region().zMin;
        return sum / weight + mFluid.density * mFluid.gravity.z * L;
    }

    void updateFields(CellFields& fields)
    {
        buildViscous(mViscousPlain, false); // for div tau, with this step's nu_t
        if (mInverseEps.size() != mEps.size()) rebuildViscous();
        const std::size_t n = mGrid->size();
        mGradP.resize(n);
        forCells(n, [&](std::size_t c) { mGradP[c] = cellGradient(mP, c); });
        fields.velocity = mU;
        fields.pressureGradient = mGradP;
        // div tau = mu lap u, from the same stencil without eps.
        std::vector<double> y(3 * n), lap(3 * n);
        forCells(n, [&](std::size_t c) {
            for (int d = 0; d < 3; ++d) y[3 * c + std::size_t(d)] = mEps[c] * mU[c][d];
        });
        viscousPart(mTime, y.data(), lap.data(), mViscousPlain);
        if (mTurbulence) {
            fields.turbulentKineticEnergy = mTurbulence->k();
            fields.dissipationRate = mTurbulence->epsilon();
        }
        fields.viscousStress.resize(n);
        forCells(n, [&](std::size_t c) {
            fields.viscousStress[c] = mFluid.density * Vec3{lap[3 * c], lap[3 * c + 1], lap[3 * c + 2]};
        });
    }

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
    ImplicitMomentum mImplicitMomentum;
    const std::vector<double>* mEpsOld = nullptr; ///< eps at the start of the fluid step
    double mDt = 1.0;
    std::vector<Vec3> mU, mGradP, mDrag;
    std::vector<std::array<double, 3>> mFlux; ///< volume fluxes of eps u through the +x, +y, +z faces [m^3/s]
};

} // namespace

std::unique_ptr<FluidModel> makeVolumeAveragedModel(const VolumeAveragedSettings& settings)
{
    return std::make_unique<VolumeAveraged>(settings);
}

} // namespace pellet::fluid
