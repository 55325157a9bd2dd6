#pragma once
// Vector columns as the flat columns of numbers a plugin's saved state is made of.
#include "pellet/engine/vec3.hpp"

#include <vector>

namespace pellet::fluid {

inline std::vector<double> flatten(const std::vector<Vec3>& v)
{
    std::vector<double> out;
    out.reserve(3 * v.size());
    for (const Vec3& x : v) out.insert(out.end(), {x.x, x.y, x.z});
    return out;
}

inline std::vector<Vec3> unflatten(const std::vector<double>& v)
{
    std::vector<Vec3> out(v.size() / 3);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
    return out;
}

} // namespace pellet::fluid
