#pragma once
// A 7-point system on the fluid grid's cells, (A x)_c = diag_c x_c + sum_f off_cf x_nb(c,f), for
// a scalar field (double) or one matrix shared by the three components of a vector field (Vec3),
// and its solution by BiCGStab (van der Vorst 1992) right-preconditioned by the diagonal. The
// implicit-Euler steps of momentum and of k-epsilon build such systems: upwind advection makes
// them non-symmetric, so PCG does not apply.
#include "pellet/engine/parallel.hpp"
#include "pellet/engine/vec3.hpp"
#include "pellet/fluid/grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pellet::fluid {

struct StencilMatrix {
    std::vector<double> diag;
    std::vector<std::array<double, 6>> off;             ///< 0 where no neighbour
    std::vector<std::array<std::uint32_t, 6>> neighbor; ///< the cell itself where none

    void resize(std::size_t n) { diag.resize(n), off.resize(n), neighbor.resize(n); }
};

/// Adds, to row c of a system in units of [field x m^3/s], the upwind advection by the face
/// volume fluxes F (through each cell's +x, +y, +z faces); out through the outlet with the
/// cell's own value (zero gradient). Returns whether c has an inlet face, whose inflow (the
/// inlet's value times its volume flux) belongs on the caller's right-hand side.
inline bool addUpwindAdvection(const Grid& g, const std::vector<std::array<double, 3>>& flux, std::size_t c,
                               double& diag, std::array<double, 6>& off)
{
    const auto& nb = g.neighbors(c);
    bool inlet = false;
    for (std::size_t d = 0; d < 3; ++d) {
        const double out = flux[c][d];
        if (nb[2 * d + 1] >= 0) {
            if (out > 0)
                diag += out;
            else
                off[2 * d + 1] += out;
        } else if (d == 2 && g.layer(c) == g.layers() - 1) {
            diag += out;
        }
        if (nb[2 * d] >= 0) {
            const double in = flux[std::size_t(nb[2 * d])][d];
            if (in > 0)
                off[2 * d] -= in;
            else
                diag -= in;
        } else if (d == 2 && g.layer(c) == 0) {
            inlet = true;
        }
    }
    return inlet;
}

namespace detail {
inline double dotOf(double a, double b) { return a * b; }
inline double dotOf(const Vec3& a, const Vec3& b) { return dot(a, b); }

/// Two sums taken in one pass, each in the tree deterministicSum builds: the same bits as two
/// separate sums.
struct SumPair {
    double first = 0.0, second = 0.0;
    SumPair& operator+=(const SumPair& o)
    {
        first += o.first, second += o.second;
        return *this;
    }
};

} // namespace detail

/// f(c) for every cell, in parallel: each call writes only cell c's entries (loops of a few
/// nanoseconds a cell, so inline up to kLightInlineMax cells).
template <class F> void forCells(std::size_t n, F&& f) { forEachIndex(n, f, kLightInlineMax); }

/// Work vectors of the solver, kept between calls.
template <class T> struct BiCGStabWork {
    std::vector<T> r, rHat, p, v, s, t, y, z;
};

template <class T> T stencilRow(const StencilMatrix& A, const std::vector<T>& x, std::size_t c)
{
    T s = A.diag[c] * x[c];
    for (std::size_t f = 0; f < 6; ++f) s += A.off[c][f] * x[A.neighbor[c][f]];
    return s;
}

template <class T> void applyStencil(const StencilMatrix& A, const std::vector<T>& x, std::vector<T>& y)
{
    forCells(x.size(), [&](std::size_t c) { y[c] = stencilRow(A, x, c); });
}

