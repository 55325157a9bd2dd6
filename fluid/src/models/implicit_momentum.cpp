#include "implicit_momentum.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pellet::fluid {

namespace {

double dotAll(const std::vector<Vec3>& a, const std::vector<Vec3>& b)
{
    // Four partial sums: one running total would make every addition wait for the last.
    double s[4] = {0, 0, 0, 0};
    const std::size_t n = a.size();
    std::size_t c = 0;
    for (; c + 4 <= n; c += 4)
        for (std::size_t k = 0; k < 4; ++k) s[k] += dot(a[c + k], b[c + k]);
    for (; c < n; ++c) s[0] += dot(a[c], b[c]);
    return (s[0] + s[1]) + (s[2] + s[3]);
}

} // namespace

void ImplicitMomentum::assemble(const MomentumStep& st, const std::vector<Vec3>& u)
{
    const Grid& g = st.grid;
    const std::size_t n = g.size();
    const double area = g.cellSize() * g.cellSize();
    const ViscousStencil& S = st.viscous;
    mDiag.resize(n);
    mOff.resize(n);
    mB.resize(n);
    mNeighbor = &S.neighbor;
    const int top = g.layers() - 1;
    for (std::size_t c = 0; c < n; ++c) {
        const double inverseVolume = 1.0 / g.openVolume(c);
        const double rate = st.dragRate.empty() ? 0.0 : st.dragRate[c];
        const double inertia = st.eps[c] / st.dt + rate;
        double diag = inertia + S.diag[c];
        std::array<double, 6> off;
        for (std::size_t f = 0; f < 6; ++f) off[f] = -S.face[c][f];
        Vec3 b = inertia * u[c] + st.source[c];
        b.z += S.inlet[c] * st.inflow / st.eps[c]; // the viscous term's inlet value U / eps
        const auto& nb = g.neighbors(c);
        for (std::size_t d = 0; d < 3; ++d) {
            // Upwind advection through the +d face (out of c) and the -d face (into c).
            const double out = st.flux[c][d] * inverseVolume;
            if (nb[2 * d + 1] >= 0) {
                if (out > 0)
                    diag += out;
                else
                    off[2 * d + 1] += out;
            } else if (d == 2 && g.layer(c) == top) {
                diag += out; // the outlet: zero-gradient velocity
            }
            if (nb[2 * d] >= 0) {
                const double in = st.flux[std::size_t(nb[2 * d])][d] * inverseVolume;
                if (in > 0)
                    off[2 * d] -= in;
                else
                    diag -= in;
            } else if (d == 2 && g.layer(c) == 0) {
                const double section = g.openFraction()[c];
                b.z += st.inflow * section * area * inverseVolume * st.inflow / st.eps[c];
            }
        }
        mDiag[c] = diag;
        mOff[c] = off;
        mB[c] = b;
    }
}

void ImplicitMomentum::apply(const std::vector<Vec3>& x, std::vector<Vec3>& y) const
{
    const auto& nb = *mNeighbor;
    for (std::size_t c = 0; c < x.size(); ++c) {
        Vec3 s = mDiag[c] * x[c];
        for (std::size_t f = 0; f < 6; ++f) s += mOff[c][f] * x[nb[c][f]];
        y[c] = s;
    }
}

ImplicitMomentum::Result ImplicitMomentum::solve(const MomentumStep& step, std::vector<Vec3>& u, double tolerance)
{
    assemble(step, u);
    const std::size_t n = u.size();
    for (auto* v : {&mR, &mRHat, &mP, &mV, &mS, &mT, &mY, &mZ}) v->assign(n, Vec3{});
    // BiCGStab (van der Vorst 1992), right-preconditioned by the diagonal.
    apply(u, mR);
    for (std::size_t c = 0; c < n; ++c) mR[c] = mB[c] - mR[c];
    mRHat = mR;
    const double bNorm = std::sqrt(dotAll(mB, mB));
    const double goal = tolerance * (bNorm > 0 ? bNorm : 1.0);
    Result result;
    result.residual = std::sqrt(dotAll(mR, mR));
    double rho = 1.0, alpha = 1.0, omega = 1.0;
    constexpr int kMaxIterations = 1000;
    while (result.residual > goal) {
        if (result.iterations == kMaxIterations)
            throw std::runtime_error("implicit momentum predictor: BiCGStab did not converge in " +
                                     std::to_string(kMaxIterations) + " iterations (residual " +
                                     std::to_string(result.residual / goal * tolerance) + ")");
        const double rhoNext = dotAll(mRHat, mR);
        if (rhoNext == 0.0 || !std::isfinite(rhoNext))
            throw std::runtime_error("implicit momentum predictor: BiCGStab broke down");
        const double beta = (rhoNext / rho) * (alpha / omega);
        rho = rhoNext;
        for (std::size_t c = 0; c < n; ++c) {
            mP[c] = mR[c] + beta * (mP[c] - omega * mV[c]);
            mY[c] = (1.0 / mDiag[c]) * mP[c];
        }
        apply(mY, mV);
        alpha = rho / dotAll(mRHat, mV);
        for (std::size_t c = 0; c < n; ++c) mS[c] = mR[c] - alpha * mV[c];
        ++result.iterations;
        if (std::sqrt(dotAll(mS, mS)) <= goal) {
            for (std::size_t c = 0; c < n; ++c) u[c] += alpha * mY[c];
            mR = mS;
            break;
        }
        for (std::size_t c = 0; c < n; ++c) mZ[c] = (1.0 / mDiag[c]) * mS[c];
        apply(mZ, mT);
        const double tt = dotAll(mT, mT);
        omega = tt > 0.0 ? dotAll(mT, mS) / tt : 0.0;
        if (omega == 0.0) throw std::runtime_error("implicit momentum predictor: BiCGStab stagnated");
        for (std::size_t c = 0; c < n; ++c) {
            u[c] += alpha * mY[c] + omega * mZ[c];
            mR[c] = mS[c] - omega * mT[c];
        }
        result.residual = std::sqrt(dotAll(mR, mR));
    }
    result.residual = std::sqrt(dotAll(mR, mR)) / (bNorm > 0 ? bNorm : 1.0);
    return result;
}

} // namespace pellet::fluid
