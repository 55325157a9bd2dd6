#pragma once
/// @file cases.hpp
/// The verification benchmarks (docs/verification.md): each runs a scene of
/// scenarios/cases/verification/ (sweeping a parameter where the benchmark does) and returns
/// checks of a measured number against its expected value, with the tolerance and its reason.
/// The tests assert the checks; `pellet-verify` writes them, and the curves, to docs/.

#include "pellet/engine/vec3.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pellet::verification {

struct Check {
    std::string benchmark; ///< e.g. "Chung & Ooi test 1 (glass)"
    std::string quantity;  ///< e.g. "F_max [N]"
    double expected = 0.0;
    double measured = 0.0;
    double tolerance = 0.0; ///< on |measured/expected - 1| (Relative) or |measured - expected| (Absolute)
    enum Kind { Relative, Absolute, AtLeast } kind = Relative; ///< AtLeast: measured >= expected passes
    std::string source;                                        ///< where the expected value comes from
    bool passed() const;
    double error() const; ///< as the tolerance is stated; for AtLeast, the shortfall (0 when passed)
};

/// A curve for a plot: x, the measured y, and the expected y where theory gives one (NaN elsewhere).
struct Curve {
    std::string name, xLabel, yLabel;
    std::vector<double> x, measured, expected;
};

struct Results {
    std::vector<Check> checks;
    std::vector<Curve> curves;
    void add(const Results& r);
};

/// Where the verification scenes are (set from the build, overridable for installed use).
void setSourceDir(const std::filesystem::path& dir);

Results chungOoi1();         ///< two-sphere elastic impact: F_max, delta_max, t_c
Results chungOoi2();         ///< sphere on a rigid wall
Results chungOoi3();         ///< restitution sweep e x speed x damping
Results chungOoi4();         ///< oblique impact on a plane, constant speed
Results chungOoi5();         ///< constant normal speed, varying tangential speed
Results chungOoi6();         ///< constant normal speed, varying spin
Results chungOoi7();         ///< two spheres with opposite spin: no slip
Results chungOoi8();         ///< small sphere on a (nearly fixed) large sphere
Results slidingToRolling();  ///< 5/7 of the launch speed, time to roll; independent of k_t and dt
Results rollingResistance(); ///< constant torque: stop distance; spring-dashpot: holds on an incline
Results energy(bool quick);  ///< elastic gas keeps its energy; with friction it never gains; momenta
Results packing(bool quick); ///< solid fraction of poured beds, frictionless and mu = 0.5
Results janssen(bool quick); ///< bottom load against fill height in a wide tube; fitted K

Results all(bool quick);

} // namespace pellet::verification
