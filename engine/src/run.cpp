#include "pellet/engine/run.hpp"

#include <chrono>
#include <cmath>

namespace pellet {

std::atomic<bool>& stopRequested()
{
    static std::atomic<bool> flag{false};
    return flag;
}

namespace {

// The tolerance keeps a duration of exactly n steps at n despite round-off in duration / dt.
std::uint64_t stageSteps(const Stage& s, double dt) { return std::uint64_t(std::ceil(s.duration / dt - 1e-6)); }

bool conditionMet(const World& w, const Stage& s, std::uint64_t stepsInStage)
{
    if (!s.kineticEnergyBelow) return false;
    if (double(stepsInStage) * w.settings.dt < s.minDuration) return false;
    if (stepsInStage % s.checkInterval != 0) return false;
    return w.kineticEnergy() < *s.kineticEnergyBelow;
}

} // namespace

RunOutcome runStages(World& world, const std::vector<Stage>& stages, bool restarting, const ProgressSink& progress,
                     double progressIntervalSeconds)
{
    using Clock = std::chrono::steady_clock;
    const auto begin = Clock::now();
    if (!restarting) world.initialize();
    for (auto& p : world.plugins) p->start(world);

    std::uint64_t remainingSteps = 0; // upper bound, for the ETA
    for (std::size_t k = world.run.stage; k < stages.size(); ++k)
        remainingSteps += stageSteps(stages[k], world.settings.dt);
    if (world.run.stage < stages.size())
        remainingSteps -= std::min(remainingSteps, world.step - world.run.stageStartStep);

    RunOutcome out;
    auto lastReport = Clock::now();
    std::uint64_t stepsAtReport = world.step;
    auto finish = [&](RunStatus status, std::string message) {
        for (auto& p : world.plugins) p->finish(world, status);
        out.status = status;
        out.message = std::move(message);
        out.wallSeconds = std::chrono::duration<double>(Clock::now() - begin).count();
        return out;
    };

    for (; world.run.stage < stages.size(); ++world.run.stage, world.run.stageStartStep = world.step) {
        const Stage& stage = stages[world.run.stage];
        const std::uint64_t steps = stageSteps(stage, world.settings.dt);
        for (std::size_t k = 0; k < world.walls.size(); ++k)
            world.walls[k]->setVelocity(int(k) == stage.movingWall ? stage.wallVelocity : Vec3{});
        for (;;) {
            const std::uint64_t inStage = world.step - world.run.stageStartStep;
            if (inStage >= steps || conditionMet(world, stage, inStage)) break;
            if (stopRequested())
                return finish(RunStatus::Interrupted, "interrupted at t = " + std::to_string(world.time) + " s");
            if (!world.advance()) {
                out.smallerStepMayHelp = !world.failureFromPlugin();
                return finish(RunStatus::Failed, *world.failure());
            }
            if (remainingSteps > 0) --remainingSteps;
            if (progress && (world.step & 63) == 0) {
                const double since = std::chrono::duration<double>(Clock::now() - lastReport).count();
                if (since >= progressIntervalSeconds) {
                    Progress pr;
                    pr.stage = stage.name;
                    pr.time = world.time;
                    pr.stageEnd = double(world.run.stageStartStep + steps) * world.settings.dt;
                    pr.step = world.step;
                    pr.stepsPerSecond = double(world.step - stepsAtReport) / since;
                    pr.etaSeconds = pr.stepsPerSecond > 0 ? double(remainingSteps) / pr.stepsPerSecond : 0.0;
                    pr.kineticEnergy = world.kineticEnergy();
                    progress(pr);
                    lastReport = Clock::now();
                    stepsAtReport = world.step;
                }
            }
        }
    }
    for (auto& wall : world.walls) wall->setVelocity({});
    return finish(RunStatus::Completed, "completed at t = " + std::to_string(world.time) + " s");
}

} // namespace pellet
