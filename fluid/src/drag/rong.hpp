#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Rong, Dong & Yu (2013): the Di Felice form with an eps-dependent exponent, fitted to LB
/// packed-bed data for eps 0.4-0.9, Re up to about 1000.
struct Rong {
    static constexpr const char* name = "rong";
    static constexpr const char* doc = "Rong, Dong & Yu, Chem. Eng. Sci. 99 (2013) 44";
    static double fhat(double eps, double re)
    {
        const double l = 1.5 - std::log10(re);
        const double chi = 2.65 * (eps + 1.0) - (5.3 - 3.5 * eps) * eps * eps * std::exp(-0.5 * l * l);
        return dallavalle(re) * re / 24.0 * std::pow(eps, -chi);
    }
};
} // namespace pellet::fluid::drag
