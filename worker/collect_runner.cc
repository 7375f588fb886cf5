#include "worker/collect_runner.h"

#include <set>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/names.h"
#include "sim/maze_gc.h"
#include "stitchlab/v1/dataset.pb.h"
#include "worker/task_runtime.h"

namespace stitchlab::worker {
namespace {

void Record(const sim::Rollout& rollout, int start, int goal, v1::Dataset& dataset) {
  v1::TrajectoryRecord* record = dataset.add_trajectories();
  record->set_length(rollout.executed.length());
  record->mutable_states()->Add(rollout.executed.states.begin(), rollout.executed.states.end());
  record->mutable_primitives()->Add(rollout.primitives.begin(), rollout.primitives.end());
  record->set_succeeded(rollout.succeeded);
  record->set_start(start);
  record->set_goal(goal);
}

}  // namespace

absl::StatusOr<JobOutcome> CollectRunner::Run(JobContext& context) {
  const v1::CollectConfig& config = context.leased().job().spec().collect().collect();
  const v1::TaskKind kind = config.task().kind();
  if (kind != v1::TASK_KIND_MAZE && kind != v1::TASK_KIND_MAZE_GC) {
    return absl::UnimplementedError(absl::StrCat(
        "collect: task.kind ", ShortEnumName(v1::TaskKind_descriptor()->FindValueByNumber(kind)),
        " is not simulated by this worker yet (maze, maze_gc are)"));
  }
  STITCHLAB_ASSIGN_OR_RETURN(
      sim::MazeGoalConditioned gc,
      sim::MazeGoalConditioned::Create(MazeOptionsFrom(config.task().maze())));
  const sim::Maze& maze = gc.maze();
  v1::Dataset dataset;
  *dataset.mutable_task() = config.task();
  dataset.set_seed(config.seed());
  dataset.set_state_dim(maze.state_dim());
  dataset.set_primitive_universe(maze.primitive_universe());
  JobOutcome outcome;
  auto& values = *outcome.result.mutable_values();
  if (kind == v1::TASK_KIND_MAZE) {
    for (const sim::Rollout& demo : maze.Demonstrate(config.count(), config.seed())) {
      Record(demo, 0, maze.primitive_universe() - 1, dataset);
    }
  } else {
    std::vector<sim::Trajectory> walks;
    for (const sim::GoalWalk& walk : gc.Dataset(config.seed(), config.count())) {
      Record(walk.rollout, walk.start, walk.goal, dataset);
      walks.push_back(walk.rollout.executed);
    }
    values["evaluation_pairs"] = static_cast<double>(gc.EvaluationPairs(walks).size());
  }
  std::set<std::vector<int32_t>> paths;
  int succeeded = 0;
  for (const v1::TrajectoryRecord& t : dataset.trajectories()) {
    paths.emplace(t.primitives().begin(), t.primitives().end());
    succeeded += t.succeeded();
  }
  const int n = dataset.trajectories_size();
  values["trajectories"] = n;
  values["success_rate"] = n > 0 ? static_cast<double>(succeeded) / n : 0;
  values["distinct_paths"] = static_cast<double>(paths.size());
  v1::Progress progress;
  progress.set_step(n);
  progress.set_total_steps(n);
  context.SetProgress(progress);
  STITCHLAB_ASSIGN_OR_RETURN(outcome.outputs["dataset"],
                             context.PutBlob(dataset.SerializeAsString()));
  return outcome;
}

}  // namespace stitchlab::worker
