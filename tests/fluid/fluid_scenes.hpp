#pragma once
// Scene-text pieces the fluid tests share: the glass of the reference study (E softened to
// 5e6 Pa, as the reference scene), with or without its contact law and interaction.
#include <sstream>
#include <string>

namespace pellet::test {

inline const std::string kGlass = R"(
[[material]]
name = "glass"
youngs_modulus = 5e6
poisson_ratio = 0.3
density = 2330
)";

inline const std::string kGlassInContact = R"(
[contact]
law = "hertz_mindlin"
)" + kGlass + R"(
[[interaction]]
materials = ["glass", "glass"]
restitution = 0.1
friction = 0.05
)";

/// An [[insert]] of one glass sphere on the axis at height z [m] (fixed: a probe where the
/// test is about the fluid alone, since a scene needs a particle).
inline std::string oneSphere(double z, double radius, bool fixed)
{
    std::ostringstream s;
    s << "\n[[insert]]\ntype = \"particle\"\nmaterial = \"glass\"\nposition = [0.0, 0.0, " << z
      << "]\nradius = " << radius << "\n"
      << (fixed ? "fixed = true\n" : "");
    return s.str();
}

/// The head of a plug-flow [fluid] table over the reference pipe (D = 25.4 mm) from z = 0 to top [m].
inline std::string plugInPipe(double top)
{
    std::ostringstream s;
    s << "[fluid]\nmodel = \"plug\"\nregion = \"cylinder\"\nradius = 0.0127\nbottom = 0.0\ntop = " << top << "\n";
    return s.str();
}

} // namespace pellet::test
