#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Ergun (1952), fixed and dense beds (eps up to about 0.6-0.8).
struct Ergun {
    static constexpr const char* name = "ergun";
    static constexpr const char* doc = "packed beds, Ergun, Chem. Eng. Prog. 48 (1952) 89";
    static double fhat(double eps, double re) { return (150.0 * (1.0 - eps) + 1.75 * re) / (18.0 * eps * eps); }
};
} // namespace pellet::fluid::drag
