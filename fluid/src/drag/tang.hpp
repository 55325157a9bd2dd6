#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Tang et al. (2015); 0.1 <= phi <= 0.6 and 50 <= Re <= 1000 (extrapolated outside).
struct Tang {
    static constexpr const char* name = "tang";
    static constexpr const char* doc = "Tang et al., AIChE J. 61 (2015) 688";
    static double fhat(double eps, double re)
    {
        const double phi = 1.0 - eps, e4 = eps * eps * eps * eps;
        const double f0 = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
        return f0 + re * (0.11 * phi * (1.0 + phi) - 0.00456 / e4 + (0.169 * eps + 0.0644 / e4) * std::pow(re, -0.343));
    }
};
} // namespace pellet::fluid::drag
