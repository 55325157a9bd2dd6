#include "sweep.hpp"

#include "command_line.hpp"
#include "duration.hpp"
#include "session.hpp"
#include "sweep_case.hpp"
#include "write_whole.hpp"

#ifdef PELLET_WITH_MPI
#include <mpi.h>
#endif

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>

namespace pellet::cli {

namespace {

std::atomic<bool> gStop{false};
void onSignal(int) { gStop = true; }

/// The rank and size of the MPI job this process belongs to (1 rank when not under mpirun).
struct Ranks {
    int rank = 0, size = 1;
};

bool launchedByMpirun()
{
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
        if (std::getenv(v)) return true;
    return false;
}

/// Cases handed to local worker threads; on rank 0 from the queue, elsewhere from rank 0.
class Scheduler {
public:
    Scheduler(const CaseRunner& runner, Ranks ranks, int jobs, std::deque<std::size_t> queue)
        : mRunner(runner), mRanks(ranks), mSlots(std::size_t(jobs)), mQueue(std::move(queue))
    {
    }

    /// Runs until every case is finished (or the sweep is stopped); `record` sees each result
    /// on rank 0.
    void run(const std::function<void(const CaseResult&)>& record)
    {
        mRecord = record;
        for (;;) {
            collectFinished();
            startIdleSlots();
            serveOtherRanks();
            const bool busy =
                std::any_of(mSlots.begin(), mSlots.end(), [](const Slot& s) { return s.thread != nullptr; });
            if (!busy && mNoMoreWork && mRemoteRunning == 0) break;
            if (gStop && !mForwarded) interruptChildren(), mForwarded = true;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
#ifdef PELLET_WITH_MPI
        if (mRanks.rank != 0) MPI_Send(nullptr, 0, MPI_CHAR, 0, kTagDone, MPI_COMM_WORLD);
#endif
    }

private:
    static constexpr int kTagRequest = 1, kTagAssign = 2, kTagResult = 3, kTagDone = 4;
    struct Slot {
        std::unique_ptr<std::thread> thread;
        std::atomic<bool> finished{false};
        CaseResult result;
    };

    /// The next case for this rank, or none.
    std::optional<std::size_t> next()
    {
        if (gStop) return std::nullopt;
        if (mRanks.rank == 0) {
            if (mQueue.empty()) return std::nullopt;
            const std::size_t i = mQueue.front();
            mQueue.pop_front();
            return i;
        }
#ifdef PELLET_WITH_MPI
        long index = -1;
        MPI_Send(nullptr, 0, MPI_CHAR, 0, kTagRequest, MPI_COMM_WORLD);
        MPI_Recv(&index, 1, MPI_LONG, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (index >= 0) return std::size_t(index);
#endif
        return std::nullopt;
    }

    void startIdleSlots()
    {
        for (auto& s : mSlots) {
            if (s.thread || mNoMoreWork) continue;
            const auto i = next();
            if (!i) {
                mNoMoreWork = true;
                break;
            }
            s.finished = false;
            s.thread = std::make_unique<std::thread>([this, &s, index = *i] {
                try {
                    s.result = mRunner.run(index, gStop);
                } catch (const std::exception& e) {
                    s.result = CaseResult{};
                    s.result.index = index, s.result.status = "failed", s.result.message = e.what();
                }
                s.finished = true;
            });
        }
    }

    void collectFinished()
    {
        for (auto& s : mSlots) {
            if (!s.thread || !s.finished) continue;
            s.thread->join();
            s.thread.reset();
            deliver(s.result);
        }
    }

    void deliver(const CaseResult& r)
    {
        if (mRanks.rank == 0) return mRecord(r);
#ifdef PELLET_WITH_MPI
        const std::string line = std::to_string(r.index) + "\n" + csvLine(resultFields(mRunner.plan(), r));
        MPI_Send(line.data(), int(line.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
#endif
    }

    /// Rank 0: answers requests for cases and takes the results of the other ranks.
    void serveOtherRanks()
    {
#ifdef PELLET_WITH_MPI
        if (mRanks.rank != 0 || mRanks.size == 1) return;
        for (;;) {
            int waiting = 0;
            MPI_Status st;
            MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &st);
            if (!waiting) return;
            int bytes = 0;
            MPI_Get_count(&st, MPI_CHAR, &bytes);
            std::string text(std::size_t(bytes), '\0');
            MPI_Recv(text.data(), bytes, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (st.MPI_TAG == kTagRequest) {
                long index = -1;
                if (!gStop && !mQueue.empty()) index = long(mQueue.front()), mQueue.pop_front();
                MPI_Send(&index, 1, MPI_LONG, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
            } else if (st.MPI_TAG == kTagResult) {
                const auto eol = text.find('\n');
                const std::size_t index = std::stoul(text.substr(0, eol));
                mRecord(parseResult(mRunner.plan(), index, splitCsvLine(text.substr(eol + 1))));
            } else if (st.MPI_TAG == kTagDone) {
                --mRemoteRunning;
            }
        }
#endif
    }

    const CaseRunner& mRunner;
    Ranks mRanks;
    std::vector<Slot> mSlots;
    std::deque<std::size_t> mQueue;
    std::function<void(const CaseResult&)> mRecord;
    bool mNoMoreWork = false, mForwarded = false;
    int mRemoteRunning = mRanks.rank == 0 ? mRanks.size - 1 : 0; ///< ranks that have not said they are done
};

/// results.csv, .json and .md: one row per case, in the order of the plan.
void writeResults(const SweepPlan& plan, const std::filesystem::path& out, const std::vector<CaseResult>& results)
{
    const auto columns = resultColumns(plan);
    std::ostringstream csv, js, md;
    csv << csvLine(columns) << "\n";
    js << "{\"sweep\":" << std::quoted(plan.name) << ",\"cases\":[";
    md << "# Sweep " << plan.name << "\n\nFrom `" << plan.file.string() << "`, base scene `" << plan.scene.string()
       << "`.\n\n|";
    for (const auto& c : columns) md << " " << c << " |";
    md << "\n|";
    for (std::size_t k = 0; k < columns.size(); ++k) md << "---|";
    md << "\n";
    for (const auto& r : results) {
        const auto f = resultFields(plan, r);
        csv << csvLine(f) << "\n";
        js << (r.index ? "," : "") << "{";
        md << "|";
        for (std::size_t k = 0; k < f.size(); ++k) {
            js << (k ? "," : "") << std::quoted(columns[k]) << ":" << std::quoted(f[k]);
            std::string cell = f[k];
            std::replace(cell.begin(), cell.end(), '|', '/');
            md << " " << cell << " |";
        }
        js << "}";
        md << "\n";
    }
    js << "]}\n";
    writeWholeFile(out / "results.csv", csv.str());
    writeWholeFile(out / "results.json", js.str());
    writeWholeFile(out / "results.md", md.str());
}

/// A rough CPU-time estimate of one case from this machine's measured rates (docs/sweeps.md):
/// 0.15 us a particle-step (the study's dilute beds), a fluid cell-step 0.02 us in the plug and
/// axial models, 1.5 us in the 3D model (k-epsilon, implicit Euler).
double estimatedCpuSeconds(const SweepPlan& plan, const SweepCase& c)
{
    RunOptions opt;
    opt.overrides = c.overrides;
    const Scene sc = loadPrepared(plan.scene, opt, PluginSetup::InsertionsOnly);
    double duration = 0.0;
    for (const auto& st : sc.stages) duration += st.duration;
    const double steps = duration / sc.world->settings.dt;
    double seconds = steps * double(sc.world->particles.size()) * 0.15e-6;
    toml::table root = toml::parse(sc.text);
    if (auto* f = root["fluid"].as_table()) {
        const double cell = (*f)["cell_size"].value<double>().value_or(1.0);
        const double r = (*f)["radius"].value<double>().value_or(0.0);
        const double h = (*f)["top"].value<double>().value_or(0.0) - (*f)["bottom"].value<double>().value_or(0.0);
        double volume = std::numbers::pi * r * r * h;
        if (const auto* lo = (*f)["box_min"].as_array(), *hi = (*f)["box_max"].as_array(); lo && hi) {
            volume = 1.0;
            for (std::size_t k = 0; k < 3 && k < lo->size() && k < hi->size(); ++k)
                volume *= (*hi)[k].value<double>().value_or(0.0) - (*lo)[k].value<double>().value_or(0.0);
        }
        const double cells = volume / (cell * cell * cell);
        const double interval = double((*f)["coupling_interval"].value<std::int64_t>().value_or(50));
        const bool threeD = (*f)["model"].value<std::string>().value_or("") == "volume_averaged";
        seconds += steps / interval * cells * (threeD ? 1.5e-6 : 0.02e-6);
    }
    return seconds;
}

int dryRun(const SweepPlan& plan)
{
    std::cout << "sweep " << plan.name << ": " << plan.cases.size() << " cases of " << plan.scene.string() << "\n";
    double total = 0.0;
    for (const auto& c : plan.cases) {
        const double s = estimatedCpuSeconds(plan, c);
        total += s;
        std::cout << "  " << c.id;
        for (std::size_t k = 0; k < plan.columns.size(); ++k)
            std::cout << "  " << plan.columns[k] << "=" << c.values[k];
        std::cout << "  (about " << durationText(s) << " CPU)\n   ";
        for (const auto& [k, v] : c.overrides) std::cout << " --set " << k << "=" << v;
        std::cout << "\n";
    }
    std::cout << "estimated CPU time: " << std::setprecision(3) << total / 3600.0
              << " CPU hours (rough: from this machine's rates, docs/sweeps.md)\n";
    return 0;
}

void checkPlots(const SweepPlan& plan)
{
    const auto columns = resultColumns(plan);
    for (const auto& p : plan.plots)
        for (const auto& c : {p.x, p.y})
            if (std::find(columns.begin(), columns.end(), c) == columns.end())
                throw SceneError(plan.file.string() + ": [[plot]] names '" + c +
                                 "', which is not a column of results.csv (" + csvLine(columns) + ")");
}

int drawPlots(const SweepPlan& plan, const std::filesystem::path& out)
{
    if (plan.plots.empty()) return 0;
    std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 '" + (executableDir() / "sweep_plots.py").string() + "' '" +
                      (out / "results.csv").string() + "'";
    for (const auto& p : plan.plots) cmd += " " + p.kind + ":" + p.x + ":" + p.y;
    if (std::system(cmd.c_str()) == 0) return 0;
    std::cerr << "error: the plot script failed: " << cmd << std::endl;
    return 1;
}

/// Every case checked as `pellet run` would check it, before any runs: hours are not spent on
/// a sweep whose tenth case has a bad override.
void checkEveryCase(const SweepPlan& plan, const std::string& file)
{
    for (const auto& c : plan.cases) {
        try {
            LoadOptions lo;
            lo.overrides = c.overrides;
            loadScene(plan.scene, builtinRegistry(), lo);
        } catch (const SceneError& e) {
            throw SceneError(std::string(e.what()) + " (in " + c.id + " of " + file + ")");
        }
    }
}

/// The sweep file's threads, or the node's cores shared by the cases that run at once on it
/// (MPI ranks on one node each run --jobs cases).
int threadsPerCase(const SweepPlan& plan, int jobs, const Ranks& ranks)
{
    if (plan.threads > 0) return plan.threads;
    const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
    const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
    const int perNode = std::max(1, jobs) * (ranks.size > 1 && local ? std::max(1, std::atoi(local)) : 1);
    return std::max(1, cores / perNode);
}

/// Rank 0: the sweep's folder made, the cases already done read back into `results`, the others
/// queued; says so.
std::deque<std::size_t> casesToRun(const SweepPlan& plan, const CaseRunner& runner, const std::filesystem::path& out,
                                   std::vector<CaseResult>& results, int jobs, const Ranks& ranks, int threads)
{
    std::filesystem::create_directories(out);
    std::deque<std::size_t> queue;
    std::size_t skipped = 0;
    for (std::size_t i = 0; i < plan.cases.size(); ++i) {
        results[i].index = i;
        if (auto done = runner.prepare(i))
            results[i] = *done, ++skipped;
        else
            queue.push_back(i);
    }
    std::cerr << "[sweep] " << plan.name << ": " << plan.cases.size() << " cases, " << skipped << " already done, "
              << queue.size() << " to run, " << jobs << " at once"
              << (ranks.size > 1 ? " on each of " + std::to_string(ranks.size) + " ranks" : "") << ", " << threads
              << " thread" << (threads == 1 ? "" : "s") << " each" << std::endl;
    return queue;
}

} // namespace

int sweep(const SweepOptions& o)
{
    const SweepPlan plan = loadSweep(o.file);
    checkPlots(plan);
    if (o.dryRun) return dryRun(plan);
    checkEveryCase(plan, o.file);
    Ranks ranks;
#ifdef PELLET_WITH_MPI
    if (launchedByMpirun()) {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &ranks.rank);
        MPI_Comm_size(MPI_COMM_WORLD, &ranks.size);
    }
    struct Finalize {
        ~Finalize()
        {
            int up = 0;
            MPI_Initialized(&up);
            if (up) MPI_Finalize();
        }
    } finalize;
#else
    if (launchedByMpirun() && std::getenv("OMPI_COMM_WORLD_SIZE") && std::atoi(std::getenv("OMPI_COMM_WORLD_SIZE")) > 1)
        throw SceneError("this pellet was built without MPI (libopenmpi-dev missing at build time): under mpirun "
                         "every rank would run the whole sweep");
#endif
    const std::filesystem::path out = o.out;
    const int threads = threadsPerCase(plan, o.jobs, ranks);
    const CaseRunner runner(plan, out, threads);
    std::vector<CaseResult> results(plan.cases.size());
    std::deque<std::size_t> queue;
    if (ranks.rank == 0) queue = casesToRun(plan, runner, out, results, o.jobs, ranks, threads);
#ifdef PELLET_WITH_MPI
    if (ranks.size > 1) MPI_Barrier(MPI_COMM_WORLD); // the folders exist before any rank runs a case
#endif
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);

    const auto start = std::chrono::steady_clock::now();
    std::size_t finished = 0, failed = 0;
    const std::size_t toRun = queue.size();
    Scheduler scheduler(runner, ranks, std::max(1, o.jobs), std::move(queue));
    scheduler.run([&](const CaseResult& r) {
        results[r.index] = r;
        if (r.status == "interrupted") return;
        ++finished;
        failed += r.status != "done";
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::cerr << "[sweep] " << plan.cases[r.index].id << " " << r.status << " in " << durationText(r.wallSeconds)
                  << (r.status == "done" ? "" : ": " + r.message) << "  (" << finished << "/" << toRun << ", " << failed
                  << " failed, ETA " << durationText(elapsed / double(finished) * double(toRun - finished)) << ")"
                  << std::endl;
        writeResults(plan, out, results); // a table of what is finished, whenever the sweep stops
    });
    if (ranks.rank != 0) return 0;
    writeResults(plan, out, results);
    std::cerr << "[sweep] results: " << (out / "results.csv").string() << std::endl;
    if (gStop) {
        std::cerr << "[sweep] interrupted: the finished cases are kept; run the same command again to resume"
                  << std::endl;
        return 130;
    }
    const int plots = o.plots ? drawPlots(plan, out) : 0;
    return failed ? 3 : plots;
}

} // namespace pellet::cli
