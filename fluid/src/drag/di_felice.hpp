#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Di Felice (1994): Dallavalle's C_D times eps^-chi(Re); 1e-2 < Re < 1e4.
struct DiFelice {
    static constexpr const char* name = "di_felice";
    static constexpr const char* doc = "fluidized suspensions, Di Felice, Int. J. Multiphase Flow 20 (1994) 153";
    static double fhat(double eps, double re)
    {
        const double l = 1.5 - std::log10(re);
        const double chi = 3.7 - 0.65 * std::exp(-0.5 * l * l);
        return dallavalle(re) * re / 24.0 * std::pow(eps, -chi);
    }
};
} // namespace pellet::fluid::drag
