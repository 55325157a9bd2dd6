#pragma once
/// @file kicks.hpp
/// The half kicks of velocity Verlet, written once over a lane policy. OneLane is a particle at
/// a time. FourLanes is four particles at a time in SIMD vectors: their Vec3 columns are read as
/// the 12 doubles they are, in three vectors of four (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3),
/// and each particle's scalar (its mass, its flag) is spread over the lanes of its components
/// with one permute per vector. A kick is the same operation on every component, so no
/// component needs to move; only the displacement's norm, a sum over a particle's components,
/// gathers them. Each lane does the operations of the one-particle kick in its order, so a
/// particle gets the same bits in either path. (GCC's own vectoriser transposes whole Vec3
/// columns instead, and its permutes cost more than they save.)

#include "pellet/engine/particle_store.hpp"

#include <cstdint>
#include <cstring>

// Vectors pass only through these inline functions, never across a library's interface: GCC's
// note that their ABI depends on the instruction set is moot here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace pellet::kicks {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 columns are read as arrays of doubles");

struct OneLane {
    static constexpr std::size_t kWidth = 1;
    using Value = double; ///< one scalar a particle
    using Mask = bool;
    using Spread = double; ///< a particle's scalar, as it multiplies its Vec3
    using SpreadMask = bool;
    using V3 = Vec3;
    static Value load(const double* p) { return *p; }
    static V3 load(const Vec3* p) { return *p; }
    static void store(Vec3* p, const V3& v) { *p = v; }
    static Mask fixed(const std::uint8_t* flags) { return (*flags & kFlagFixed) != 0; }
    static Spread spread(Value v) { return v; }
    static SpreadMask spread(Mask m) { return m; }
    static V3 select(SpreadMask m, const V3& a, const V3& b) { return m ? a : b; }
    static Value select(Mask m, Value a, Value b) { return m ? a : b; }
    static V3 zero() { return {}; }
    static SpreadMask none() { return false; }
    /// 0 for a finite vector, NaN otherwise (the probes' terms).
    static Value probe(SpreadMask skip, const V3& v) { return skip ? 0.0 : 0.0 * (v.x + v.y + v.z); }
    static Value norm2(const V3& v) { return pellet::norm2(v); }
    static Mask less(Value a, Value b) { return a < b; }
    static Mask andNot(Mask a, Mask b) { return a && !b; }
    static double maximum(Value v) { return v; }
    static double sum(Value v) { return v; }
};

struct FourLanes {
    static constexpr std::size_t kWidth = 4;
    using Value = double __attribute__((vector_size(32))); ///< four particles' scalars
    using Mask = std::int64_t __attribute__((vector_size(32)));
    /// Four particles' Vec3 as their 12 doubles, or a scalar spread over those components.
    template <class T> struct Three {
        T a, b, c;
    };
    using V3 = Three<Value>;
    using Spread = Three<Value>;
    using SpreadMask = Three<Mask>;

