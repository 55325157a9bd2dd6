#pragma once
/// @file contact_model.hpp
/// The contact laws. A law is a normal part (Hertz or linear), a normal damping (one that
/// lets the force turn attractive, as LIGGGHTS, or one that forbids attraction and still
/// gives the requested restitution), the Mindlin-type tangential spring with Coulomb limit,
/// and an optional rolling resistance. Equations and sources: docs/contact-models.md.
///
/// The per-contact functions below are inline so that the batched kernels (contact_forces.cpp)
/// are compiled once per combination of parts and contain no indirect call per contact.

#include "pellet/engine/material.hpp"
#include "pellet/engine/vec3.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pellet {

enum class NormalLaw { Hertz, Linear };
enum class NormalDamping {
    Viscoelastic,  ///< Hertz: gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) (Tsuji, LIGGGHTS); the force may turn attractive
    NonAttractive, ///< Hertz: c = 2 gamma(e) sqrt(m* S_n) (Thornton et al. 2013), force clipped at F_n >= 0
};
enum class RollingLaw { None, ConstantTorque, SpringDashpot };

struct ContactModel {
    NormalLaw normal = NormalLaw::Hertz;
    NormalDamping damping = NormalDamping::Viscoelastic;
    RollingLaw rolling = RollingLaw::None;
    double linearStiffness = 0.0;             ///< k_n [N/m] of the linear law
    double linearTangentialRatio = 2.0 / 7.0; ///< k_t / k_n of the linear law
    double rollingDamping = 0.3;              ///< eta_r of the spring-dashpot rolling law [-]
};

/// Coefficients of one pair of materials, derived once from the table.
struct PairCoefficients {
    double eStar = 0.0;         ///< effective Young's modulus E* [Pa]
    double gStar = 0.0;         ///< effective shear modulus G* [Pa]
    double dampingFactor = 0.0; ///< c_n / sqrt(k m*): see CoefficientTable
    /// c_t / sqrt(k_n m*): the tangential dashpot's c_t / sqrt(k_t m*) times sqrt(k_t / k_n), a
    /// constant of the law (Hertz 4 G* / E*), so that one square root serves both dashpots.
    double tangentialDampingFactor = 0.0;
    double friction = 0.0;
    double rollingFriction = 0.0;
};

/// beta = ln e / sqrt(ln^2 e + pi^2); beta = -1 at e = 0 and 0 at e = 1.
double restitutionBeta(double e);
/// Thornton, Cummins & Cleary (2013) damping ratio gamma(e) for the non-attractive Hertz law.
double thorntonGamma(double e);

/// A pair table over all material pairs, for one contact model.
class CoefficientTable {
public:
    CoefficientTable() = default;
    CoefficientTable(const MaterialTable& materials, const ContactModel& model);
    const PairCoefficients& operator()(std::uint16_t a, std::uint16_t b) const { return mCoeff[a * mN + b]; }

private:
    std::size_t mN = 0;
    std::vector<PairCoefficients> mCoeff;
};

/// One contact as a law sees it.
struct ContactGeometry {
    double overlap;           ///< delta > 0 [m]
    Vec3 normal;              ///< unit normal, from j (or the wall) towards i
    Vec3 vRel;                ///< velocity of i's contact point relative to j's [m/s]
    Vec3 omegaRel;            ///< omega_i - omega_j [rad/s]
    double rEff;              ///< R* [m]
    double mEff;              ///< m* [kg]
    double rollInertia = 0.0; ///< inertia about the contact point, in series [kg m^2]
};

/// What a contact remembers between steps (zero when it is made).
struct ContactHistory {
    Vec3 tangential;        ///< accumulated tangential displacement xi [m]
    Vec3 rolling;           ///< accumulated relative rolling rotation [rad]
    double stiffness = 0.0; ///< tangential stiffness of the last step [N/m] (0: a new contact)

    /// The same contact seen from its other member: the vectors change sign.
    ContactHistory reversed() const { return {-tangential, -rolling, stiffness}; }
};

struct ContactForce {
    Vec3 force;         ///< on i [N]
    Vec3 rollingTorque; ///< on i (minus this on j) [N m]
    double normalForce; ///< signed F_n [N]
};

/// Projects a history vector onto the current tangent plane and keeps its length, so that a
/// spring carried by a rotating contact neither grows nor shrinks (as LIGGGHTS does). A zero
/// vector, or one along n, becomes zero.
inline Vec3 rotateOntoPlane(const Vec3& h, const Vec3& n)
{
    const double before = norm2(h);
    const Vec3 p = h - dot(h, n) * n;
    const double after = norm2(p);
    return p * (after > 0.0 ? std::sqrt(before / after) : 0.0);
}

