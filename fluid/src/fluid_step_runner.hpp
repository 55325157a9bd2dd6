#pragma once
// Runs the overlapped fluid step beside the DEM (docs/fluid.md, "Overlapped fluid steps") as a
// task of TBB's scheduler, in an arena of its own: the threads the run was given (--threads)
// are all there is, no thread of pellet's own beside them. While the particles' side steps, the
// scheduler's workers take the fluid step and its parallel loops; when the particles' side
// waits for it, its thread joins the arena and helps. The DEM's thread never picks the fluid
// step up inside one of its own parallel loops: the step lives in the other arena.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <functional>

namespace pellet::fluid {

/// One fluid step at a time: start() hands it to the arena and returns, wait() returns when it
/// is done and rethrows what it threw.
class FluidStepRunner {
public:
    FluidStepRunner()
        : mArena(int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)),
                 1) // one slot for the thread that waits
    {
    }
    // noexcept although tbb::task_group's destructor is not (it throws when no one waited): this
    // one waits first, and the plugin that owns it has a non-throwing destructor like every plugin.
    ~FluidStepRunner() noexcept
    {
        try {
            wait();
        } catch (...) { // a step's failure was reported by the wait that was due, or nobody waits
        }
    }
    FluidStepRunner(const FluidStepRunner&) = delete;
    FluidStepRunner& operator=(const FluidStepRunner&) = delete;

    void start(std::function<void()> step)
    {
        mArena.execute([&] { mGroup.run(std::move(step)); });
    }
    void wait()
    {
        mArena.execute([&] { mGroup.wait(); });
    }

private:
    tbb::task_arena mArena;
    tbb::task_group mGroup;
};

} // namespace pellet::fluid
