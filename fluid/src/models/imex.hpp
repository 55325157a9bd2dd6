#pragma once
// The ARKStep IMEX integration the axial and volume_averaged models share: one integrator kept
// over the run, re-initialised at each fluid step (the coupling changes the right-hand sides
// between steps), with the last step size carried over, since ReInit forgets it.
#include <arkode/arkode_arkstep.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace pellet::fluid {

class ImexIntegrator {
public:
    struct Counts {
        int steps = 0, evaluations = 0, linearIterations = 0;
    };

    /// `who` names the model in error messages. y holds the initial state at t.
    ImexIntegrator(std::string who, ARKRhsFn explicitPart, ARKRhsFn implicitPart, void* user, double t, N_Vector y,
                   SUNContext ctx, double relativeTolerance, double absoluteTolerance)
        : mWho(std::move(who)), mExplicit(explicitPart), mImplicit(implicitPart)
    {
        mMem = ARKStepCreate(explicitPart, implicitPart, t, y, ctx);
        if (!mMem) throw std::runtime_error(mWho + ": ARKStepCreate failed");
        check(ARKStepSetUserData(mMem, user), "ARKStepSetUserData");
        check(ARKStepSStolerances(mMem, relativeTolerance, absoluteTolerance), "tolerances");
        check(ARKStepSetMaxNumSteps(mMem, 100000), "ARKStepSetMaxNumSteps");
    }
    ~ImexIntegrator() { ARKStepFree(&mMem); }
    ImexIntegrator(const ImexIntegrator&) = delete;
    ImexIntegrator& operator=(const ImexIntegrator&) = delete;

    /// The ARKStep memory, for the model's own settings (linear solver, order, ...).
    void* memory() const { return mMem; }
    void check(int flag, const char* what) const
    {
        if (flag < 0) throw std::runtime_error(mWho + ": SUNDIALS " + what + " failed (" + std::to_string(flag) + ")");
    }

    /// n > 0: n equal steps per advance, without error control (the tolerances then set only the
    /// linear solves); 0: adaptive steps.
    void setFixedSteps(int n) { mFixedSteps = n; }

    /// Advances y from t to t + dt; the counts are this step's.
    Counts advance(double t, double dt, N_Vector y)
    {
        check(ARKStepReInit(mMem, mExplicit, mImplicit, t, y), "ARKStepReInit");
        check(ARKStepSetStopTime(mMem, t + dt), "ARKStepSetStopTime");
        if (mFixedSteps > 0)
            check(ARKStepSetFixedStep(mMem, dt / mFixedSteps), "ARKStepSetFixedStep");
        else if (mLastStep > 0.0)
            check(ARKStepSetInitStep(mMem, std::min(mLastStep, dt)), "ARKStepSetInitStep");
        double reached = t;
        check(ARKStepEvolve(mMem, t + dt, y, &reached, ARK_NORMAL), "ARKStepEvolve");
        long steps = 0, fe = 0, fi = 0, lin = 0;
        ARKStepGetNumSteps(mMem, &steps);
        ARKStepGetNumRhsEvals(mMem, &fe, &fi);
        ARKStepGetNumLinIters(mMem, &lin);
        ARKStepGetLastStep(mMem, &mLastStep);
        return {int(steps), int(fe + fi), int(lin)};
    }

    /// The step size carried from one fluid step to the next (a checkpoint carries it too).
    double lastStep() const { return mLastStep; }
    void setLastStep(double h) { mLastStep = h; }

private:
    std::string mWho;
    ARKRhsFn mExplicit, mImplicit;
    void* mMem = nullptr;
    double mLastStep = 0.0;
    int mFixedSteps = 0;
};

} // namespace pellet::fluid
