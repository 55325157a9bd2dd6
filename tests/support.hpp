#pragma once
// Helpers shared by the tests: small worlds built in code, temporary folders.

#include "pellet/engine/world.hpp"
#include "session.hpp"

#include <filesystem>
#include <random>
#include <string>

namespace pellet::test {

inline std::filesystem::path sourceDir() { return PELLET_SOURCE_DIR; }

/// A fresh folder under the system's temporary directory, removed at scope exit.
struct TempDir {
    std::filesystem::path path;
    explicit TempDir(const std::string& tag)
    {
        path =
            std::filesystem::temp_directory_path() / ("pellet-" + tag + "-" + std::to_string(std::random_device{}()));
        std::filesystem::create_directories(path);
    }
    ~TempDir() { std::filesystem::remove_all(path); }
};

/// Runs scenarios/cases/pipe_settle.toml with its output in dir; returns the output's path.
std::filesystem::path runSettledPipe(const TempDir& dir);

/// A world with one material (and the same for walls) and one interaction.
inline void oneMaterial(World& w, double E, double nu, double rho, double e, double mu, double muRoll = 0.0)
{
    w.materials.add({"m", E, nu, rho});
    w.materials.setInteraction(0, 0, {e, mu, muRoll});
}

inline std::filesystem::path runSettledPipe(const TempDir& dir)
{
    RunOptions opt;
    opt.outputPath = dir.path / "pipe.h5";
    const Session s = runScene(sourceDir() / "scenarios/cases/pipe_settle.toml", opt);
    if (s.outcome.status != RunStatus::Completed) throw std::runtime_error("pipe_settle: " + s.outcome.message);
    return *opt.outputPath;
}

} // namespace pellet::test
