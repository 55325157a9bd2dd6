// What the World reports about itself: energies, momenta, contacts, its state hash and the
// diagnosis of a step that failed.

#include "pellet/engine/world.hpp"

#include "pellet/engine/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pellet {

double World::kineticEnergy() const
{
    const auto& P = particles;
    return deterministicSum<double>(P.size(), [&](std::size_t i) {
        const double inertia = 0.4 * P.mass[i] * P.radius[i] * P.radius[i];
        return 0.5 * P.mass[i] * norm2(P.velocity[i]) + 0.5 * inertia * norm2(P.omega[i]);
    });
}

Vec3 World::momentum() const
{
    const auto& P = particles;
    return deterministicSum<Vec3>(P.size(), [&](std::size_t i) { return P.mass[i] * P.velocity[i]; });
}

Vec3 World::angularMomentum() const
{
    const auto& P = particles;
    return deterministicSum<Vec3>(P.size(), [&](std::size_t i) {
        const double inertia = 0.4 * P.mass[i] * P.radius[i] * P.radius[i];
        return P.mass[i] * cross(P.position[i], P.velocity[i]) + inertia * P.omega[i];
    });
}

std::size_t World::touchingPairs() const
{
    return std::size_t(std::count_if(mPairs.overlap.begin(), mPairs.overlap.end(), [](double d) { return d > 0.0; }));
}

double World::maxOverlapRatio() const
{
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < mPairs.offset.size(); ++i)
        for (std::uint32_t p = mPairs.offset[i]; p < mPairs.offset[i + 1]; ++p)
            if (mPairs.overlap[p] > 0.0) {
                const double dmin = 2.0 * std::min(particles.radius[i], particles.radius[mPairs.partner[p]]);
                worst = std::max(worst, mPairs.overlap[p] / dmin);
            }
    for (const auto& c : mWallContacts)
        for (std::size_t s = 0; s < c.size(); ++s)
            worst = std::max(worst, c.overlap[s] / (2.0 * particles.radius[c.particle[s]]));
    return worst;
}

std::uint64_t World::stateHash() const
{
    std::uint64_t h = 1469598103934665603ULL;
    auto mix = [&](const void* data, std::size_t bytes) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t k = 0; k < bytes; ++k) h = (h ^ b[k]) * 1099511628211ULL;
    };
    for (std::uint32_t i : particles.indexById()) {
        if (i == UINT32_MAX) continue;
        mix(&particles.position[i], sizeof(Vec3));
        mix(&particles.velocity[i], sizeof(Vec3));
        mix(&particles.omega[i], sizeof(Vec3));
    }
    return h;
}

std::string World::diagnose() const
{
    std::ostringstream s;
    const auto& P = particles;
    for (std::size_t i = 0; i < P.size(); ++i) {
        if (!isFinite(P.position[i]) || !isFinite(P.velocity[i]) || !isFinite(P.omega[i])) {
            s << "particle id " << P.id[i] << " has a non-finite state; ";
            break;
        }
    }
    double worst = 0.0;
    std::string where = "no contact";
    for (std::size_t i = 0; i + 1 < mPairs.offset.size(); ++i)
        for (std::uint32_t p = mPairs.offset[i]; p < mPairs.offset[i + 1]; ++p) {
            const std::uint32_t j = mPairs.partner[p];
            const double ratio = mPairs.overlap[p] / (2.0 * std::min(P.radius[i], P.radius[j]));
            if (ratio > worst || std::isnan(mPairs.overlap[p])) {
                worst = ratio;
                std::ostringstream w;
                w << "particles " << P.id[i] << " and " << P.id[j] << " (overlap " << mPairs.overlap[p] << " m, "
                  << 100.0 * ratio << " % of the smaller diameter, normal force " << mPairs.normalForce[p] << " N)";
                where = w.str();
            }
        }
    for (std::size_t w = 0; w < mWallContacts.size(); ++w)
        for (std::size_t slot = 0; slot < mWallContacts[w].size(); ++slot) {
            const std::uint32_t i = mWallContacts[w].particle[slot];
            const double ratio = mWallContacts[w].overlap[slot] / (2.0 * P.radius[i]);
            if (ratio > worst) {
                worst = ratio;
                std::ostringstream o;
                o << "particle " << P.id[i] << " and wall " << w << " (overlap " << mWallContacts[w].overlap[slot]
                  << " m, " << 100.0 * ratio << " % of its diameter)";
                where = o.str();
            }
        }
    s << "largest overlap: " << where;
    return s.str();
}

} // namespace pellet
