#pragma once
// What the verification cases share: where their scenes are, and the three kinds of check.
#include "cases.hpp"

#include "session.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

namespace pellet::verification {

inline std::filesystem::path gSource = PELLET_SOURCE_DIR; ///< setSourceDir() moves it
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kPi = std::numbers::pi;

inline Scene load(const std::string& name)
{
    return loadPrepared(gSource / "scenarios/cases/verification" / name, {}, PluginSetup::InsertionsOnly);
}

inline Check rel(std::string bench, std::string what, double expected, double measured, double tol, std::string source)
{
    return {std::move(bench), std::move(what), expected, measured, tol, Check::Relative, std::move(source)};
}
inline Check abs(std::string bench, std::string what, double expected, double measured, double tol, std::string source)
{
    return {std::move(bench), std::move(what), expected, measured, tol, Check::Absolute, std::move(source)};
}
inline Check atLeast(std::string bench, std::string what, double bound, double measured, std::string source)
{
    return {std::move(bench), std::move(what), bound, measured, 0.0, Check::AtLeast, std::move(source)};
}

/// Sets particle id's velocity and spin.
inline void setVelocity(World& w, ParticleId id, Vec3 v, Vec3 omega)
{
    const std::uint32_t i = w.particles.indexById()[id];
    w.particles.velocity[i] = v;
    w.particles.omega[i] = omega;
}

} // namespace pellet::verification
