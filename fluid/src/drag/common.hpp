#pragma once
// Shared pieces of the built-in drag laws (docs/fluid.md, "Drag laws": each law's equations
// and its primary source).
#include "pellet/fluid/drag.hpp"

#include <array>
#include <cmath>

namespace pellet::fluid::drag {

/// Dallavalle's drag coefficient, used by Di Felice and Rong.
inline double dallavalle(double re)
{
    const double a = 0.63 + 4.8 / std::sqrt(re);
    return a * a;
}

/// C_D Re / 24 of an isolated sphere (Schiller-Naumann), with C_D = 0.44 from Re = 1000 on.
inline double isolatedSphere(double re) { return re < 1000.0 ? 1.0 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24.0; }

/// C_D Re / 24 of an isolated sphere after Brown & Lawler (2003), J. Environ. Eng. 129, 222, eq. 19:
/// C_D = 24/Re (1 + 0.150 Re^0.681) + 0.407 / (1 + 8710/Re), fitted to 480 corrected measurements
/// for Re < 2e5 (C_D = 0.3922 at Re = 3000, where Schiller-Naumann's plateau holds 0.44).
inline double brownLawler(double re)
{
    return 1.0 + 0.15 * std::pow(re, 0.681) + 0.407 * re * re / (24.0 * (re + 8710.0));
}

} // namespace pellet::fluid::drag
