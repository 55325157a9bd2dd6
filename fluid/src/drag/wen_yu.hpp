#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Wen & Yu (1966), dilute suspensions: the isolated sphere times eps^-3.65 (superficial Re).
struct WenYu {
    static constexpr const char* name = "wen_yu";
    static constexpr const char* doc = "dilute beds, Wen & Yu, Chem. Eng. Prog. Symp. Ser. 62 (1966) 100";
    static constexpr std::array<DragConstant, 1> constants{
        {{"exponent", "the void fraction's exponent: Fhat = g(Re) eps^-exponent (3.65 in Wen & Yu)", 3.65, 1.0, 6.0}}};
    static double fhat(double eps, double re, const double* c) { return isolatedSphere(re) * std::pow(eps, -c[0]); }
    static double fhat(double eps, double re) { return fhat(eps, re, &constants[0].fallback); }
};
} // namespace pellet::fluid::drag
