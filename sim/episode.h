#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "sim/trajectory.h"

namespace stitchlab::sim {

// A rollout executed piece by piece, for planners that replan from the simulated state
// (Diffusion Policy): read State(), Follow() a plan for some control steps, repeat, then
// Finish(). A task's open-loop Execute(plan) is exactly Begin at the plan's first state,
// Follow(plan, episode_steps) and Finish(), so closed- and open-loop rollouts are scored by the
// same code. Owns its simulator world; one thread at a time.
class Episode {
 public:
  virtual ~Episode() = default;

  // The measured state now, [state_dim] (the start before any step).
  virtual std::vector<float> State() const = 0;
  // The states so far: the start, then one per control step taken.
  const Trajectory& executed() const { return executed_; }
  int steps_taken() const { return taken_; }
  int steps_left() const { return episode_steps_ - taken_; }
  // Runs min(steps, steps_left()) control steps of the task's plan-following controller.
  // `plan` is indexed by control step from now: its state 0 is the present, step k aims at its
  // state k + 1, and its last state is held once it runs out. An empty plan, or one of another
  // state dimension, ends the agent's life (the maze) or holds the gripper (manipulation), as
  // the open-loop Execute treats such plans.
  void Follow(const Trajectory& plan, int steps);
  // The rollout: every state since the start (steps_taken() + 1 of them), survival, success and
  // primitives as of now. The episode cannot be followed further afterwards.
  virtual Rollout Finish() = 0;

 protected:
  Episode(int episode_steps, int state_dim) : episode_steps_(episode_steps) {
    executed_.state_dim = state_dim;
  }
  // One control step toward `target` (nullptr: the plan is unusable); Record()s the new state.
  virtual void StepToward(const float* target) = 0;
  void Record(const float* state) { executed_.Append(state); }
  Trajectory TakeExecuted() { return std::move(executed_); }

 private:
  Trajectory executed_;
  int episode_steps_;
  int taken_ = 0;
};

inline void Episode::Follow(const Trajectory& plan, int steps) {
  const bool usable = plan.length() > 0 && plan.state_dim == executed_.state_dim;
  for (int k = 0; k < steps && taken_ < episode_steps_; ++k, ++taken_) {
    StepToward(usable ? plan.state(std::min(k + 1, plan.length() - 1)) : nullptr);
  }
}

}  // namespace stitchlab::sim
