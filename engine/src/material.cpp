#include "pellet/engine/material.hpp"
#include "pellet/engine/contact_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pellet {

std::uint16_t MaterialTable::add(const Material& m)
{
    const std::size_t old = mMaterials.size();
    std::vector<Interaction> grown((old + 1) * (old + 1));
    for (std::size_t a = 0; a < old; ++a)
        for (std::size_t b = 0; b < old; ++b) grown[a * (old + 1) + b] = mInteractions[a * old + b];
    mInteractions.swap(grown);
    mMaterials.push_back(m);
    return static_cast<std::uint16_t>(old);
}

void MaterialTable::setInteraction(std::uint16_t a, std::uint16_t b, const Interaction& i)
{
    mInteractions[a * mMaterials.size() + b] = i;
    mInteractions[b * mMaterials.size() + a] = i;
}

std::optional<std::uint16_t> MaterialTable::find(const std::string& name) const
{
    for (std::size_t k = 0; k < mMaterials.size(); ++k)
        if (mMaterials[k].name == name) return static_cast<std::uint16_t>(k);
    return std::nullopt;
}

std::string MaterialTable::names() const
{
    std::string out;
    for (const auto& m : mMaterials) out += (out.empty() ? "" : ", ") + m.name;
    return out.empty() ? "(none)" : out;
}

double restitutionBeta(double e)
{
    if (e <= 0.0) return -1.0;
    if (e >= 1.0) return 0.0;
    const double l = std::log(e);
    return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

double thorntonGamma(double e)
{
    if (e >= 1.0) return 0.0;
    // gamma grows without bound as e -> 0 (infinite damping at e = 0); below 1e-4 the
    // restitution is that of e = 1e-4, well within the 1e-3 the law is good for anyway.
    e = std::max(e, 1e-4);
    // Thornton, Cummins & Cleary, Powder Technol. 233 (2013) 30, eq. for gamma(e), with the
    // polynomial coefficients of its alpha(e) fit.
    static constexpr double h[] = {-6.918798, -16.41105, 146.8049,  -796.4559, 2928.711,
                                   -7206.864, 11494.29,  -11342.18, 6276.757,  -1489.915};
    double poly = 0.0;
    for (int k = 9; k >= 0; --k) poly = poly * e + h[k];
    const double alpha = e * poly;
    const double denom = 1.0 - (1.0 + e) * (1.0 + e) * std::exp(alpha);
    return std::sqrt(std::max(1.0 / denom - 1.0, 0.0));
}

CoefficientTable::CoefficientTable(const MaterialTable& materials, const ContactModel& model)
    : mN(materials.size()), mCoeff(mN * mN)
{
    const double hertzFactor = 2.0 * std::sqrt(5.0 / 6.0);
    for (std::uint16_t a = 0; a < mN; ++a) {
        for (std::uint16_t b = 0; b < mN; ++b) {
            const Material& ma = materials[a];
            const Material& mb = materials[b];
            const Interaction& in = materials.interaction(a, b);
            PairCoefficients& c = mCoeff[a * mN + b];
            c.eStar = 1.0 / ((1.0 - ma.poissonRatio * ma.poissonRatio) / ma.youngsModulus +
                             (1.0 - mb.poissonRatio * mb.poissonRatio) / mb.youngsModulus);
            c.gStar = 1.0 / (2.0 * (2.0 - ma.poissonRatio) * (1.0 + ma.poissonRatio) / ma.youngsModulus +
                             2.0 * (2.0 - mb.poissonRatio) * (1.0 + mb.poissonRatio) / mb.youngsModulus);
            const double beta = restitutionBeta(in.restitution);
            if (model.normal == NormalLaw::Linear) {
                // Linear oscillator: c = 2 zeta sqrt(k m*) with zeta = -beta gives e exactly.
                c.dampingFactor = -2.0 * beta;
                c.tangentialDampingFactor = -2.0 * beta * std::sqrt(model.linearTangentialRatio);
            } else {
                c.dampingFactor = model.damping == NormalDamping::NonAttractive ? 2.0 * thorntonGamma(in.restitution)
                                                                                : -hertzFactor * beta;
                c.tangentialDampingFactor = -hertzFactor * beta * std::sqrt(4.0 * c.gStar / c.eStar);
            }
            c.friction = in.friction;
            c.rollingFriction = in.rollingFriction;
        }
    }
}

} // namespace pellet
