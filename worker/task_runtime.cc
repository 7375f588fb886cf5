#include "worker/task_runtime.h"

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/names.h"

namespace stitchlab::worker {

sim::MazeOptions MazeOptionsFrom(const v1::MazeConfig& config) {
  sim::MazeOptions options;
  if (config.size() > 0) options.size = config.size();
  options.episode_steps = config.episode_steps();
  options.strict_collision = config.strict_collision();
  if (config.kill_after_steps() > 0) options.kill_after_steps = config.kill_after_steps();
  if (config.action_noise() > 0) options.action_noise = config.action_noise();
  if (config.max_step() > 0) options.max_step = config.max_step();
  return options;
}

sim::Trajectory TrajectoryOf(const v1::TrajectoryRecord& record, int state_dim) {
  sim::Trajectory t;
  t.state_dim = state_dim;
  t.states.assign(record.states().begin(), record.states().end());
  return t;
}

absl::StatusOr<std::unique_ptr<TaskRuntime>> TaskRuntime::Create(const v1::Dataset& dataset) {
  const v1::TaskKind kind = dataset.task().kind();
  if (kind != v1::TASK_KIND_MAZE && kind != v1::TASK_KIND_MAZE_GC) {
    return absl::UnimplementedError(absl::StrCat(
        "task.kind ", ShortEnumName(v1::TaskKind_descriptor()->FindValueByNumber(kind)),
        " is not simulated by this worker yet (maze, maze_gc are)"));
  }
  std::unique_ptr<TaskRuntime> runtime(new TaskRuntime());
  STITCHLAB_ASSIGN_OR_RETURN(
      sim::MazeGoalConditioned gc,
      sim::MazeGoalConditioned::Create(MazeOptionsFrom(dataset.task().maze())));
  runtime->gc_.emplace(std::move(gc));
  if (dataset.state_dim() != runtime->state_dim()) {
    return absl::InvalidArgumentError(
        absl::StrCat("dataset.state_dim: the maze has 2, got ", dataset.state_dim()));
  }
  runtime->goal_conditioned_ = kind == v1::TASK_KIND_MAZE_GC;
  if (runtime->goal_conditioned_) {
    std::vector<sim::Trajectory> training;
    for (const v1::TrajectoryRecord& record : dataset.trajectories()) {
      training.push_back(TrajectoryOf(record, dataset.state_dim()));
    }
    runtime->pairs_ = runtime->gc_->EvaluationPairs(training);
  }
  return runtime;
}

std::vector<float> TaskRuntime::StartState() const { return IntersectionState(0); }

std::vector<float> TaskRuntime::IntersectionState(int intersection) const {
  const auto [x, y] = gc_->Position(intersection);
  return {static_cast<float>(x), static_cast<float>(y)};
}

sim::Rollout TaskRuntime::Execute(const sim::Trajectory& plan, int goal) const {
  if (goal >= 0) return gc_->Execute(plan, goal);
  return gc_->maze().Execute(plan);
}

}  // namespace stitchlab::worker
