#include "geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace pellet::fluid {

namespace {

/// Area of the disc {x^2 + y^2 < rho^2} with x <= X and y <= Y (see docs/fluid.md).
double quadrantArea(double rho, double X, double Y)
{
    if (Y <= -rho || X <= -rho) return 0.0;
    const double r2 = rho * rho;
    // S(x): the area under the upper half circle from -rho to x.
    auto S = [&](double x) {
        x = std::clamp(x, -rho, rho);
        return 0.5 * (x * std::sqrt(std::max(0.0, r2 - x * x)) + r2 * std::asin(x / rho)) +
               0.25 * std::numbers::pi * r2;
    };
    const double xc = std::min(X, rho);
    if (Y >= rho) return 2.0 * S(xc);
    const double a = std::sqrt(r2 - Y * Y);
    const double m = std::min(xc, a);
    if (Y >= 0.0) return 2.0 * S(xc) - (m > -a ? S(m) - S(-a) - Y * (m + a) : 0.0);
    return m > -a ? S(m) - S(-a) + Y * (m + a) : 0.0;
}

} // namespace

double discRectangleArea(double rho, double x0, double x1, double y0, double y1)
{
    if (rho <= 0.0) return 0.0;
    return quadrantArea(rho, x1, y1) - quadrantArea(rho, x0, y1) - quadrantArea(rho, x1, y0) +
           quadrantArea(rho, x0, y0);
}

double sphereBoxVolume(const Vec3& c, double r, const Vec3& lo, const Vec3& hi)
{
    const double x0 = lo.x - c.x, x1 = hi.x - c.x, y0 = lo.y - c.y, y1 = hi.y - c.y;
    // Outside (the nearest point of the box is beyond r) or inside (its farthest corner is within).
    auto nearest = [](double a, double b) { return a > 0.0 ? a : (b < 0.0 ? b : 0.0); };
    auto farthest = [](double a, double b) { return std::max(std::abs(a), std::abs(b)); };
    const double z0 = lo.z - c.z, z1 = hi.z - c.z;
    const double n2 =
        nearest(x0, x1) * nearest(x0, x1) + nearest(y0, y1) * nearest(y0, y1) + nearest(z0, z1) * nearest(z0, z1);
    if (n2 >= r * r) return 0.0;
    const double f2 =
        farthest(x0, x1) * farthest(x0, x1) + farthest(y0, y1) * farthest(y0, y1) + farthest(z0, z1) * farthest(z0, z1);
    if (f2 <= r * r) return (x1 - x0) * (y1 - y0) * (z1 - z0);
    const double za = std::max(lo.z - c.z, -r), zb = std::min(hi.z - c.z, r);
    if (za >= zb) return 0.0;
    // The section area is smooth in z except where the circle meets an edge or a corner.
    std::array<double, 20> cuts{};
    std::size_t n = 0;
    cuts[n++] = za;
    cuts[n++] = zb;
    auto addRadius = [&](double rho) {
        if (rho >= r) return;
        const double z = std::sqrt(r * r - rho * rho);
        for (double s : {-z, z})
            if (s > za && s < zb) cuts[n++] = s;
    };
    for (double x : {x0, x1}) addRadius(std::abs(x));
    for (double y : {y0, y1}) addRadius(std::abs(y));
    for (double x : {x0, x1})
        for (double y : {y0, y1}) addRadius(std::hypot(x, y));
    std::sort(cuts.begin(), cuts.begin() + n);
    // Gauss-Legendre, 6 points on each piece.
    static constexpr std::array<double, 6> gx = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                                                 0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
    static constexpr std::array<double, 6> gw = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                                                 0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
    double v = 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
        const double a = cuts[k], b = cuts[k + 1];
        if (b <= a) continue;
        // z = a + (b - a) s(t), s = 3t^2 - 2t^3: the map flattens the (z - z*)^(3/2) onsets of
        // the kinks at both ends, so that Gauss-Legendre converges fast.
        for (std::size_t q = 0; q < gx.size(); ++q) {
            const double t = 0.5 * (1.0 + gx[q]);
            const double z = a + (b - a) * t * t * (3.0 - 2.0 * t);
            const double dz = (b - a) * 6.0 * t * (1.0 - t) * 0.5 * gw[q];
            v += dz * discRectangleArea(std::sqrt(std::max(0.0, r * r - z * z)), x0, x1, y0, y1);
        }
    }
    return v;
}

} // namespace pellet::fluid