/// The law for one contact. Written with selects instead of branches (both sides of each test
/// are computed), so that the batched kernels evaluate it over several contacts in SIMD lanes
/// (contact_batch.hpp) and no contact pays for a mispredicted branch.
template <NormalLaw N, NormalDamping D, RollingLaw R>
inline ContactForce evaluateContact(const ContactModel& model, const PairCoefficients& c, const ContactGeometry& g,
                                    ContactHistory& h, double dt)
{
    const Vec3& n = g.normal;
    const double vn = dot(g.vRel, n);
    const Vec3 vt = g.vRel - vn * n;

    double normalStiffness; // dF_n/d(delta): the tangent stiffness, used for damping and rolling
    double kt;
    double fn;
    double rootKM; // sqrt(k_n m*), the scale of both dashpots
    if constexpr (N == NormalLaw::Hertz) {
        const double sqrtRd = std::sqrt(g.rEff * g.overlap);
        normalStiffness = 2.0 * c.eStar * sqrtRd;
        kt = 8.0 * c.gStar * sqrtRd;
        const double elastic = (2.0 / 3.0) * normalStiffness * g.overlap;
        rootKM = std::sqrt(normalStiffness * g.mEff);
        fn = elastic - c.dampingFactor * rootKM * vn;
    } else {
        normalStiffness = model.linearStiffness;
        kt = model.linearTangentialRatio * model.linearStiffness;
        rootKM = std::sqrt(normalStiffness * g.mEff);
        fn = normalStiffness * g.overlap - c.dampingFactor * rootKM * vn;
    }
    if constexpr (D == NormalDamping::NonAttractive) fn = std::max(fn, 0.0);

    // Tangential spring with the Coulomb limit (LIGGGHTS "tangential history"): a spring beyond
    // mu |F_n| slides, is scaled back to the limit and has no dashpot; below it the dashpot is
    // added, and the sum is capped as well, so friction never exceeds mu |F_n|
    // (docs/contact-models.md).
    // While the contact stiffens, the spring's displacement is scaled so that its force does not
    // grow without work (kt xi with a growing kt would create energy at grazing impacts); while
    // it softens, the force falls with kt (dissipative), as Mindlin's unloading.
    const double stiffening = h.stiffness > 0.0 && kt > h.stiffness ? h.stiffness / kt : 1.0;
    const Vec3 spring = rotateOntoPlane(h.tangential, n) * stiffening + vt * dt;
    h.stiffness = kt;
    const Vec3 ftSpring = -kt * spring;
    const double ftMax = c.friction * std::abs(fn);
    const double spring2 = norm2(ftSpring);
    const bool slides = spring2 > ftMax * ftMax;
    const double slideRatio = slides ? ftMax / std::sqrt(spring2) : 1.0;
    const Vec3 damped = ftSpring - c.tangentialDampingFactor * rootKM * vt;
    const double damped2 = norm2(damped);
    const double cap = damped2 > ftMax * ftMax ? ftMax / std::sqrt(damped2) : 1.0;
    const Vec3 ft = slides ? ftSpring * slideRatio : damped * cap;
    h.tangential = spring * slideRatio;

    Vec3 rollingTorque;
    if constexpr (R != RollingLaw::None) {
        const Vec3 wr = g.omegaRel - dot(g.omegaRel, n) * n; // rolling, not twisting
        const double mMax = c.rollingFriction * g.rEff * std::abs(fn);
        if constexpr (R == RollingLaw::ConstantTorque) {
            const double w = norm(wr);
            // Never reverse the relative rolling within one step: that is the chatter of the
            // plain constant-torque model at rest.
            rollingTorque = -(w > 0.0 ? std::min(mMax, g.rollInertia * w / dt) / w : 0.0) * wr;
        } else {
            const double kr = 2.25 * normalStiffness * c.rollingFriction * c.rollingFriction * g.rEff * g.rEff;
            const Vec3 rolled = rotateOntoPlane(h.rolling, n) + wr * dt;
            const Vec3 elastic = -kr * rolled;
            const double m2 = norm2(elastic);
            // Fully mobilised: plastic, no viscous part (Ai et al. 2011).
            const bool plastic = m2 > mMax * mMax;
            const double ratio = plastic ? mMax / std::sqrt(m2) : 1.0;
            const Vec3 viscous = elastic - model.rollingDamping * 2.0 * std::sqrt(g.rollInertia * kr) * wr;
            rollingTorque = plastic ? elastic * ratio : viscous;
            h.rolling = rolled * ratio;
        }
    }
    return {fn * n + ft, rollingTorque, fn};
}

} // namespace pellet
