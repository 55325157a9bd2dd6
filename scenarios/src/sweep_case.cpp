#include "sweep_case.hpp"

#include "summary_columns.hpp"
#include "overrides.hpp"
#include "table_check.hpp"
#include "write_whole.hpp"

#include <toml++/toml.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <set>
#include <sstream>

extern char** environ;

namespace pellet::cli {

namespace {

std::mutex gChildrenMutex;
std::set<pid_t> gChildren;

/// Runs argv with stdout and stderr into `log`; returns the exit code (128 + signal when killed).
int spawnAndWait(const std::vector<std::string>& argv, const std::filesystem::path& log)
{
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    int rc = 0;
    {
        std::lock_guard lock(gChildrenMutex); // registered before a signal can look for it
        rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
        if (rc == 0) gChildren.insert(pid);
    }
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error(argv[0] + ": cannot start: " + std::strerror(rc));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    {
        std::lock_guard lock(gChildrenMutex);
        gChildren.erase(pid);
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string readText(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The line a failed child explained itself with: its last "error:" line, else its last line.
std::string lastError(const std::filesystem::path& log)
{
    std::istringstream in(readText(log));
    std::string line, error, last;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        last = line;
        if (line.rfind("error:", 0) == 0) error = line;
    }
    return error.empty() ? last : error;
}

/// The case's fluid density for the buoyant weight: the sweep's, else the scene's [fluid].
double fluidDensity(const SweepPlan& plan, const SweepCase& c)
{
    if (plan.analysis.fluidDensity >= 0.0) return plan.analysis.fluidDensity;
    toml::table root = toml::parse_file(plan.scene.string());
    for (const auto& [key, value] : c.overrides) applyOverride(root, key, value, plan.file.string());
    return root["fluid"]["density"].value<double>().value_or(0.0);
}

std::string number(double v)
{
    std::ostringstream s;
    s << std::setprecision(6) << v;
    return s.str();
}

} // namespace

void interruptChildren()
{
    std::lock_guard lock(gChildrenMutex);
    for (pid_t pid : gChildren) kill(pid, SIGINT);
}

std::vector<std::string> resultColumns(const SweepPlan& plan)
{
    std::vector<std::string> c{"case"};
    c.insert(c.end(), plan.columns.begin(), plan.columns.end());
    for (const char* k : {"status", "exit_code", "wall_s", "message"}) c.push_back(k);
    c.insert(c.end(), summaryColumns().begin(), summaryColumns().end());
    return c;
}

std::vector<std::string> resultFields(const SweepPlan& plan, const CaseResult& r)
{
    const SweepCase& c = plan.cases[r.index];
    std::vector<std::string> f{c.id};
    f.insert(f.end(), c.values.begin(), c.values.end());
    f.push_back(r.status);
    f.push_back(r.exitCode < 0 ? "" : std::to_string(r.exitCode));
    f.push_back(r.status == "not_run" ? "" : number(r.wallSeconds));
    f.push_back(r.message);
    for (std::size_t k = 0; k < summaryColumns().size(); ++k) f.push_back(k < r.summary.size() ? r.summary[k] : "");
    return f;
}

CaseResult parseResult(const SweepPlan& plan, std::size_t index, const std::vector<std::string>& f)
{
    CaseResult r;
    r.index = index;
    const std::size_t at = 1 + plan.columns.size();
    if (f.size() != resultColumns(plan).size() || f[0] != plan.cases[index].id) return r;
    r.status = f[at];
    r.exitCode = f[at + 1].empty() ? -1 : std::stoi(f[at + 1]);
    r.wallSeconds = f[at + 2].empty() ? 0.0 : std::stod(f[at + 2]);
    r.message = f[at + 3];
    r.summary.assign(f.begin() + std::ptrdiff_t(at + 4), f.end());
    return r;
}

std::string csvLine(const std::vector<std::string>& fields)
{
    std::string line;
    for (std::size_t k = 0; k < fields.size(); ++k) {
        const std::string& v = fields[k];
        line += k ? "," : "";
        if (v.find_first_of(",\"\n") == std::string::npos) {
            line += v;
            continue;
        }
        line += '"';
        for (char ch : v) line += ch == '"' ? std::string("\"\"") : ch == '\n' ? std::string(" ") : std::string(1, ch);
        line += '"';
    }
    return line;
}

std::vector<std::string> splitCsvLine(const std::string& line)
{
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t k = 0; k < line.size(); ++k) {
        const char ch = line[k];
        if (quoted && ch == '"' && k + 1 < line.size() && line[k + 1] == '"')
            out.back() += '"', ++k;
        else if (ch == '"')
            quoted = !quoted;
        else if (ch == ',' && !quoted)
            out.emplace_back();
        else
            out.back() += ch;
    }
    return out;
}

CaseRunner::CaseRunner(const SweepPlan& plan, std::filesystem::path out, int threadsPerCase)
    : mPlan(plan), mOut(std::move(out)), mThreads(threadsPerCase)
{
    std::error_code ec;
    mExecutable = std::filesystem::read_symlink("/proc/self/exe", ec).string();
    if (ec) throw std::runtime_error("cannot find this executable (/proc/self/exe) to run the cases with");
}

std::optional<CaseResult> CaseRunner::prepare(std::size_t index) const
{
    const SweepCase& c = mPlan.cases[index];
    const auto dir = folder(index);
    std::ostringstream record;
    record << "scene " << mPlan.sceneAsWritten << " (relative to the sweep file)\n";
    for (const auto& [k, v] : c.overrides) record << "set " << k << "=" << v << "\n";
    const auto recordPath = dir / "case.txt";
    if (std::filesystem::exists(recordPath)) {
        if (readText(recordPath) != record.str())
            throw SceneError(dir.string() + " holds a case of another sweep (its case.txt differs from " + c.id +
                             " of " + mPlan.file.string() + "): give another --out, or remove the folder");
    } else {
        std::filesystem::create_directories(dir);
        writeWholeFile(recordPath, record.str());
    }
    std::ifstream result(dir / "result.csv");
    std::string header, line;
    if (!std::getline(result, header) || !std::getline(result, line)) return std::nullopt;
    CaseResult r = parseResult(mPlan, index, splitCsvLine(line));
    if (r.status != "done" || !std::filesystem::exists(dir / "out.h5")) return std::nullopt;
    return r;
}

CaseResult CaseRunner::run(std::size_t index, const std::atomic<bool>& stop) const
{
    const SweepCase& c = mPlan.cases[index];
    const auto dir = folder(index);
    const auto out = dir / "out.h5";
    CaseResult r;
    r.index = index;
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::string> argv{mExecutable,
                                  "run",
                                  mPlan.scene.string(),
                                  "--out",
                                  out.string(),
                                  "--log",
                                  (dir / "log.jsonl").string(),
                                  "--threads",
                                  std::to_string(mThreads),
                                  "--quiet"};
    for (const auto& [k, v] : c.overrides) argv.insert(argv.end(), {"--set", k + "=" + v});
    r.exitCode = spawnAndWait(argv, dir / "run.txt");
    r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.status = r.exitCode == 0 ? "done" : (r.exitCode == 130 || stop) ? "interrupted" : "failed";
    if (r.exitCode != 0) r.message = lastError(dir / "run.txt");
    if (r.status == "done" && !std::filesystem::exists(out))
        r.message = "the scene has no [output]: nothing to analyse";
    if (r.status == "done" && std::filesystem::exists(out) && !stop) {
        const std::vector<std::string> analyze{mExecutable,
                                               "analyze",
                                               out.string(),
                                               "--window",
                                               exactText(mPlan.analysis.window),
                                               "--height",
                                               mPlan.analysis.height,
                                               "--gravity",
                                               exactText(mPlan.analysis.gravity),
                                               "--fluid-density",
                                               exactText(fluidDensity(mPlan, c))};
        const int code = spawnAndWait(analyze, dir / "analyze.txt");
        std::ifstream csv(out.string() + ".analysis.csv");
        std::string header, line;
        if (code == 0 && std::getline(csv, header) && std::getline(csv, line)) {
            r.summary = splitCsvLine(line);
        } else {
            r.status = "analysis_failed", r.exitCode = code;
            r.message = lastError(dir / "analyze.txt");
        }
    }
    if (r.status != "interrupted")
        writeWholeFile(dir / "result.csv",
                       csvLine(resultColumns(mPlan)) + "\n" + csvLine(resultFields(mPlan, r)) + "\n");
    return r;
}

} // namespace pellet::cli
