// The forces of a step: the plugins' body forces, the particle pairs' and the walls' contacts
// (batched, vectorised kernels), then the plugins' forces that need the contacts.

#include "pellet/engine/world.hpp"

#include "pellet/engine/contact_batch.hpp"
#include "pellet/engine/parallel.hpp"
#include "world_kernels.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <typeinfo>

#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace pellet {

namespace {

/// Partners are gathered from all over the store: their columns are fetched a few pairs ahead,
/// so that the misses overlap instead of stalling one pair each. Below kPrefetchMinParticles
/// the columns stay in the caches (88 B a particle, L2 of 1 MB) and prefetches are only
/// instructions.
constexpr std::size_t kPrefetchAhead = 8;
constexpr std::size_t kPrefetchMinParticles = 8192;

/// A batch of particle pairs as indices and separations: the law's SIMD loop reads the
/// members' radii, masses, velocities and spins straight from the store's columns (gathered
/// into vector registers), computes the geometry (the square root and the divisions of each
/// pair were half of its scalar cost), and leaves the overlap and both torques for the scatter
/// onto particles and pairs.
template <RollingLaw R> struct PairLanes {
    static constexpr int kWidth = ContactBatch<R>::kWidth;
    std::uint32_t pair[kWidth]{}, first[kWidth]{}, second[kWidth]{};
    double dx[kWidth]{}, dy[kWidth]{}, dz[kWidth]{};
    const double* radius = nullptr;
    const double* mass = nullptr;
    const Vec3* velocity = nullptr;
    const Vec3* omega = nullptr;
    // Outputs: the overlap and the torques on the first and on the second member.
    double overlap[kWidth]{};
    double tix[kWidth]{}, tiy[kWidth]{}, tiz[kWidth]{}, tjx[kWidth]{}, tjy[kWidth]{}, tjz[kWidth]{};

    explicit PairLanes(const ParticleStore& P)
        : radius(P.radius.data()), mass(P.mass.data()), velocity(P.velocity.data()), omega(P.omega.data())
    {
    }
    void set(int k, std::uint32_t p, std::uint32_t i, std::uint32_t j, const Vec3& d)
    {
        pair[k] = p, first[k] = i, second[k] = j;
        dx[k] = d.x, dy[k] = d.y, dz[k] = d.z;
    }
    bool passesThrough(int k) const { return overlap[k] > std::min(radius[first[k]], radius[second[k]]); }
    Vec3 torqueFirst(int k) const { return {tix[k], tiy[k], tiz[k]}; }
    Vec3 torqueSecond(int k) const { return {tjx[k], tjy[k], tjz[k]}; }

    /// Branch lengths to the centre of the contact area: they add up to the distance, which
    /// keeps the angular momentum exact.
    static double arm(double r, double delta) { return r - 0.5 * delta; }

    ContactGeometry geometry(int k) const
    {
        const std::uint32_t i = first[k], j = second[k];
        const double ri = radius[i], rj = radius[j], mi = mass[i], mj = mass[j];
        const Vec3 d{dx[k], dy[k], dz[k]};
        const Vec3 wi{omega[i].x, omega[i].y, omega[i].z}, wj{omega[j].x, omega[j].y, omega[j].z};
        const Vec3 dv{velocity[i].x - velocity[j].x, velocity[i].y - velocity[j].y, velocity[i].z - velocity[j].z};
        const double rsum = ri + rj;
        const double dist = std::sqrt(norm2(d));
        const Vec3 n = d * (1.0 / dist);
        const double delta = rsum - dist;
        const Vec3 vRel = dv - cross(arm(ri, delta) * wi + arm(rj, delta) * wj, n);
        const Vec3 omegaRel = wi - wj;
        // Field by field: a copy of a whole Vec3 member stays a block copy that stops the
        // vectoriser.
        ContactGeometry g;
        g.overlap = delta;
        g.normal.x = n.x, g.normal.y = n.y, g.normal.z = n.z;
        g.vRel.x = vRel.x, g.vRel.y = vRel.y, g.vRel.z = vRel.z;
        g.omegaRel.x = omegaRel.x, g.omegaRel.y = omegaRel.y, g.omegaRel.z = omegaRel.z;
        g.rEff = ri * rj / rsum;
        g.mEff = mi * mj / (mi + mj);
        if constexpr (R != RollingLaw::None) {
            const double ii = 1.4 * mi * ri * ri, ij = 1.4 * mj * rj * rj;
            g.rollInertia = ii * ij / (ii + ij);
        }
        return g;
    }
    void store(int k, const ContactGeometry& g, const ContactForce& f)
    {
        const Vec3 nxf = cross(g.normal, f.force);
        const Vec3 ti = -arm(radius[first[k]], g.overlap) * nxf + f.rollingTorque;
        const Vec3 tj = -arm(radius[second[k]], g.overlap) * nxf - f.rollingTorque;
        overlap[k] = g.overlap;
        tix[k] = ti.x, tiy[k] = ti.y, tiz[k] = ti.z, tjx[k] = tj.x, tjy[k] = tj.y, tjz[k] = tj.z;
    }
};

/// Evaluates every listed pair. The first member's sums are accumulated here, pair by pair in
/// list order, onto its body forces; the second member's share is left on the pair for the
/// transposed gather (forces on j are then summed in the same order for any thread count).
/// Touching pairs are picked out one by one; their geometry and the law are evaluated a batch
/// at a time (contact_batch.hpp).
template <NormalLaw N, NormalDamping D, RollingLaw R>
void pairKernel(ParticleStore& P, PairList& L, const CoefficientTable& coeff, const PairCoefficients* common,
                const ContactModel& model, double dt, const Periodic& periodic, std::atomic<bool>& passedThrough)
{
    const bool wraps = periodic.any(), prefetch = P.size() >= kPrefetchMinParticles;
    const std::size_t pairCount = L.pairCount();
    forEachRange(P.size(), [&, wraps, prefetch, pairCount, common](const IndexRange& range) {
        // The law's lanes kept per thread (3 kB, not cleared at every call of a small scene); the
        // pairs' lanes are small and point to the columns of this call.
        thread_local ContactBatch<R> batch;
        PairLanes<R> lanes(P);
        batch.count = 0;
        if (common) batch.setCoefficients(*common); // one pair of materials: lanes filled once
        auto flush = [&] {
            PairLanes<R>& in = lanes;
            batch.template evaluate<N, D>(model, dt, in);
            for (int k = 0; k < batch.count; ++k) {
                const std::uint32_t p = in.pair[k], i = in.first[k];
                // An overlap above half the smaller diameter is no contact any law resolves: the
                // step blew up (a sphere is passing through another or through a wall).
                if (in.passesThrough(k)) passedThrough.store(true, std::memory_order_relaxed);
                const Vec3 f = batch.force(k);
                P.force[i] += f;
                P.torque[i] += in.torqueFirst(k);
                L.force[p] = f;
                L.torqueSecond[p] = in.torqueSecond(k);
                L.overlap[p] = in.overlap[k];
                L.normalForce[p] = batch.fn[k];
                L.history[p] = batch.history(k);
            }
            batch.count = 0;
        };
        // The columns as local pointers: through the vectors, each store of the loop made GCC
        // reload them (and the flags above) at every pair.
        const Vec3* const x = P.position.data();
        const double* const radius = P.radius.data();
        const std::uint16_t* const material = P.material.data();
        const std::uint32_t* const offset = L.offset.data();
        const std::uint32_t* const first = L.first.data();
        const std::uint32_t* const partner = L.partner.data();
        double* const overlap = L.overlap.data();
        // One flat loop over the range's pairs: a loop per first member (2-4 pairs in a bed) lost
        // a mispredicted exit per particle.
        const std::uint32_t pairEnd = offset[range.end()];
        for (std::uint32_t p = offset[range.begin()]; p < pairEnd; ++p) {
            if (prefetch && p + kPrefetchAhead < pairCount) {
                const std::uint32_t ahead = partner[p + kPrefetchAhead];
                __builtin_prefetch(&x[ahead]);
                __builtin_prefetch(&P.velocity[ahead]);
                __builtin_prefetch(&P.omega[ahead]);
                __builtin_prefetch(&radius[ahead]);
                __builtin_prefetch(&P.mass[ahead]);
            }
            const std::uint32_t i = first[p], j = partner[p];
            const double rsum = radius[i] + radius[j];
            const Vec3 d = wraps ? periodic.image(x[i] - x[j]) : x[i] - x[j];
            if (norm2(d) >= rsum * rsum) {
                // Open contacts hold zeros; write only when one opens, to spare memory traffic.
                if (overlap[p] != 0.0) {
                    L.history[p] = {};
                    L.force[p] = L.torqueSecond[p] = {};
                    overlap[p] = L.normalForce[p] = 0.0;
                }
                continue;
            }
            const int k = common ? batch.add(L.history[p]) : batch.add(coeff(material[i], material[j]), L.history[p]);
            lanes.set(k, p, i, j, d);
            if (batch.full()) flush();
        }
        if (batch.count > 0) flush();
    });
}

inline void assign(Vec3& to, const Vec3& from) { to.x = from.x, to.y = from.y, to.z = from.z; }

/// A batch of one wall's contacts: the particles' indices and the wall's overlaps and normals;
/// the law's SIMD loop reads the particles' radii, masses, velocities and spins from the
/// store's columns, as PairLanes, and computes the geometry and the torque
/// (ContactBatch::evaluate).
template <RollingLaw R> struct WallLanes {
    static constexpr int kWidth = ContactBatch<R>::kWidth;
    std::uint32_t particle[kWidth]{}, slot[kWidth]{};
    double overlap[kWidth]{}, nx[kWidth]{}, ny[kWidth]{}, nz[kWidth]{};
    const double* radius = nullptr;
    const double* mass = nullptr;
    const Vec3* velocity = nullptr;
    const Vec3* omega = nullptr;
    double tx[kWidth]{}, ty[kWidth]{}, tz[kWidth]{}; ///< output: the torque on the particle
    Vec3 wallVelocity;

    WallLanes(const ParticleStore& P, const Vec3& wallV)
        : radius(P.radius.data()), mass(P.mass.data()), velocity(P.velocity.data()), omega(P.omega.data()),
          wallVelocity(wallV)
    {
    }
    void set(int k, std::uint32_t s, std::uint32_t i, double delta, const Vec3& n)
    {
        slot[k] = s, particle[k] = i;
        overlap[k] = delta, nx[k] = n.x, ny[k] = n.y, nz[k] = n.z;
    }
    Vec3 normal(int k) const { return {nx[k], ny[k], nz[k]}; }
    Vec3 torque(int k) const { return {tx[k], ty[k], tz[k]}; }

    ContactGeometry geometry(int k) const
    {
        const std::uint32_t i = particle[k];
        const Vec3 n{nx[k], ny[k], nz[k]}, w{omega[i].x, omega[i].y, omega[i].z};
        const double a = radius[i], m = mass[i];
        const Vec3 vRel = Vec3{velocity[i].x, velocity[i].y, velocity[i].z} - wallVelocity - cross(a * w, n);
        ContactGeometry g; // field by field, as PairLanes::geometry
        g.overlap = overlap[k];
        g.normal.x = n.x, g.normal.y = n.y, g.normal.z = n.z;
        g.vRel.x = vRel.x, g.vRel.y = vRel.y, g.vRel.z = vRel.z;
        g.omegaRel.x = w.x, g.omegaRel.y = w.y, g.omegaRel.z = w.z;
        g.rEff = a;
        g.mEff = m;
        g.rollInertia = 1.4 * m * a * a;
        return g;
    }
    void store(int k, const ContactGeometry& g, const ContactForce& f)
    {
        // Lever arm r, as LIGGGHTS and the rigid-body theory of the oblique-impact benchmarks
        // (angular momentum is not conserved at a wall anyway).
        const Vec3 t = -radius[particle[k]] * cross(g.normal, f.force) + f.rollingTorque;
        tx[k] = t.x, ty[k] = t.y, tz[k] = t.z;
    }
};

/// One wall's contacts over its slots, which become every particle once the wall has moved since
/// the list was built. Templated on the wall's final type, so that its geometry is inlined into
/// the loop.
template <NormalLaw N, NormalDamping D, RollingLaw R, class W>
WallLoad wallContacts(ParticleStore& P, const W& wall, WallContactColumn& c, const CoefficientTable& coeff,
                      const std::optional<std::uint16_t>& common, const ContactModel& model, double dt,
                      std::atomic<bool>& passedThrough)
{
    if (!c.everyParticle && wall.displacement() != c.displacementAtBuild) {
        c.reslot(P.size(), [](std::uint32_t) { return true; });
        c.everyParticle = true;
    }
    const std::uint16_t wallMaterial = wall.material();
    const PairCoefficients* commonCoefficients = common ? &coeff(*common, wallMaterial) : nullptr;
    return deterministicReduce(
        c.size(), WallLoad{},
        [&, commonCoefficients](const IndexRange& range, WallLoad l) {
            // Lanes as the pair kernel's.
            thread_local ContactBatch<R> batch;
            WallLanes<R> lanes(P, wall.velocity());
            batch.count = 0;
            if (commonCoefficients) batch.setCoefficients(*commonCoefficients);
            auto flush = [&] {
                WallLanes<R>& in = lanes;
                batch.template evaluate<N, D>(model, dt, in);
                WallLoad sum = l; // in registers over the batch, not through the capture
                for (int k = 0; k < batch.count; ++k) {
                    const std::uint32_t i = in.particle[k], s = in.slot[k];
                    const Vec3 f = batch.force(k), n = in.normal(k);
                    P.force[i] += f;
                    P.torque[i] += in.torque(k);
                    // Field by field: a whole Vec3 copied from lanes was built on the stack and
                    // read back wider than it was written (a stalled store forwarding).
                    assign(c.force[s], f);
                    c.overlap[s] = in.overlap[k];
                    c.normalForce[s] = batch.fn[k];
                    assign(c.normal[s], n);
                    c.history[s] = batch.history(k);
                    const Vec3 fnVec = batch.fn[k] * n;
                    sum.normal -= fnVec;
                    sum.tangential -= f - fnVec;
                    sum.normalMagnitude += batch.fn[k];
                    ++sum.contacts;
                }
                l = sum;
                batch.count = 0;
            };
            // Local pointers, as in the pair kernel.
            const Vec3* const x = P.position.data();
            const double* const radius = P.radius.data();
            const std::uint16_t* const material = P.material.data();
            const std::uint32_t* const particle = c.particle.data();
            double* const overlap = c.overlap.data();
            for (std::size_t s = range.begin(); s != range.end(); ++s) {
                const std::uint32_t i = particle[s];
                double delta;
                Vec3 n;
                if (!wall.touch(x[i], radius[i], delta, n)) {
                    if (overlap[s] != 0.0) { // the contact just opened
                        c.history[s] = {};
                        c.force[s] = {};
                        overlap[s] = c.normalForce[s] = 0.0;
                    }
                    continue;
                }
                if (delta > radius[i]) passedThrough.store(true, std::memory_order_relaxed);
                const int lane = commonCoefficients ? batch.add(c.history[s])
                                                    : batch.add(coeff(material[i], wallMaterial), c.history[s]);
                lanes.set(lane, std::uint32_t(s), i, delta, n);
                if (batch.full()) flush();
            }
            if (batch.count > 0) flush();
            return l;
        },
        [](WallLoad a, const WallLoad& b) {
            a.normal += b.normal;
            a.tangential += b.tangential;
            a.normalMagnitude += b.normalMagnitude;
            a.contacts += b.contacts;
            return a;
        });
}

template <NormalLaw N, NormalDamping D, RollingLaw R>
void wallKernel(ParticleStore& P, const std::vector<std::unique_ptr<Wall>>& walls, std::vector<WallContactColumn>& cols,
                const CoefficientTable& coeff, const std::optional<std::uint16_t>& common, const ContactModel& model,
                double dt, std::atomic<bool>& passedThrough, std::vector<WallLoad>& loads)
{
    // Wall by wall, over the particles that may touch it; each particle still receives its wall
    // forces in wall order, so the sums do not depend on the lists.
    loads.resize(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const Wall& wall = *walls[w];
        auto run = [&](const auto& typed) {
            loads[w] = wallContacts<N, D, R>(P, typed, cols[w], coeff, common, model, dt, passedThrough);
        };
        // The exact type, not a dynamic_cast: the walls' classes are final, and a dynamic_cast
        // walked the type hierarchy every step (about 90 instructions a wall).
        const std::type_info& type = typeid(wall);
        if (type == typeid(PlaneWall))
            run(static_cast<const PlaneWall&>(wall));
        else if (type == typeid(CylinderWall))
            run(static_cast<const CylinderWall&>(wall));
        else
            run(wall);
    }
}

/// Calls f.template operator()<N, D, R>() with the model's parts as compile-time values.
template <class F> void dispatch(const ContactModel& m, F&& f)
{
    auto withRolling = [&]<NormalLaw N, NormalDamping D>() {
        switch (m.rolling) {
        case RollingLaw::None:
            f.template operator()<N, D, RollingLaw::None>();
            break;
        case RollingLaw::ConstantTorque:
            f.template operator()<N, D, RollingLaw::ConstantTorque>();
            break;
        case RollingLaw::SpringDashpot:
            f.template operator()<N, D, RollingLaw::SpringDashpot>();
            break;
        }
    };
    if (m.normal == NormalLaw::Linear)
        withRolling.template operator()<NormalLaw::Linear, NormalDamping::Viscoelastic>();
    else if (m.damping == NormalDamping::NonAttractive)
        withRolling.template operator()<NormalLaw::Hertz, NormalDamping::NonAttractive>();
    else
        withRolling.template operator()<NormalLaw::Hertz, NormalDamping::Viscoelastic>();
}

} // namespace

