// libFuzzer target for the scene loader: any bytes must give a scene or a SceneError /
// SetupError, never a crash, a hang or undefined behaviour. Built with clang only
// (-DPELLET_FUZZ=ON, see docs/fuzzing.md); CI runs it on the seed scenes (scripts/fuzz.sh).

#include "session.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const auto dir = [] {
        auto d = std::filesystem::temp_directory_path() / "pellet-fuzz";
        std::filesystem::create_directories(d);
        return d;
    }();
    pellet::LoadOptions options;
    options.outputPath = dir / "out.h5";
    try {
        pellet::Scene scene = pellet::loadSceneText(std::string(reinterpret_cast<const char*>(data), size),
                                                    dir / "fuzz.toml", pellet::builtinRegistry(), options);
        // The derived numbers too, but no insertion: a valid count may be huge.
        (void)scene.stages.size();
    } catch (const pellet::SceneError&) {
    } catch (const pellet::SetupError&) {
    }
    return 0;
}
