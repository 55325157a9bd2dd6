#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Wen & Yu (1966), dilute suspensions: the isolated sphere times eps^-3.65 (superficial Re).
struct WenYu {
    static constexpr const char* name = "wen_yu";
    static constexpr const char* doc = "dilute beds, Wen & Yu, Chem. Eng. Prog. Symp. Ser. 62 (1966) 100";
    static double fhat(double eps, double re) { return isolatedSphere(re) * std::pow(eps, -3.65); }
};
} // namespace pellet::fluid::drag