    static Value load(const double* p)
    {
        Value v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
    static V3 load(const Vec3* p)
    {
        const double* d = &p->x;
        return {load(d), load(d + 4), load(d + 8)};
    }
    static void store(Vec3* p, const V3& v)
    {
        double* d = &p->x;
        std::memcpy(d, &v.a, sizeof v.a);
        std::memcpy(d + 4, &v.b, sizeof v.b);
        std::memcpy(d + 8, &v.c, sizeof v.c);
    }
    static Mask fixed(const std::uint8_t* flags)
    {
        Mask m;
        for (int l = 0; l < 4; ++l) m[l] = (flags[l] & kFlagFixed) != 0 ? -1 : 0;
        return m;
    }
    /// Particle k's scalar on the lanes of its components: s0 s0 s0 s1 | s1 s1 s2 s2 | s2 s3 s3 s3.
    template <class T> static Three<T> spread(const T& s)
    {
        return {__builtin_shufflevector(s, s, 0, 0, 0, 1), __builtin_shufflevector(s, s, 1, 1, 2, 2),
                __builtin_shufflevector(s, s, 2, 3, 3, 3)};
    }
    static V3 zero() { return V3{Value{}, Value{}, Value{}}; }
    static SpreadMask none() { return SpreadMask{Mask{}, Mask{}, Mask{}}; }
    static V3 select(const SpreadMask& m, const V3& x, const V3& y)
    {
        return {m.a ? x.a : y.a, m.b ? x.b : y.b, m.c ? x.c : y.c};
    }
    static Value select(const Mask& m, const Value& x, const Value& y) { return m ? x : y; }
    static Value probe(const SpreadMask& skip, const V3& v)
    {
        const Value z{};
        return (skip.a ? z : 0.0 * v.a) + (skip.b ? z : 0.0 * v.b) + (skip.c ? z : 0.0 * v.c);
    }
    /// Each particle's x x + y y + z z, in that order, as one-particle norm2.
    static Value norm2(const V3& v)
    {
        const V3 q{v.a * v.a, v.b * v.b, v.c * v.c};
        const Value x = __builtin_shufflevector(__builtin_shufflevector(q.a, q.b, 0, 3, 6, 0), q.c, 0, 1, 2, 5);
        const Value y = __builtin_shufflevector(__builtin_shufflevector(q.a, q.b, 1, 4, 7, 0), q.c, 0, 1, 2, 6);
        const Value z = __builtin_shufflevector(__builtin_shufflevector(q.a, q.b, 2, 5, 0, 0), q.c, 0, 1, 4, 7);
        return x + y + z;
    }
    static Mask less(const Value& x, const Value& y) { return x < y; }
    static Mask andNot(const Mask& x, const Mask& y) { return x & ~y; }
    static double maximum(const Value& v)
    {
        double m = v[0];
        for (int l = 1; l < 4; ++l) m = m < v[l] ? v[l] : m;
        return m;
    }
    static double sum(const Value& v) { return v[0] + v[1] + v[2] + v[3]; }
};

inline FourLanes::V3 operator+(const FourLanes::V3& x, const FourLanes::V3& y)
{
    return {x.a + y.a, x.b + y.b, x.c + y.c};
}
inline FourLanes::V3 operator-(const FourLanes::V3& x, const FourLanes::V3& y)
{
    return {x.a - y.a, x.b - y.b, x.c - y.c};
}
inline FourLanes::V3 operator*(const FourLanes::Spread& s, const FourLanes::V3& v)
{
    return {s.a * v.a, s.b * v.b, s.c * v.c};
}
inline FourLanes::V3 operator*(double s, const FourLanes::V3& v) { return {s * v.a, s * v.b, s * v.c}; }

/// The columns the kicks read and write, as raw pointers held in registers: through the
/// store's vectors, every double written could alias the time step or a reduction's partial,
/// which were then reloaded (or kept on the stack) at every particle.
template <bool Implicit> struct Columns {
    Vec3* __restrict velocity;
    Vec3* __restrict omega;
    Vec3* __restrict force; // zeroed by the first half kick
    Vec3* __restrict torque;
    Vec3* __restrict position;
    const double* __restrict invMass;
    const double* __restrict invInertia;
    const std::uint8_t* __restrict flags;
    const double* __restrict coefficient; // implicit force (Implicit only)
    const Vec3* __restrict target;
    Vec3* __restrict impulse;

    explicit Columns(ParticleStore& P)
        : Columns(P, Implicit ? P.implicitForce.kickColumns() : ImplicitForce::KickColumns{})
    {
    }
    Columns(ParticleStore& P, const ImplicitForce::KickColumns& k)
        : velocity(P.velocity.data()), omega(P.omega.data()), force(P.force.data()), torque(P.torque.data()),
          position(P.position.data()), invMass(P.invMass.data()), invInertia(P.invInertia.data()),
          flags(P.flags.data()), coefficient(k.coefficient), target(k.target), impulse(k.impulse)
    {
    }
};

/// v += h F/m and omega += h T/I for the L::kWidth particles from i, with the store's implicit
/// linear force K (u - v) (if enabled) taken at the new velocity:
/// v' = (v + h F/m + h (K/m) u) / (1 + h K/m); its impulse h K (u - v') is recorded. A fixed
/// particle keeps its velocity and spin but still records the impulse (a frozen bed's drag).
/// Returns the new velocities.
template <class L, bool Implicit>
inline typename L::V3 kick(const Columns<Implicit>& c, std::size_t i, double h, const typename L::SpreadMask& fixed)
{
    using V3 = typename L::V3;
    const typename L::Value invMass = L::load(c.invMass + i);
    const V3 v0 = L::load(c.velocity + i), w0 = L::load(c.omega + i);
    V3 kicked;
    if constexpr (Implicit) {
        const typename L::Value hk = h * L::load(c.coefficient + i) * invMass;
        kicked = L::spread(1.0 / (1.0 + hk)) *
                 (v0 + L::spread(h * invMass) * L::load(c.force + i) + L::spread(hk) * L::load(c.target + i));
    } else {
        kicked = v0 + L::spread(h * invMass) * L::load(c.force + i);
    }
    const V3 v = L::select(fixed, v0, kicked);
    L::store(c.velocity + i, v);
    L::store(c.omega + i, L::select(fixed, w0, w0 + L::spread(h * L::load(c.invInertia + i)) * L::load(c.torque + i)));
    if constexpr (Implicit)
        L::store(c.impulse + i,
                 L::load(c.impulse + i) + L::spread(h * L::load(c.coefficient + i)) * (L::load(c.target + i) - v));
    return v;
}

/// The first half kick and the drift of the L::kWidth particles from i; the forces and torques
/// are zeroed for the step's sums (used up, and in cache). max2 gathers the largest squared
/// displacement since the list's build, probe a finiteness probe of the positions.
template <class L, bool Implicit>
inline void firstHalf(const Columns<Implicit>& c, const Vec3* ref, std::size_t i, double h, double dt,
                      typename L::Value& max2, typename L::Value& probe)
{
    const typename L::Mask fixed = L::fixed(c.flags + i);
    const typename L::SpreadMask fixedSpread = L::spread(fixed);
    const typename L::V3 v = kick<L, Implicit>(c, i, h, fixedSpread);
    L::store(c.force + i, L::zero());
    L::store(c.torque + i, L::zero());
    const typename L::V3 x0 = L::load(c.position + i);
    const typename L::V3 x = L::select(fixedSpread, x0, x0 + dt * v);
    L::store(c.position + i, x);
    probe = probe + L::probe(fixedSpread, x);
    const typename L::Value d2 = L::norm2(x - L::load(ref + i));
    max2 = L::select(L::andNot(L::less(max2, d2), fixed), d2, max2);
}

/// The second half kick of the L::kWidth particles from i; probe gathers a finiteness probe of
/// the new state (a NaN or an infinity propagates through the sum).
template <class L, bool Implicit>
inline void secondHalf(const Columns<Implicit>& c, std::size_t i, double h, typename L::Value& probe)
{
    const typename L::V3 v = kick<L, Implicit>(c, i, h, L::spread(L::fixed(c.flags + i)));
    probe = probe + L::probe(L::none(), v + L::load(c.omega + i) + L::load(c.position + i));
}

} // namespace pellet::kicks

#pragma GCC diagnostic pop
