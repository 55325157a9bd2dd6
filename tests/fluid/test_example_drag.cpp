// The template drag library (plugins/example_drag), built out of tree by example_drag.sh:
// pellet loads it, and its values are those of the built-in Wen-Yu law it reimplements.
#include "fluid_scenes.hpp"
#include "pellet/fluid/drag.hpp"
#include "scene.hpp"
#include "session.hpp"

#include <gtest/gtest.h>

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

TEST(ExampleDragLibrary, AScenePicksItUp)
{
    const std::string text = test::kGlass + test::oneSphere(0.05, 2.94e-3, false) + test::plugInPipe(0.1) +
                             "cell_size = 3e-3\ndrag_library = \"" + library() + R"("
[[stage]]
duration = 0.01
)";
    EXPECT_NO_THROW(loadSceneText(text, "test.toml", builtinRegistry()));
}
