#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Tenneti, Garg & Subramaniam (2011), total-force form times eps (pellet's convention:
/// Fhat = eps F(paper), see docs/fluid.md); 0.1 <= phi <= 0.5, Re <= 300.
struct Tenneti {
    static constexpr const char* name = "tenneti";
    static constexpr const char* doc = "Tenneti, Garg & Subramaniam, Int. J. Multiphase Flow 37 (2011) 1072";
    static double fhat(double eps, double re)
    {
        const double phi = 1.0 - eps, e3 = eps * eps * eps, p3 = phi * phi * phi;
        const double isolated = 1.0 + 0.15 * std::pow(re, 0.687);
        const double f = isolated / e3 + 5.81 * phi / e3 + 0.48 * std::cbrt(phi) / (e3 * eps) +
                         p3 * re * (0.95 + 0.61 * p3 / (eps * eps));
        return eps * f;
    }
};
} // namespace pellet::fluid::drag
