#pragma once
/// @file timestep.hpp
/// The time scales of a granular scene and the automatic time step (docs/contact-models.md,
/// "Time step"). Rayleigh time t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) of the smallest
/// particle; Hertz contact duration t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5) of the most
/// critical pair (particle-particle or particle-wall) at the expected impact speed v.

#include "pellet/engine/world.hpp"

#include <string>
#include <vector>

namespace pellet {

/// An impact of one kind of contact (two materials, or a material and a wall's) at the
/// expected speed: the shortest duration and the largest overlap over its sizes.
struct PairScale {
    std::string what;          ///< "glass - glass", "glass - wall (steel)"
    double contactTime = 0.0;  ///< [s]
    double overlapRatio = 0.0; ///< delta_max / d of the smaller sphere [-]
};

struct TimeScales {
    double rayleighTime = 0.0;    ///< t_R of the smallest particle [s]
    double contactTime = 0.0;     ///< shortest Hertz contact duration at the impact speed [s]
    double maxOverlapRatio = 0.0; ///< largest delta_max / d at the impact speed [-]
    std::string criticalPair;     ///< which material pair gives contactTime
    /// Every kind of contact the scene can have (a material with itself only with two
    /// particles of it), each over the smallest and largest particle of its materials.
    std::vector<PairScale> pairs;
};

struct TimeStepPolicy {
    double rayleighFraction = 0.2; ///< dt <= this * t_R
    double stepsPerContact = 20.0; ///< dt <= t_c / this
    double impactSpeed = 1.0;      ///< expected relative normal speed [m/s]
    // Above these the scene must say it accepts the risk.
    static constexpr double kMaxRayleighFraction = 0.5;
    static constexpr double kMinStepsPerContact = 10.0;
};

/// The time scales of the particles and walls now in the world (Hertz formulas; for the
/// linear law the contact time is pi sqrt(m*/k_n)).
TimeScales timeScales(const World& world, double impactSpeed);
double automaticTimeStep(const TimeScales& s, const TimeStepPolicy& p);
/// The largest dt the policy's hard limits allow.
double stableTimeStepLimit(const TimeScales& s);

} // namespace pellet
