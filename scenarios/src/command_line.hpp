#pragma once
// What pellet's programs (pellet, pellet-analyze) share on their command lines: the exit
// codes and the parse that turns --help and a bad option into them.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>

namespace pellet::cli {

/// 0 done, 2 bad input (nothing run, nothing written), 3 the run failed (diagnosis printed,
/// output left as *.partial), 130 interrupted, 1 any other error.
constexpr int kExitBadInput = 2, kExitFailed = 3, kExitInterrupted = 130;

/// Parses argv into app; the exit code to leave with at once (--help: 0, a bad option: 2 with
/// CLI11's message), or nothing when the program goes on.
inline std::optional<int> parseArguments(CLI::App& app, int argc, char** argv)
{
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return kExitBadInput;
    }
    return std::nullopt;
}

/// The folder of the running executable, where the build puts its companions (pellet-analyze,
/// the plot scripts); "." if /proc/self/exe cannot be read.
inline std::filesystem::path executableDir()
{
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::path(".") : exe.parent_path();
}

} // namespace pellet::cli
