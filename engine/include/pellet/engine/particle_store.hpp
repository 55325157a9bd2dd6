#pragma once
/// @file particle_store.hpp
/// The particles as a structure of arrays: one contiguous column per attribute. The solver
/// state (position, velocity, angular velocity, force, torque) is kept apart from the
/// per-particle constants and the bookkeeping columns so that hot loops touch only what they
/// use. Particles are addressed by index in loops; the stable id survives reordering.

#include "pellet/engine/vec3.hpp"

#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

namespace pellet {

using ParticleId = std::uint32_t;

enum ParticleFlags : std::uint8_t {
    kFlagNone = 0,
    kFlagFixed = 1, ///< not moved by the integrator (velocity and spin stay as set)
};

/// An optional linear force F = K (target - v) on each particle, integrated implicitly in both
/// half kicks so that it stays stable when the response time m/K is shorter than dt (a fluid's
/// drag). Its protocol, one writer per part:
/// - the plugin that owns it (the fluid coupling) sets K and the target in its force phase, set();
/// - the integrator applies it in every kick at the new velocity and adds the momentum it gave
///   to the particle's impulse (through kickColumns(), for the kicks alone);
/// - the plugin takes the accumulated impulse at its own cadence with takeImpulse(), which
///   clears it, and hands it back to its field (the fluid's momentum exchange).
/// The columns are empty, and the kicks unchanged, until ParticleStore::enableImplicitForce().
class ImplicitForce {
public:
    void set(std::size_t i, double coefficient, const Vec3& target)
    {
        mCoefficient[i] = coefficient;
        mTarget[i] = target;
    }
    double coefficient(std::size_t i) const { return mCoefficient[i]; }
    const std::vector<double>& coefficients() const { return mCoefficient; }
    const std::vector<Vec3>& impulses() const { return mImpulse; }
    /// The momentum the force gave particle i since the last take [N s]; zero from now on.
    Vec3 takeImpulse(std::size_t i)
    {
        const Vec3 j = mImpulse[i];
        mImpulse[i] = {};
        return j;
    }

    /// The integrator's access: K and the target to read, the impulse to add to.
    struct KickColumns {
        const double* coefficient;
        const Vec3* target;
        Vec3* impulse;
    };
    KickColumns kickColumns() { return {mCoefficient.data(), mTarget.data(), mImpulse.data()}; }

private:
    friend class ParticleStore;       // its columns: resized, reordered and saved with the others
    std::vector<double> mCoefficient; ///< K [kg/s]
    std::vector<Vec3> mTarget;        ///< [m/s]
    std::vector<Vec3> mImpulse;       ///< [N s]
};

/// Granular temperature of a set of velocities: (1/3) <|v - <v>|^2> [m^2/s^2], the
/// translational fluctuations with the mean motion removed (0 for none).
inline double granularTemperature(std::span<const Vec3> velocity)
{
    if (velocity.empty()) return 0.0;
    const double n = double(velocity.size());
    Vec3 mean;
    for (const Vec3& v : velocity) mean += v;
    mean = (1.0 / n) * mean;
    double sum = 0.0;
    for (const Vec3& v : velocity) sum += dot(v - mean, v - mean);
    return sum / (3.0 * n);
}

/// What is needed to create one particle. SI units.
struct ParticleInit {
    Vec3 position;
    Vec3 velocity;
    Vec3 omega;
    double radius = 0.0;  ///< [m]
    double density = 0.0; ///< [kg/m^3]
    std::uint16_t material = 0;
    std::uint8_t flags = kFlagNone;
};

struct ParticleStore {
    // Solver state.
    std::vector<Vec3> position; ///< [m]
    std::vector<Vec3> velocity; ///< [m/s]
    std::vector<Vec3> omega;    ///< angular velocity [rad/s]
    std::vector<Vec3> force;    ///< [N], total of the current step
    std::vector<Vec3> torque;   ///< [N m]
    // Per-particle constants.
    std::vector<double> radius;     ///< [m]
    std::vector<double> mass;       ///< [kg]
    std::vector<double> invMass;    ///< [1/kg], 0 for fixed particles
    std::vector<double> invInertia; ///< [1/(kg m^2)], 0 for fixed particles
    // Bookkeeping.
    std::vector<ParticleId> id;          ///< stable id, unique, survives reordering
    std::vector<std::uint16_t> material; ///< index into the material table
    std::vector<std::uint8_t> flags;

    ImplicitForce implicitForce;
    bool hasImplicitForce() const { return mImplicitForceEnabled; }
    void enableImplicitForce();

    /// The translational inertia the integrator accelerates becomes mass + extra for every free
    /// particle (invMass = 1 / (m + extra)); fixed particles keep 0, spins keep their inertia.
    /// A fluid's added mass: extra = C_a rho_f V_p, from the particle's radius.
    template <class ExtraMass> void addTranslationalInertia(ExtraMass extra)
    {
        for (std::size_t i = 0; i < size(); ++i)
            if (invMass[i] > 0.0) invMass[i] = 1.0 / (mass[i] + extra(radius[i]));
    }

    std::size_t size() const { return position.size(); }
    bool empty() const { return position.empty(); }

    /// Every per-particle column with its name (the names of the checkpoint), in one list that
    /// reordering, checkpoints and the bytes per particle go through: f(name, column) for each,
    /// the implicit force's columns only when enabled. (add() gives each column its own value,
    /// so it names them itself.)
    template <class Self, class F> static void forEachColumn(Self& self, F&& f)
    {
        f("position", self.position), f("velocity", self.velocity), f("omega", self.omega);
        f("force", self.force), f("torque", self.torque), f("radius", self.radius), f("mass", self.mass);
        f("inv_mass", self.invMass), f("inv_inertia", self.invInertia), f("id", self.id);
        f("material", self.material), f("flags", self.flags);
        if (self.mImplicitForceEnabled) {
            f("implicit_coefficient", self.implicitForce.mCoefficient);
            f("implicit_target", self.implicitForce.mTarget);
            f("implicit_impulse", self.implicitForce.mImpulse);
        }
    }
    template <class F> void forEachColumn(F&& f) { forEachColumn(*this, f); }
    template <class F> void forEachColumn(F&& f) const { forEachColumn(*this, f); }
    /// The bytes one particle takes in the columns.
    std::size_t bytesPerParticle() const
    {
        std::size_t bytes = 0;
        forEachColumn(
            [&](const char*, const auto& c) { bytes += sizeof(typename std::decay_t<decltype(c)>::value_type); });
        return bytes;
    }

    /// Appends a particle with the next free id and returns that id.
    ParticleId add(const ParticleInit& p);

    /// Reorders every column: new index k holds the particle that was at newToOld[k].
    void permute(std::span<const std::uint32_t> newToOld);

    /// Index of each id (ids are dense from 0, so this is a plain vector).
    std::vector<std::uint32_t> indexById() const;

    ParticleId nextId = 0;

private:
    bool mImplicitForceEnabled = false;
};

/// Applies a permutation to any per-particle column (new k <- old newToOld[k]).
template <class T> void permuteColumn(std::vector<T>& column, std::span<const std::uint32_t> newToOld)
{
    std::vector<T> out(column.size());
    for (std::size_t k = 0; k < newToOld.size(); ++k) out[k] = column[newToOld[k]];
    column.swap(out);
}

} // namespace pellet
