#pragma once
// What the neighbour search and the force kernels share inside the World: the contact
// coefficient table and, when every particle has the same material, that material.

#include "pellet/engine/contact_model.hpp"
#include "pellet/engine/world.hpp"

#include <cstdint>
#include <optional>

namespace pellet {

struct World::Kernels {
    CoefficientTable coeff;
    /// The material of every particle when they all have the same (set at each list build;
    /// particles and their materials change only before one): the kernels' coefficients are
    /// then one pair's, filled into the lanes once instead of for every contact.
    std::optional<std::uint16_t> commonMaterial;
};

} // namespace pellet
