#pragma once
#include "common.hpp"
namespace pellet::fluid::drag {
/// Schiller & Naumann (1933): an isolated sphere, applied with the interstitial slip
/// (Re_p = Re/eps); no voidage function, valid only as eps -> 1.
struct SchillerNaumann {
    static constexpr const char* name = "schiller_naumann";
    static constexpr const char* doc = "isolated sphere, Schiller & Naumann (1933); C_D = 0.44 for Re_p >= 1000";
    static double fhat(double eps, double re) { return isolatedSphere(re / eps) / eps; }
};
} // namespace pellet::fluid::drag