void World::computeForces()
{
    const std::size_t n = particles.size();
    StepView view = stepView();
    for (auto& p : plugins)
        if (p->forcePhase() == ForcePhase::Body) p->addForces(view);
    lap(Profile::Plugins);

    const double dt = settings.dt;
    const auto& common = mKernels->commonMaterial;
    const CoefficientTable& coeff = mKernels->coeff;
    dispatch(contactModel, [&]<NormalLaw N, NormalDamping D, RollingLaw R>() {
        pairKernel<N, D, R>(particles, mPairs, coeff, common ? &coeff(*common, *common) : nullptr, contactModel, dt,
                            settings.periodic, mPassedThrough);
    });
    // The second members' shares, summed onto each in its pairs' order: one flat loop over a
    // range's entries (a loop per particle lost a mispredicted exit each).
    forEachRange(
        n,
        [&](const IndexRange& range) {
            const std::uint32_t* const revPair = mPairs.revPair.data();
            const std::uint32_t* const partner = mPairs.partner.data();
            const Vec3* const pairForce = mPairs.force.data();
            const Vec3* const pairTorque = mPairs.torqueSecond.data();
            Vec3* const force = particles.force.data();
            Vec3* const torque = particles.torque.data();
            const std::uint32_t end = mPairs.revOffset[range.end()];
            for (std::uint32_t q = mPairs.revOffset[range.begin()]; q < end; ++q) {
                const std::uint32_t p = revPair[q], i = partner[p];
                force[i] -= pairForce[p];
                torque[i] += pairTorque[p];
            }
        },
        kLightInlineMax);
    lap(Profile::Contacts);

    if (!walls.empty()) {
        dispatch(contactModel, [&]<NormalLaw N, NormalDamping D, RollingLaw R>() {
            wallKernel<N, D, R>(particles, walls, mWallContacts, coeff, common, contactModel, dt, mPassedThrough,
                                mWallLoads);
        });
    }
    lap(Profile::Walls);

    for (auto& p : plugins)
        if (p->forcePhase() == ForcePhase::AfterContacts) p->addForces(view);
    lap(Profile::Plugins);
}
} // namespace pellet
