#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "sim/maze_gc.h"
#include "stitchlab/v1/config.pb.h"
#include "stitchlab/v1/dataset.pb.h"

namespace stitchlab::worker {

// The maze options a task config asks for (zero fields take the documented defaults).
sim::MazeOptions MazeOptionsFrom(const v1::MazeConfig& config);

// Rebuilds a dataset's trajectories as simulator values.
sim::Trajectory TrajectoryOf(const v1::TrajectoryRecord& record, int state_dim);

// The simulated task a dataset came from, as a sample job needs it: where plans start, which
// start-goal pairs a goal-conditioned evaluation uses, and the executor of plans. Immutable after
// Create; Execute may run on several threads.
class TaskRuntime {
 public:
  // UNIMPLEMENTED for tasks this build does not simulate; INVALID_ARGUMENT for a dataset whose
  // state dimension does not match its task.
  static absl::StatusOr<std::unique_ptr<TaskRuntime>> Create(const v1::Dataset& dataset);

  int state_dim() const { return 2; }
  int primitive_universe() const { return gc_->maze().primitive_universe(); }
  bool goal_conditioned() const { return goal_conditioned_; }
  const sim::Maze& maze() const { return gc_->maze(); }
  // The state every plain-maze plan starts from: the top-left intersection.
  std::vector<float> StartState() const;
  // Goal-conditioned tasks: the ordered (start, goal) intersections that no training trajectory
  // connects, and an intersection's state.
  const std::vector<std::pair<int, int>>& evaluation_pairs() const { return pairs_; }
  std::vector<float> IntersectionState(int intersection) const;
  // Follows a full-rate plan; `goal` is an intersection for goal-conditioned tasks, or -1 for
  // the task's own goal.
  sim::Rollout Execute(const sim::Trajectory& plan, int goal = -1) const;

 private:
  TaskRuntime() = default;

  std::optional<sim::MazeGoalConditioned> gc_;
  bool goal_conditioned_ = false;
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace stitchlab::worker
