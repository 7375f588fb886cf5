#include "worker/study/closed_loop.h"

#include <algorithm>
#include <memory>
#include <thread>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "worker/planner/train/windows.h"

namespace stitchlab::worker {
namespace {

torch::Tensor StateTensor(const float* state, int64_t dim) {
  return torch::from_blob(const_cast<float*>(state), {dim}, torch::kFloat32).clone();
}

}  // namespace

torch::Tensor FirstPlanCondition(const TaskRuntime& task, const TrainedModel& trained, int start,
                                 int goal) {
  const int64_t history = trained.model->condition_states();
  const int64_t goal_row = trained.model->reads_goal() ? 1 : 0;
  if (history + goal_row == 0) return {};
  const int64_t dim = task.state_dim();
  torch::Tensor condition = torch::zeros({1, history + goal_row, dim});
  condition[0]
      .slice(0, 0, history)
      .copy_(torch::tensor(task.EndpointState(start)).expand({history, dim}));
  if (goal_row > 0) condition[0][history].copy_(torch::tensor(task.GoalState(goal)));
  return trained.checkpoint.normalizer.Normalize(condition);
}

absl::StatusOr<ClosedLoopRollouts> RunClosedLoop(
    const TaskRuntime& task, const TrainedModel& trained, const planner::Sampler& sampler,
    int64_t execution_horizon, const std::vector<std::vector<float>>& starts,
    const std::vector<int>& goals, torch::Generator& generator, int threads,
    const std::function<bool()>& stop) {
  const planner::TrainOptions& train = trained.checkpoint.train;
  const planner::Normalizer& normalizer = trained.checkpoint.normalizer;
  const int64_t batch = static_cast<int64_t>(starts.size());
  const int64_t horizon = train.horizon, skip = train.skip, dim = task.state_dim();
  const int64_t history = trained.model->condition_states();
  const int64_t goal_row = trained.model->reads_goal() ? 1 : 0;
  // Index of the present in the plan window: the inpainted first state, or (behind an encoder)
  // the observation just before the window.
  const int64_t inpainted = train.fixed_first_states;
  const int64_t future = history > 0 ? horizon : horizon - inpainted;
  if (history == 0 && inpainted == 0) {
    return absl::InvalidArgumentError(
        "sample.execution_horizon: the planner neither inpaints the present (train.free_start) "
        "nor reads it (model.chi_unet.observation_states)");
  }
  if (execution_horizon < 1 || execution_horizon > future) {
    return absl::InvalidArgumentError(absl::StrCat("sample.execution_horizon: must be in [1, ",
                                                   future, "] (the plan's future states), got ",
                                                   execution_horizon));
  }
  if (train.fixed_last_states > 0 || (task.goal_conditioned() && goal_row == 0)) {
    return absl::InvalidArgumentError(
        "sample.execution_horizon: closed-loop execution on a goal-conditioned task needs a "
        "planner that reads its goal (model.chi_unet.goal_condition); a window shorter than the "
        "episode cannot inpaint it");
  }
  if (goals.size() != starts.size()) {
    return absl::InvalidArgumentError("closed loop: one goal per start");
  }
  std::vector<std::vector<float>> goal_states(batch);
  for (int64_t k = 0; k < batch && goal_row > 0; ++k) {
    goal_states[k] = task.GoalState(goals[k]);
    if (static_cast<int64_t>(goal_states[k].size()) != dim) {
      return absl::InvalidArgumentError(
          "model.chi_unet.goal_condition: the task has no goal state to condition on");
    }
  }
  std::vector<std::unique_ptr<sim::Episode>> episodes;
  ClosedLoopRollouts out;
  out.plans.resize(batch);
  std::vector<std::vector<int32_t>> replan_steps(batch);
  for (int64_t k = 0; k < batch; ++k) {
    episodes.push_back(task.Begin(starts[k], goals[k]));
    out.plans[k].state_dim = static_cast<int>(dim);
  }
  // The episodes share episode_steps and step in lockstep.
  while (episodes.front()->steps_left() > 0) {
    if (stop && stop()) return absl::AbortedError("sample: stopped");
    torch::Tensor present = torch::empty({batch, dim});
    torch::Tensor observed = torch::empty({batch, std::max<int64_t>(history + goal_row, 1), dim});
    for (int64_t k = 0; k < batch; ++k) {
      const sim::Trajectory& executed = episodes[k]->executed();
      const int now = episodes[k]->steps_taken();
      present[k].copy_(StateTensor(executed.state(now), dim));
      for (int64_t j = 0; j < history; ++j) {
        const int64_t at = std::max<int64_t>(0, now - (history - 1 - j) * skip);
        observed[k][j].copy_(StateTensor(executed.state(static_cast<int>(at)), dim));
      }
      if (goal_row > 0) observed[k][history].copy_(torch::tensor(goal_states[k]));
      replan_steps[k].push_back(now);
    }
    planner::Inpainting inpainting;
    if (inpainted > 0) {
      inpainting.mask = torch::zeros({1, horizon, dim}, torch::kBool);
      inpainting.mask.slice(1, 0, inpainted).fill_(true);
      inpainting.prior = normalizer.Normalize(present.unsqueeze(1).expand({batch, horizon, dim}));
    }
    if (history + goal_row > 0) inpainting.observations = normalizer.Normalize(observed);
    STITCHLAB_ASSIGN_OR_RETURN(
        const torch::Tensor plans,
        sampler.Sample(*trained.model, batch, horizon, dim, inpainting, {}, generator));
    const torch::Tensor raw = normalizer.Unnormalize(plans).contiguous();
    // From the present on: [present, the planned future states].
    const torch::Tensor ahead =
        history > 0 ? torch::cat({present.unsqueeze(1), raw}, 1) : raw.slice(1, inpainted - 1);
    const torch::Tensor full = planner::Upsample(ahead.contiguous(), skip).contiguous();
    std::vector<sim::Trajectory> chunks(batch);
    for (int64_t k = 0; k < batch; ++k) {
      chunks[k].state_dim = static_cast<int>(dim);
      const float* data = full[k].data_ptr<float>();
      chunks[k].states.assign(data, data + full[k].numel());
      const float* low = raw[k].data_ptr<float>();
      out.plans[k].states.insert(out.plans[k].states.end(), low, low + raw[k].numel());
    }
    const int steps = static_cast<int>(execution_horizon * skip);
    std::vector<std::thread> pool;
    for (int w = 0; w < std::max(1, threads); ++w) {
      pool.emplace_back([&, w] {
        for (int64_t k = w; k < batch; k += std::max(1, threads)) {
          episodes[k]->Follow(chunks[k], steps);
        }
      });
    }
    for (std::thread& t : pool) t.join();
  }
  for (int64_t k = 0; k < batch; ++k) {
    out.rollouts.push_back(episodes[k]->Finish());
    out.rollouts.back().marked_steps = std::move(replan_steps[k]);
  }
  return out;
}

}  // namespace stitchlab::worker
