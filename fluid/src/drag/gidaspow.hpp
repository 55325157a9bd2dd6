#pragma once
#include "ergun.hpp"
#include "wen_yu.hpp"
namespace pellet::fluid::drag {
/// Gidaspow (1994): Ergun below eps = 0.8, Wen-Yu from 0.8 on (the reference study's law).
struct Gidaspow {
    static constexpr const char* name = "gidaspow";
    static constexpr const char* doc =
        "Ergun for eps < 0.8, Wen-Yu above; Gidaspow, Multiphase Flow and Fluidization (1994)";
    static constexpr std::array<DragConstant, 1> constants{
        {{"switch_void_fraction",
          "the void fraction from which Wen-Yu replaces Ergun (0.8 in Gidaspow; the drag jumps there)", 0.8, 0.3,
          0.99}}};
    static double fhat(double eps, double re, const double* c)
    {
        return eps < c[0] ? Ergun::fhat(eps, re) : WenYu::fhat(eps, re);
    }
};
} // namespace pellet::fluid::drag
