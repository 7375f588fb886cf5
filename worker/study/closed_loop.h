#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/trajectory.h"
#include "worker/planner/diffusion/sampler.h"
#include "worker/study/planner_config.h"
#include "worker/task_runtime.h"

namespace stitchlab::worker {

// What closed-loop execution of one batch produced, per rollout.
struct ClosedLoopRollouts {
  // The executed trajectories, scored as any rollout; marked_steps: the control step of each
  // plan, 0 first.
  std::vector<sim::Rollout> rollouts;
  std::vector<sim::Trajectory> plans;  // every plan drawn, back to back, raw units, low rate.
};

// What a conditioned network (DenoiserImpl::condition_states, reads_goal) reads for an episode's
// first plan from endpoint `start` toward `goal` (-1: the task's own goal): the start repeated
// as the history, then the goal state; normalised, [1, rows, state_dim]. Undefined for a network
// without a condition.
torch::Tensor FirstPlanCondition(const TaskRuntime& task, const TrainedModel& trained, int start,
                                 int goal);

// Diffusion Policy's execution (paper §"comp_methods", Chi et al. 2023): each of the batch's
// episodes starts at its start state; all of them then repeatedly plan a window from the
// simulated present (its first state inpainted, or the last observation_states states, `skip`
// apart and the start repeated before it, read by the network's encoder; a network that reads
// its goal also reads the episode's goal state there), follow the plan's
// next `execution_horizon` states (execution_horizon · skip control steps, up-sampled as
// open-loop plans are), and plan again, until the episodes end. The batch's plans are drawn in
// one sampler call per round; rollouts are followed on `threads` threads.
// `goals`: per episode, the endpoint it is scored against on a goal-conditioned task (-1: the
// task's own goal). InvalidArgumentError naming sample.execution_horizon when the plans hold
// fewer future states, or on a goal-conditioned task when the network does not read its goal;
// AbortedError when `stop` returns true between rounds.
absl::StatusOr<ClosedLoopRollouts> RunClosedLoop(
    const TaskRuntime& task, const TrainedModel& trained, const planner::Sampler& sampler,
    int64_t execution_horizon, const std::vector<std::vector<float>>& starts,
    const std::vector<int>& goals, torch::Generator& generator, int threads,
    const std::function<bool()>& stop);

}  // namespace stitchlab::worker
