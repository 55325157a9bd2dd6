#pragma once
/// @file material.hpp
/// Materials (elastic constants and density) and the interaction of each pair of materials
/// (restitution, friction, rolling friction). Walls use the same table.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pellet {

struct Material {
    std::string name;
    double youngsModulus = 0.0; ///< E [Pa]
    double poissonRatio = 0.0;  ///< nu [-]
    double density = 0.0;       ///< rho [kg/m^3]
};

struct Interaction {
    double restitution = 0.5;     ///< normal coefficient of restitution e [-]
    double friction = 0.5;        ///< Coulomb sliding friction mu [-]
    double rollingFriction = 0.0; ///< rolling friction mu_r [-] (dimensionless lever arm / R*)
};

class MaterialTable {
public:
    /// Adds a material and returns its index; every pair with an existing material gets the
    /// default interaction until setInteraction() is called.
    std::uint16_t add(const Material& m);
    void setInteraction(std::uint16_t a, std::uint16_t b, const Interaction& i);

    std::optional<std::uint16_t> find(const std::string& name) const;
    std::size_t size() const { return mMaterials.size(); }
    const Material& operator[](std::uint16_t k) const { return mMaterials[k]; }
    const Interaction& interaction(std::uint16_t a, std::uint16_t b) const
    {
        return mInteractions[a * mMaterials.size() + b];
    }
    std::string names() const; ///< "a, b, c" for error messages

private:
    std::vector<Material> mMaterials;
    std::vector<Interaction> mInteractions; ///< size()^2, symmetric
};

} // namespace pellet
