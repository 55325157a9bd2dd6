#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Beetstra, van der Hoef & Kuipers (2007); phi <= 0.6, Re <= 1000.
struct Beetstra {
    static constexpr const char* name = "beetstra";
    static constexpr const char* doc = "Beetstra, van der Hoef & Kuipers, AIChE J. 53 (2007) 489";
    static double fhat(double eps, double re)
    {
        const double phi = 1.0 - eps;
        const double f0 = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
        const double f1 = 0.413 * re / (24.0 * eps * eps) * (1.0 / eps + 3.0 * phi * eps + 8.4 * std::pow(re, -0.343)) /
                          (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -(1.0 + 4.0 * phi) / 2.0));
        return f0 + f1;
    }
};
} // namespace pellet::fluid::drag
