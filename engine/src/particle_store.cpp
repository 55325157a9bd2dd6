#include "pellet/engine/particle_store.hpp"

#include <numbers>

namespace pellet {

ParticleId ParticleStore::add(const ParticleInit& p)
{
    const double volume = 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
    const double m = p.density * volume;
    const bool fixed = (p.flags & kFlagFixed) != 0;
    position.push_back(p.position);
    velocity.push_back(p.velocity);
    omega.push_back(p.omega);
    force.push_back({});
    torque.push_back({});
    radius.push_back(p.radius);
    mass.push_back(m);
    invMass.push_back(fixed ? 0.0 : 1.0 / m);
    invInertia.push_back(fixed ? 0.0 : 1.0 / (0.4 * m * p.radius * p.radius));
    id.push_back(nextId);
    material.push_back(p.material);
    flags.push_back(p.flags);
    if (mImplicitForceEnabled) {
        implicitForce.mCoefficient.push_back(0.0);
        implicitForce.mTarget.push_back({});
        implicitForce.mImpulse.push_back({});
    }
    return nextId++;
}

void ParticleStore::permute(std::span<const std::uint32_t> newToOld)
{
    forEachColumn([&](const char*, auto& column) { permuteColumn(column, newToOld); });
}

void ParticleStore::enableImplicitForce()
{
    mImplicitForceEnabled = true;
    implicitForce.mCoefficient.resize(size(), 0.0);
    implicitForce.mTarget.resize(size());
    implicitForce.mImpulse.resize(size());
}

std::vector<std::uint32_t> ParticleStore::indexById() const
{
    std::vector<std::uint32_t> index(nextId, UINT32_MAX);
    for (std::size_t k = 0; k < id.size(); ++k) index[id[k]] = static_cast<std::uint32_t>(k);
    return index;
}

} // namespace pellet
