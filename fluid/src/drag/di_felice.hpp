#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Di Felice (1994): Dallavalle's C_D times eps^-chi(Re); 1e-2 < Re < 1e4.
struct DiFelice {
    static constexpr const char* name = "di_felice";
    static constexpr const char* doc = "fluidized suspensions, Di Felice, Int. J. Multiphase Flow 20 (1994) 153";
    static constexpr std::array<DragConstant, 2> constants{
        {{"chi_max", "chi far from Re = 10^1.5: chi = chi_max - chi_drop exp(-(1.5 - log10 Re)^2 / 2) (3.7)", 3.7, 1.0,
          6.0},
         {"chi_drop", "chi's dip about Re = 10^1.5 (0.65)", 0.65, 0.0, 3.0}}};
    static double fhat(double eps, double re, const double* c)
    {
        const double l = 1.5 - std::log10(re);
        const double chi = c[0] - c[1] * std::exp(-0.5 * l * l);
        return dallavalle(re) * re / 24.0 * std::pow(eps, -chi);
    }
};
} // namespace pellet::fluid::drag
