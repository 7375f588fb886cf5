#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/manipulation_task.h"
#include "sim/maze_gc.h"
#include "sim/rollout_figure.h"
#include "stitchlab/v1/config.pb.h"
#include "stitchlab/v1/dataset.pb.h"

namespace stitchlab::worker {

// The maze options a task config asks for (zero fields take the documented defaults).
sim::MazeOptions MazeOptionsFrom(const v1::MazeConfig& config);

// The manipulation task a config names (zero fields take the documented defaults);
// INVALID_ARGUMENT naming the field for values out of range, UNIMPLEMENTED for a kind that is
// not a manipulation task.
absl::StatusOr<std::unique_ptr<sim::ManipulationTask>> MakeManipulationTask(
    const v1::TaskConfig& config);

// Whether a task's evaluation inpaints a start and a goal (Maze-GC, Didactic).
inline bool IsGoalConditioned(v1::TaskKind kind) {
  return kind == v1::TASK_KIND_MAZE_GC || kind == v1::TASK_KIND_DIDACTIC;
}

// Rebuilds a dataset's trajectories as simulator values.
sim::Trajectory TrajectoryOf(const v1::TrajectoryRecord& record, int state_dim);

using sim::RolloutFigure;

// The simulated task a dataset came from, as collect and sample jobs need it: its state, where
// plans start, which start-goal pairs a goal-conditioned evaluation uses, and the executor of
// plans. Immutable after Create; Execute may run on several threads.
//
// Endpoints are the states a goal-conditioned evaluation inpaints, by id: a maze intersection
// id; for Didactic 0 above area A, 1 above area B. Endpoint 0 is always where plans of a task
// without goals start (the maze's top-left corner, the gripper's home).
class TaskRuntime {
 public:
  // For a config alone (collect jobs): no evaluation pairs.
  static absl::StatusOr<std::unique_ptr<TaskRuntime>> Create(const v1::TaskConfig& config);
  // For a dataset (sample jobs): INVALID_ARGUMENT if its state dimension does not match its task.
  static absl::StatusOr<std::unique_ptr<TaskRuntime>> Create(const v1::Dataset& dataset);

  int state_dim() const;
  int primitive_universe() const;
  bool goal_conditioned() const { return goal_conditioned_; }
  // The ordered (start, goal) endpoints of a goal-conditioned evaluation: for Maze-GC the
  // border pairs no training walk connects; for Didactic the one pair (A, B).
  const std::vector<std::pair<int, int>>& evaluation_pairs() const { return pairs_; }
  std::vector<float> EndpointState(int endpoint) const;
  // The state a plan toward `goal` (an endpoint, or -1 for the task's own goal) should end in:
  // the maze's goal corner or the pair's goal intersection, Didactic's area B; empty for the
  // manipulation tasks, whose goals are arrangements rather than states.
  std::vector<float> GoalState(int goal) const;
  // Follows a full-rate plan; `goal` is an endpoint for goal-conditioned tasks, or -1 for the
  // task's own goal.
  sim::Rollout Execute(const sim::Trajectory& plan, int goal = -1) const;
  // The same controller piece by piece (sim/episode.h) from `start` [state_dim], for planners
  // that replan from the simulated state.
  std::unique_ptr<sim::Episode> Begin(const std::vector<float>& start, int goal = -1) const;
  // The task's scripted demonstrations for a collect job, with each one's start and goal
  // endpoints (-1 where the task has none) and, for Maze-GC, the evaluation pairs they leave.
  // Manipulation demonstrations run `threads` at a time; `progress(done)` is called after each
  // (from those threads, one call at a time), and once at the end for the maze tasks. When it
  // returns false the recording stops early and `stopped` is set.
  struct Demonstrations {
    std::vector<sim::Rollout> rollouts;
    std::vector<std::pair<int, int>> endpoints;
    std::optional<int> evaluation_pairs;
    bool stopped = false;
  };
  Demonstrations Demonstrate(int count, uint64_t seed, int threads = 1,
                             const std::function<bool(int)>& progress = {}) const;
  // The figure as PNG bytes: the maze from above, or a manipulation scene from above and the
  // side.
  absl::StatusOr<std::string> RenderPng(const RolloutFigure& figure) const;

 private:
  TaskRuntime() = default;

  v1::TaskKind kind_ = v1::TASK_KIND_UNSPECIFIED;
  std::optional<sim::MazeGoalConditioned> gc_;           // Maze and Maze-GC.
  std::unique_ptr<sim::ManipulationTask> manipulation_;  // the others.
  bool goal_conditioned_ = false;
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace stitchlab::worker
