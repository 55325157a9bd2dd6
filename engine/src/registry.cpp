#include "pellet/engine/registry.hpp"

#include <limits>

namespace pellet {

std::uint16_t BuildContext::material(const std::string& key, const std::string& name) const
{
    if (auto m = materials.find(name)) return *m;
    throw ParamError(key, "unknown material '" + name + "'; the scene defines: " + materials.names());
}

std::string_view kindName(PluginKind k)
{
    switch (k) {
    case PluginKind::Insertion:
        return "insert";
    case PluginKind::BodyForce:
        return "body force";
    case PluginKind::Fluid:
        return "fluid";
    case PluginKind::Output:
        return "output";
    case PluginKind::Checkpoint:
        return "checkpoint";
    }
    return "?";
}

namespace {

RollingLaw rollingLaw(const std::string& s)
{
    if (s == "constant_torque") return RollingLaw::ConstantTorque;
    if (s == "spring_dashpot") return RollingLaw::SpringDashpot;
    return RollingLaw::None;
}

std::vector<ParamSpec> rollingParams()
{
    return {stringParam("rolling",
                        "rolling resistance: none, constant_torque (model A of Ai et al. 2011) or "
                        "spring_dashpot (elastic-plastic, model C of Ai et al. 2011)",
                        "none", {"none", "constant_torque", "spring_dashpot"}),
            realParam("rolling_damping", "-", "viscous damping ratio eta_r of the spring_dashpot rolling law", 0.3, 0.0,
                      1.0)};
}

template <class... Lists> std::vector<ParamSpec> join(std::vector<ParamSpec> a, const Lists&... more)
{
    (a.insert(a.end(), more.begin(), more.end()), ...);
    return a;
}

void registerContactLaws(Registry& r)
{
    r.contactLaws.add({"hertz_mindlin",
                       "Hertz normal force, Mindlin tangential spring with history and Coulomb limit (LIGGGHTS "
                       "'hertz tangential history')",
                       join({stringParam("damping",
                                         "normal damping: viscoelastic (Tsuji/LIGGGHTS; the force may turn attractive "
                                         "near separation) or non_attractive (Thornton et al. 2013; F_n >= 0, same "
                                         "restitution)",
                                         "viscoelastic", {"viscoelastic", "non_attractive"})},
                            rollingParams()),
                       [](const Params& p, const BuildContext&) {
                           auto m = std::make_unique<ContactModel>();
                           m->normal = NormalLaw::Hertz;
                           m->damping = p.string("damping") == "non_attractive" ? NormalDamping::NonAttractive
                                                                                : NormalDamping::Viscoelastic;
                           m->rolling = rollingLaw(p.string("rolling"));
                           m->rollingDamping = p.real("rolling_damping");
                           return m;
                       }});
    r.contactLaws.add({"linear_spring_dashpot",
                       "linear spring and dashpot normal force (exact restitution), linear tangential spring with "
                       "Coulomb limit",
                       join({realParam("stiffness", "N/m", "normal spring constant k_n", std::nullopt, 0.0,
                                       std::numeric_limits<double>::infinity(), true),
                             realParam("tangential_ratio", "-", "k_t / k_n", 2.0 / 7.0, 0.0, 10.0, true)},
                            rollingParams()),
                       [](const Params& p, const BuildContext&) {
                           auto m = std::make_unique<ContactModel>();
                           m->normal = NormalLaw::Linear;
                           m->linearStiffness = p.real("stiffness");
                           m->linearTangentialRatio = p.real("tangential_ratio");
                           m->rolling = rollingLaw(p.string("rolling"));
                           m->rollingDamping = p.real("rolling_damping");
                           return m;
                       }});
}

void registerWalls(Registry& r)
{
    const double inf = std::numeric_limits<double>::infinity();
    r.walls.add({"plane",
                 "infinite plane; particles live on the side the normal points to",
                 {vectorParam("point", "m", "a point of the plane", Vec3{}),
                  vectorParam("normal", "-", "normal pointing into the granular domain (normalised)", std::nullopt),
                  stringParam("material", "material of the wall", std::nullopt)},
                 [](const Params& p, const BuildContext& ctx) -> std::unique_ptr<Wall> {
                     if (norm(p.vector("normal")) == 0.0) throw ParamError("normal", "the normal must not be zero");
                     return std::make_unique<PlaneWall>(p.vector("point"), p.vector("normal"),
                                                        ctx.material("material", p.string("material")));
                 }});
    r.walls.add({"cylinder",
                 "inner surface of a cylinder; finite when axial_min or axial_max is set",
                 {vectorParam("axis_point", "m", "a point on the axis", Vec3{}),
                  vectorParam("axis", "-", "direction of the axis (normalised)", Vec3{0, 0, 1}),
                  realParam("radius", "m", "inner radius", std::nullopt, 0.0, inf, true),
                  realParam("axial_min", "m", "lower end, measured along the axis from axis_point", -inf),
                  realParam("axial_max", "m", "upper end, measured along the axis from axis_point", inf),
                  stringParam("material", "material of the wall", std::nullopt)},
                 [](const Params& p, const BuildContext& ctx) -> std::unique_ptr<Wall> {
                     if (norm(p.vector("axis")) == 0.0) throw ParamError("axis", "the axis must not be zero");
                     if (!(p.real("axial_min") < p.real("axial_max")))
                         throw ParamError("axial_max", "axial_max must be greater than axial_min");
                     return std::make_unique<CylinderWall>(p.vector("axis_point"), p.vector("axis"), p.real("radius"),
                                                           ctx.material("material", p.string("material")),
                                                           p.real("axial_min"), p.real("axial_max"));
                 }});
}

} // namespace

void registerEngineFactories(Registry& r)
{
    registerContactLaws(r);
    registerWalls(r);
}

} // namespace pellet
