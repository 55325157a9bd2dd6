#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Richardson & Zaki (1954) as a drag law: a sphere in a suspension at void fraction eps with
/// superficial slip j feels, in all, the drag of an isolated sphere at the speed j / eps^n
/// (n = 2.39, their exponent for Re_t > 500), so that a homogeneous bed stands where
/// j = U_t eps^n. Model A: F_d = eps F_iso(j / eps^n), hence Fhat = eps^(1 - n) g(Re / eps^n)
/// with g = C_D Re / 24 of Brown & Lawler (2003). docs/fluid.md gives the derivation and range.
/// The exponent is a scene's constant: Richardson & Zaki's n rises from 2.39 towards 4.65 as
/// Re_t falls, and with the sphere-to-pipe ratio d/D below Re_t = 500.
struct RichardsonZaki {
    static constexpr const char* name = "richardson_zaki";
    static constexpr const char* doc = "liquid-fluidized beds, Re_t > 500, Richardson & Zaki, Trans. Inst. Chem. "
                                       "Eng. 32 (1954) 35; isolated sphere: Brown & Lawler, J. Environ. Eng. 129 "
                                       "(2003) 222";
    static constexpr std::array<DragConstant, 1> constants{
        {{"exponent",
          "Richardson & Zaki's n in j = U_t eps^n: 2.39 for Re_t > 500; (4.45 + 18 d/D) Re_t^-0.1 for 200 < Re_t < "
          "500, 4.65 + 19.5 d/D below Re_t = 0.2",
          2.39, 1.0, 6.0}}};
    static double fhat(double eps, double re, const double* c)
    {
        const double scale = std::pow(eps, -c[0]);
        return eps * scale * brownLawler(re * scale);
    }
};
} // namespace pellet::fluid::drag
