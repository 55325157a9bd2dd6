#include "pressure.hpp"

#include "fast_reductions.hpp"

#include "pellet/engine/parallel.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_pcg.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pellet::fluid {

struct PressureEquation::Sundials {
    SUNContext ctx = nullptr;
    SUNLinearSolver pcg = nullptr;
    N_Vector phi = nullptr, rhs = nullptr;
};

namespace {
void check(int flag, const char* what)
{
    if (flag < 0)
        throw std::runtime_error(std::string("pressure equation: SUNDIALS ") + what + " failed (" +
                                 std::to_string(flag) + ")");
}
} // namespace

PressureEquation::PressureEquation(const Grid& grid, Preconditioner preconditioner) : mGrid(grid), mSun(new Sundials)
{
    if (preconditioner == Preconditioner::Multigrid) mMultigrid = std::make_unique<AggregationMultigrid>(grid);
    check(SUNContext_Create(nullptr, &mSun->ctx), "context");
    mSun->phi = N_VNew_Serial(sunindextype(grid.size()), mSun->ctx);
    mSun->rhs = N_VNew_Serial(sunindextype(grid.size()), mSun->ctx);
    useFastReductions(mSun->phi); // before PCG clones its work vectors from it
    useFastReductions(mSun->rhs);
    mSun->pcg = SUNLinSol_PCG(mSun->phi, SUN_PREC_LEFT, 2000, mSun->ctx);
    check(SUNLinSolSetATimes(mSun->pcg, this, [](void* s, N_Vector v, N_Vector z) { return times(s, v, z); }),
          "PCG ATimes");
    check(SUNLinSolSetPreconditioner(
              mSun->pcg, this, nullptr,
              [](void* s, N_Vector r, N_Vector z, sunrealtype tol, int lr) { return precondition(s, r, z, tol, lr); }),
          "PCG preconditioner");
    check(SUNLinSolInitialize(mSun->pcg), "PCG initialize");
}

PressureEquation::~PressureEquation()
{
    SUNLinSolFree(mSun->pcg);
    N_VDestroy(mSun->phi);
    N_VDestroy(mSun->rhs);
    SUNContext_Free(&mSun->ctx);
    delete mSun;
}

void PressureEquation::assemble(const std::vector<double>& eps)
{
    const Grid& g = mGrid;
    const std::size_t n = g.size();
    const double h = g.cellSize(), area = h * h;
    mCoef.assign(n, {0, 0, 0, 0, 0, 0});
    mOutlet.assign(n, 0.0);
    mDiag.assign(n, 0.0);
    for (std::size_t c = 0; c < n; ++c) {
        for (int f = 0; f < 6; ++f) {
            const auto nb = g.neighbors(c)[std::size_t(f)];
            if (nb < 0) continue;
            mCoef[c][std::size_t(f)] = g.faceFraction(c, f) * area / h * 0.5 * (eps[c] + eps[std::size_t(nb)]);
            mDiag[c] += mCoef[c][std::size_t(f)];
        }
        if (g.layer(c) == g.layers() - 1) {
            const double section = g.openFraction()[c]; // whole layers: area fraction = volume fraction
            mDiag[c] += (mOutlet[c] = section * area / (0.5 * h) * eps[c]);
        }
    }
    if (mMultigrid) {
        mMultigrid->setup(mDiag, mCoef);
        return;
    }
    // A_c: a layer's diagonal is what its cells couple to other layers and to the outlet (the
    // couplings within the layer cancel); the off-diagonal is minus the summed axial couplings.
    const int L = g.layers();
    std::vector<double> diag(std::size_t(L), 0.0), lower(std::size_t(L), 0.0);
    for (std::size_t c = 0; c < n; ++c) {
        const auto l = std::size_t(g.layer(c));
        diag[l] += mCoef[c][4] + mCoef[c][5] + mOutlet[c];
        lower[l] += mCoef[c][4]; // to the layer below
    }
    mCoarsePivot.assign(std::size_t(L), 0.0);
    mCoarseLower = lower;
    for (int l = 0; l < L; ++l) {
        const auto k = std::size_t(l);
        mCoarsePivot[k] = diag[k] - (l > 0 ? lower[k] * lower[k] / mCoarsePivot[k - 1] : 0.0);
    }
    mCoarseR.assign(std::size_t(L), 0.0);
    mCoarseX.assign(std::size_t(L), 0.0);
}

