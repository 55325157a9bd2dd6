#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Hill, Koch & Ladd (2001) in the CFDEM/Lethe form: total force F0 + F3 Re / 2 times eps;
/// moderate Re (up to about 100).
struct KochHill {
    static constexpr const char* name = "koch_hill";
    static constexpr const char* doc = "Hill, Koch & Ladd, J. Fluid Mech. 448 (2001) 213/243 (CFDEM form, 8.16 phi^3)";
    static double fhat(double eps, double re)
    {
        const double phi = 1.0 - eps;
        const double f0 = phi < 0.4
                              ? (1.0 + 3.0 * std::sqrt(phi / 2.0) + 135.0 / 64.0 * phi * std::log(phi) + 16.14 * phi) /
                                    (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi)
                              : 10.0 * phi / (eps * eps * eps);
        const double f3 = 0.0673 + 0.212 * phi + 0.0232 / std::pow(eps, 5);
        return eps * (f0 + 0.5 * f3 * re);
    }
};
} // namespace pellet::fluid::drag
