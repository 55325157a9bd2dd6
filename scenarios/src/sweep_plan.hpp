#pragma once
/// @file sweep_plan.hpp
/// A sweep file (docs/sweeps.md) to the list of its cases: a base scene, axes of values (lists
/// or linear/logarithmic ranges) crossed between groups and zipped within one, keys derived
/// from the axes by arithmetic, and seeds for ensembles. Each case is the base scene with a
/// list of `--set` overrides. Bad files fail with SceneError (file, line, key, reason).

#include "scene.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pellet {

/// How each case's output is analysed (`pellet analyze`'s options).
struct SweepAnalysis {
    double window = 2.0;
    std::string height = "top_fraction:0.05";
    double gravity = 9.81;
    double fluidDensity = -1.0; ///< < 0: the case's own [fluid] density, 0 without a fluid
};

/// A picture of the results (analysis/plots/sweep_plots.py).
struct SweepPlot {
    std::string kind; ///< "mean" (y against x, ensemble error bars) or "regime" (a map in x, y)
    std::string x, y;
};

struct SweepCase {
    std::string id;                  ///< "case-0007": its folder under the sweep's output
    std::vector<std::string> values; ///< one per column of SweepPlan::columns, as text
    Overrides overrides;             ///< the fixed ones, the axes', the derived keys', the seed
};

struct SweepPlan {
    std::filesystem::path file;  ///< the sweep file
    std::filesystem::path scene; ///< the base scene (relative to the sweep file when written so)
    std::string sceneAsWritten;  ///< [sweep] scene, as the file gives it (the cases' record)
    std::string name;
    std::vector<std::string> columns; ///< the axes' names, then "seed"
    std::vector<SweepCase> cases;
    SweepAnalysis analysis;
    std::vector<SweepPlot> plots;
    int threads = 0; ///< per case; 0: the cores shared out among the cases that run at once
};

SweepPlan loadSweep(const std::filesystem::path& file);
SweepPlan loadSweepText(const std::string& text, const std::filesystem::path& file);

/// The sweep file's tables and keys, for `pellet info --markdown` and docs/sweeps.md.
std::vector<TableDoc> sweepTables();

/// Evaluates an arithmetic expression (+ - * / ^, parentheses, sqrt exp log abs) over named
/// values; throws std::invalid_argument naming what it cannot read.
double evaluate(const std::string& expression, const std::map<std::string, double>& variables);

} // namespace pellet