/// Solves A x = b from x (the initial guess) until the residual ||b - A x|| is `tolerance` times
/// the initial guess's (or 1e-14 ||b||). Relative to the initial residual, not to ||b||: in an
/// implicit time step b is dominated by the old state's V q^n/dt, and a residual relative to it
/// would leave an error of tolerance q^n/dt in the balance of the terms that move q, which at a
/// steady state is far larger than those terms' own error. `who` names the solve in the error
/// thrown when it breaks down or does not converge in 1000 iterations. Returns the iterations.
/// Each product with A or the diagonal is fused with the vector updates and the sums that use
/// it (five passes over the cells an iteration); the sums are in a tree fixed by the size alone
/// (deterministicSum), so the same bits on any number of threads.
template <class T>
int solveBiCGStab(const StencilMatrix& A, const std::vector<T>& b, std::vector<T>& x, double tolerance,
                  BiCGStabWork<T>& w, const char* who)
{
    using detail::dotOf;
    using detail::SumPair;
    const std::size_t n = x.size();
    for (auto* v : {&w.r, &w.rHat, &w.s, &w.t, &w.y, &w.z}) v->resize(n); // written before read
    w.p.assign(n, T{}), w.v.assign(n, T{});
    const SumPair start = deterministicSum<SumPair>(n, [&](std::size_t c) {
        w.r[c] = b[c] - stencilRow(A, x, c);
        w.rHat[c] = w.r[c];
        return SumPair{dotOf(b[c], b[c]), dotOf(w.r[c], w.r[c])};
    });
    const double bNorm = std::sqrt(start.first), scale = bNorm > 0 ? bNorm : 1.0;
    double residual = std::sqrt(start.second), rho = 1.0, alpha = 1.0, omega = 1.0;
    double rhoNext = start.second; // rHat . r, with rHat = r
    const double goal = std::max(tolerance * residual, 1e-14 * scale);
    auto fail = [&](const std::string& why) { throw std::runtime_error(std::string(who) + ": BiCGStab " + why); };
    int iterations = 0;
    constexpr int kMaxIterations = 1000;
    while (residual > goal) {
        if (iterations == kMaxIterations)
            fail("did not converge in 1000 iterations (residual " + std::to_string(residual / scale) + ")");
        if (rhoNext == 0.0 || !std::isfinite(rhoNext)) fail("broke down");
        const double beta = (rhoNext / rho) * (alpha / omega);
        rho = rhoNext;
        forCells(n, [&](std::size_t c) {
            w.p[c] = w.r[c] + beta * (w.p[c] - omega * w.v[c]);
            w.y[c] = (1.0 / A.diag[c]) * w.p[c];
        });
        alpha = rho / deterministicSum<double>(n, [&](std::size_t c) {
                    w.v[c] = stencilRow(A, w.y, c);
                    return dotOf(w.rHat[c], w.v[c]);
                });
        const double ss = deterministicSum<double>(n, [&](std::size_t c) {
            w.s[c] = w.r[c] - alpha * w.v[c];
            w.z[c] = (1.0 / A.diag[c]) * w.s[c];
            return dotOf(w.s[c], w.s[c]);
        });
        ++iterations;
        if (std::sqrt(ss) <= goal) {
            forCells(n, [&](std::size_t c) { x[c] += alpha * w.y[c]; });
            residual = std::sqrt(ss);
            break;
        }
        const SumPair tt = deterministicSum<SumPair>(n, [&](std::size_t c) {
            w.t[c] = stencilRow(A, w.z, c);
            return SumPair{dotOf(w.t[c], w.t[c]), dotOf(w.t[c], w.s[c])};
        });
        omega = tt.first > 0.0 ? tt.second / tt.first : 0.0;
        if (omega == 0.0) fail("stagnated");
        const SumPair rr = deterministicSum<SumPair>(n, [&](std::size_t c) {
            x[c] += alpha * w.y[c] + omega * w.z[c];
            w.r[c] = w.s[c] - omega * w.t[c];
            return SumPair{dotOf(w.r[c], w.r[c]), dotOf(w.rHat[c], w.r[c])};
        });
        residual = std::sqrt(rr.first);
        rhoNext = rr.second;
    }
    return iterations;
}

} // namespace pellet::fluid