int PressureEquation::times(void* self, void* vv, void* zz)
{
    auto& m = *static_cast<PressureEquation*>(self);
    const double* x = N_VGetArrayPointer(static_cast<N_Vector>(vv));
    double* y = N_VGetArrayPointer(static_cast<N_Vector>(zz));
    forEachIndex(
        m.mGrid.size(),
        [&](std::size_t c) {
            double s = m.mDiag[c] * x[c];
            for (int f = 0; f < 6; ++f)
                if (const auto nb = m.mGrid.neighbors(c)[std::size_t(f)]; nb >= 0)
                    s -= m.mCoef[c][std::size_t(f)] * x[nb];
            y[c] = s;
        },
        kLightInlineMax);
    return 0;
}

/// Two-level additive preconditioner z = D^-1 r + R^T A_c^-1 R r (both parts SPD). Jacobi alone
/// took 352 PCG iterations on the reference bed's 12 320 cells; a line preconditioner along the
/// axis, tried, saved only 16 %: the slow modes are the layer-uniform ones, which the coarse part
/// solves exactly.
int PressureEquation::precondition(void* self, void* rr, void* zz, double, int)
{
    auto& m = *static_cast<PressureEquation*>(self);
    const double* r = N_VGetArrayPointer(static_cast<N_Vector>(rr));
    double* z = N_VGetArrayPointer(static_cast<N_Vector>(zz));
    if (m.mMultigrid)
        m.mMultigrid->apply(r, z);
    else
        m.twoLevel(r, z);
    return 0;
}

void PressureEquation::twoLevel(const double* a, double* b)
{
    const Grid& g = mGrid;
    const int L = g.layers();
    std::fill(mCoarseR.begin(), mCoarseR.end(), 0.0);
    for (std::size_t c = 0; c < g.size(); ++c) mCoarseR[std::size_t(g.layer(c))] += a[c];
    // L D L^T of the tridiagonal A_c (off-diagonals -lower): forward, then backward.
    auto& x = mCoarseX;
    for (int l = 0; l < L; ++l) {
        const auto k = std::size_t(l);
        x[k] = mCoarseR[k] + (l > 0 ? mCoarseLower[k] * x[k - 1] / mCoarsePivot[k - 1] : 0.0);
    }
    for (int l = L - 1; l >= 0; --l) {
        const auto k = std::size_t(l);
        x[k] = (x[k] + (l + 1 < L ? mCoarseLower[k + 1] * x[k + 1] : 0.0)) / mCoarsePivot[k];
    }
    for (std::size_t c = 0; c < g.size(); ++c) b[c] = a[c] / mDiag[c] + x[std::size_t(g.layer(c))];
}

int PressureEquation::solve(const std::vector<double>& b, std::vector<double>& phi, double relativeTolerance)
{
    // The SPD form: A phi = -b with A = diag - off-diagonals.
    double* r = N_VGetArrayPointer(mSun->rhs);
    double norm = 0.0;
    for (std::size_t c = 0; c < b.size(); ++c) {
        r[c] = -b[c];
        norm += b[c] * b[c];
    }
    N_VConst(0.0, mSun->phi);
    check(SUNLinSolSetup(mSun->pcg, nullptr), "PCG setup");
    const int flag = SUNLinSolSolve(mSun->pcg, nullptr, mSun->phi, mSun->rhs, relativeTolerance * std::sqrt(norm));
    if (flag != SUNLS_SUCCESS && flag != SUNLS_RES_REDUCED)
        throw std::runtime_error("pressure equation: PCG failed (flag " + std::to_string(flag) + ")");
    const double* x = N_VGetArrayPointer(mSun->phi);
    phi.assign(x, x + b.size());
    return int(SUNLinSolNumIters(mSun->pcg));
}

} // namespace pellet::fluid
