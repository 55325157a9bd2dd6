#include "builtin_parts.hpp"

#include "pellet/engine/parallel.hpp"
#include "pellet/engine/world.hpp"

namespace pellet {

namespace {

/// A uniform gravitational field: F_i += m_i g.
class Gravity final : public Plugin {
public:
    explicit Gravity(const Vec3& g) : mG(g) {}
    std::string_view name() const override { return "gravity"; }
    ForcePhase forcePhase() const override { return ForcePhase::Body; }
    std::optional<Vec3> uniformAcceleration() const override { return mG; }
    void addForces(StepView& s) override
    {
        auto& P = s.particles;
        forEachIndex(
            P.size(), [&](std::size_t i) { P.force[i] += P.mass[i] * mG; }, kLightInlineMax);
    }

private:
    Vec3 mG;
};

} // namespace

void registerGravity(Registry& r)
{
    r.plugins[PluginKind::BodyForce].add(
        {"gravity",
         "uniform gravitational acceleration",
         {vectorParam("acceleration", "m/s^2", "gravitational acceleration vector", Vec3{0.0, 0.0, -9.81})},
         [](const Params& p, const BuildContext&) -> std::unique_ptr<Plugin> {
             return std::make_unique<Gravity>(p.vector("acceleration"));
         }});
}

} // namespace pellet
