#pragma once
// Exact overlap areas and volumes of discs and spheres with axis-aligned cells
// (docs/fluid.md, "Void fraction"): the disc-rectangle area is in closed form; the
// sphere-box volume integrates that area along z with Gauss-Legendre on pieces split at
// every kink of the integrand (6 points per piece after a smoothstep change of variable);
// a cell's volume is then within about 1e-5 of the sphere's volume, and the deposit
// renormalises each sphere's total exactly.
#include "pellet/engine/vec3.hpp"

namespace pellet::fluid {

/// Area of the disc of radius rho centred at (0, 0) inside [x0, x1] x [y0, y1].
double discRectangleArea(double rho, double x0, double x1, double y0, double y1);

/// Volume of the sphere (centre c, radius r) inside the box [lo, hi].
double sphereBoxVolume(const Vec3& c, double r, const Vec3& lo, const Vec3& hi);

} // namespace pellet::fluid
