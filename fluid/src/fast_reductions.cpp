#include "fast_reductions.hpp"

#include <array>
#include <cmath>

namespace pellet::fluid {

namespace {

constexpr int kLanes = 8;

/// sum over i of term(i), in eight interleaved partial sums.
template <class F> sunrealtype blockedSum(sunindextype n, F&& term)
{
    std::array<sunrealtype, kLanes> s{};
    sunindextype i = 0;
    for (; i + kLanes <= n; i += kLanes)
        for (int j = 0; j < kLanes; ++j) s[std::size_t(j)] += term(i + j);
    for (int j = 0; i < n; ++i, ++j) s[std::size_t(j)] += term(i);
    return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
}

sunrealtype dot(N_Vector x, N_Vector y)
{
    const sunrealtype *a = N_VGetArrayPointer_Serial(x), *b = N_VGetArrayPointer_Serial(y);
    return blockedSum(NV_LENGTH_S(x), [&](sunindextype i) { return a[i] * b[i]; });
}

sunrealtype weightedSquares(N_Vector x, N_Vector w)
{
    const sunrealtype *a = N_VGetArrayPointer_Serial(x), *b = N_VGetArrayPointer_Serial(w);
    return blockedSum(NV_LENGTH_S(x), [&](sunindextype i) { return (a[i] * b[i]) * (a[i] * b[i]); });
}

sunrealtype wrmsNorm(N_Vector x, N_Vector w) { return std::sqrt(weightedSquares(x, w) / sunrealtype(NV_LENGTH_S(x))); }

int dotMulti(int count, N_Vector x, N_Vector* y, sunrealtype* out)
{
    for (int k = 0; k < count; ++k) out[k] = dot(x, y[k]);
    return 0;
}

} // namespace

void useFastReductions(N_Vector v)
{
    v->ops->nvdotprod = dot;
    v->ops->nvdotprodlocal = dot;
    v->ops->nvwsqrsumlocal = weightedSquares;
    v->ops->nvwrmsnorm = wrmsNorm;
    if (v->ops->nvdotprodmulti) v->ops->nvdotprodmulti = dotMulti;
}

} // namespace pellet::fluid
