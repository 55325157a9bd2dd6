#pragma once
// One case of a sweep: its folder, its run and analysis as child processes, its result row
// (written to the folder, read back when the sweep resumes).

#include "sweep_plan.hpp"

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace pellet::cli {

/// A case's line of results.csv.
struct CaseResult {
    std::size_t index = 0;
    std::string status = "not_run"; ///< done, failed, analysis_failed, interrupted, not_run
    int exitCode = -1;
    double wallSeconds = 0.0;
    std::string message;
    std::vector<std::string> summary; ///< one per summaryColumns(), empty when unknown
};

/// The columns of results.csv: case, the plan's columns, status, exit_code, wall_s, message,
/// then the analysis's summary.
std::vector<std::string> resultColumns(const SweepPlan& plan);
std::vector<std::string> resultFields(const SweepPlan& plan, const CaseResult& r);
/// The inverse of resultFields (an empty result when the line is not one of this plan's).
CaseResult parseResult(const SweepPlan& plan, std::size_t index, const std::vector<std::string>& fields);

std::string csvLine(const std::vector<std::string>& fields);
std::vector<std::string> splitCsvLine(const std::string& line);

/// Runs child processes and stops them on request (the sweep's Ctrl-C).
class CaseRunner {
public:
    CaseRunner(const SweepPlan& plan, std::filesystem::path out, int threadsPerCase);

    /// Makes the case's folder and writes its record (case.txt); throws SceneError when the
    /// folder holds another sweep's case. Returns the finished result if the case is done.
    std::optional<CaseResult> prepare(std::size_t index) const;
    /// Runs the case (pellet run, then pellet analyze) and writes its result.csv.
    CaseResult run(std::size_t index, const std::atomic<bool>& stop) const;

    std::filesystem::path folder(std::size_t index) const { return mOut / mPlan.cases[index].id; }
    const SweepPlan& plan() const { return mPlan; }

private:
    const SweepPlan& mPlan;
    std::filesystem::path mOut;
    int mThreads;
    std::string mExecutable;
};

/// Sends SIGINT to every child process a CaseRunner started that is still running.
void interruptChildren();

} // namespace pellet::cli
