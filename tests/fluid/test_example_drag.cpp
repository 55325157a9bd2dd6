// The template drag library (plugins/example_drag), built out of tree by example_drag.sh:
// pellet loads it, and its values are those of the built-in Wen-Yu law it reimplements.
#include "fluid_scenes.hpp"
#include "pellet/fluid/drag.hpp"
#include "scene.hpp"
#include "session.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

using namespace pellet;
using namespace pellet::fluid;

namespace {
const char* library()
{
    const char* lib = std::getenv("PELLET_EXAMPLE_DRAG");
    return lib ? lib : "";
}
} // namespace

TEST(ExampleDragLibrary, LoadsAndMatchesTheBuiltinWenYu)
{
    ASSERT_STRNE(library(), "") << "run through example_drag.sh";
    const DragLaw law = loadDragLibrary(library());
    EXPECT_EQ(law.name, "example_wen_yu");
    const DragLaw& builtin = *findDragLaw("wen_yu");
    for (double eps : {0.4, 0.6, 0.81, 0.95})
        for (double re : {0.1, 10.0, 999.0, 1001.0})
            EXPECT_DOUBLE_EQ(evaluateFhat(law, eps, re), evaluateFhat(builtin, eps, re));
}

namespace {
/// A scene of one sphere in the plug fluid with the example law and the extra [fluid] lines.
std::string sceneWithTheLibrary(const std::string& fluidLines)
{
    std::string text = test::kGlass + test::oneSphere(0.05, 2.94e-3, false) + test::plugInPipe(0.1) +
                       "cell_size = 3e-3\ndrag_library = \"";
    text += library();
    text += "\"\n" + fluidLines + "[[stage]]\nduration = 0.01\n";
    return text;
}
} // namespace

TEST(ExampleDragLibrary, AScenePicksItUp)
{
    EXPECT_NO_THROW(loadSceneText(sceneWithTheLibrary(""), "test.toml", builtinRegistry()));
}

TEST(ExampleDragLibrary, ItsDeclaredConstantIsSetByTheSceneAndChecked)
{
    // The library declares one constant, the exponent n of eps^-n (3.65); at Re = 10 the law is
    // (1 + 0.15 10^0.687) eps^-n, so n = 2.39 changes Fhat at eps = 0.5 by 2^(2.39 - 3.65).
    const DragLaw law = loadDragLibrary(library());
    ASSERT_EQ(law.constants.size(), 1u);
    EXPECT_STREQ(law.constants[0].name, "exponent");
    DragLaw changed = law;
    changed.values[0] = 2.39;
    EXPECT_NEAR(evaluateFhat(changed, 0.5, 10.0) / evaluateFhat(law, 0.5, 10.0), std::pow(2.0, 2.39 - 3.65), 1e-12);
    EXPECT_NO_THROW(
        loadSceneText(sceneWithTheLibrary("drag_library_constants = [2.39]\n"), "test.toml", builtinRegistry()));
    auto error = [](const std::string& lines) {
        try {
            loadSceneText(sceneWithTheLibrary(lines), "test.toml", builtinRegistry());
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(error("drag_library_constants = [2.39, 1.0]\n").find("2 values for the 1 constants"), std::string::npos);
    EXPECT_NE(error("drag_library_constants = [7.0]\n").find("value 1 (exponent) is 7, outside the law's range [1, 6]"),
              std::string::npos);
}
