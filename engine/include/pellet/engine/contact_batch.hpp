#pragma once
/// @file contact_batch.hpp
/// A batch of contacts for one evaluation of the law in SIMD lanes. The kernels find touching
/// contacts one by one, store each contact's coefficients and history as a lane of columns here
/// and its indices (with what the scan computed) in lanes of their own, and evaluate a full
/// batch at once, reading the particles' columns by those indices: the geometry, the law's
/// chain of square roots and divisions and the torques then run at the vector units'
/// throughput instead of one contact's latency at a time (docs/ARCHITECTURE.md, "Contact
/// kernels"). Every evaluation covers all kWidth lanes, the unused ones holding an earlier
/// contact's inputs, so that each contact goes through the same instructions whatever its lane
/// or the batch's fill: the results do not depend on how contacts fall into batches.

#include "pellet/engine/contact_model.hpp"

#include <cstdint>

namespace pellet {

template <RollingLaw R> struct ContactBatch {
    static constexpr int kWidth = 8;
    int count = 0;
    // Inputs: coefficients, history (updated in place).
    double eStar[kWidth]{}, gStar[kWidth]{}, damping[kWidth]{}, tangentialDamping[kWidth]{};
    double friction[kWidth]{}, rollingFriction[kWidth]{};
    double xiX[kWidth]{}, xiY[kWidth]{}, xiZ[kWidth]{}, stiffness[kWidth]{};
    double rollX[kWidth]{}, rollY[kWidth]{}, rollZ[kWidth]{};
    // Outputs.
    double fx[kWidth]{}, fy[kWidth]{}, fz[kWidth]{}, fn[kWidth]{};

    bool full() const { return count == kWidth; }

    /// Stores a contact's coefficients and history in the next lane and returns the lane; its
    /// indices are the caller's lanes' to store.
    int add(const PairCoefficients& c, const ContactHistory& h)
    {
        setCoefficients(count, c);
        return add(h);
    }
    /// Stores a contact's history only, for lanes whose coefficients are already in place
    /// (setCoefficients(c): every contact of the kernel has the same pair of materials).
    int add(const ContactHistory& h)
    {
        const int k = count++;
        xiX[k] = h.tangential.x, xiY[k] = h.tangential.y, xiZ[k] = h.tangential.z, stiffness[k] = h.stiffness;
        if constexpr (R != RollingLaw::None) rollX[k] = h.rolling.x, rollY[k] = h.rolling.y, rollZ[k] = h.rolling.z;
        return k;
    }
    void setCoefficients(const PairCoefficients& c)
    {
        for (int k = 0; k < kWidth; ++k) setCoefficients(k, c);
    }
    void setCoefficients(int k, const PairCoefficients& c)
    {
        eStar[k] = c.eStar, gStar[k] = c.gStar, damping[k] = c.dampingFactor;
        tangentialDamping[k] = c.tangentialDampingFactor, friction[k] = c.friction;
        if constexpr (R != RollingLaw::None) rollingFriction[k] = c.rollingFriction;
    }

    Vec3 force(int k) const { return {fx[k], fy[k], fz[k]}; }
    ContactHistory history(int k) const
    {
        return {{xiX[k], xiY[k], xiZ[k]}, {rollX[k], rollY[k], rollZ[k]}, stiffness[k]};
    }

    /// Evaluates the law in every lane, on the geometry in.geometry(k), and hands each lane's
    /// geometry and force to in.store(k, g, f) in the same loop (the torques, with the rolling
    /// torque): lanes that derive the geometry from the particles' columns keep it in vector
    /// registers instead of storing it and reading it back. Forces, F_n and histories are
    /// stored in the batch's lanes. Never inlined: inlined into a kernel that holds the batch
    /// thread_local, the loop no longer vectorised.
    template <NormalLaw N, NormalDamping D, class Lanes>
    [[gnu::noinline]] void evaluate(const ContactModel& model, double dt, Lanes& in)
    {
#pragma GCC ivdep // in's lanes are not these
        for (int k = 0; k < kWidth; ++k) {
            const ContactGeometry g = in.geometry(k);
            PairCoefficients c;
            c.eStar = eStar[k], c.gStar = gStar[k], c.dampingFactor = damping[k];
            c.tangentialDampingFactor = tangentialDamping[k], c.friction = friction[k];
            c.rollingFriction = rollingFriction[k];
            ContactHistory h = history(k);
            const ContactForce f = evaluateContact<N, D, R>(model, c, g, h, dt);
            fx[k] = f.force.x, fy[k] = f.force.y, fz[k] = f.force.z, fn[k] = f.normalForce;
            xiX[k] = h.tangential.x, xiY[k] = h.tangential.y, xiZ[k] = h.tangential.z, stiffness[k] = h.stiffness;
            if constexpr (R != RollingLaw::None) rollX[k] = h.rolling.x, rollY[k] = h.rolling.y, rollZ[k] = h.rolling.z;
            in.store(k, g, f);
        }
    }
};

} // namespace pellet
