#include "worker/collect_runner.h"

#include <chrono>
#include <set>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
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
  STITCHLAB_ASSIGN_OR_RETURN(std::unique_ptr<TaskRuntime> task, TaskRuntime::Create(config.task()));
  v1::Dataset dataset;
  *dataset.mutable_task() = config.task();
  dataset.set_seed(config.seed());
  dataset.set_state_dim(task->state_dim());
  dataset.set_primitive_universe(task->primitive_universe());
  JobOutcome outcome;
  auto& values = *outcome.result.mutable_values();
  const auto started = std::chrono::steady_clock::now();
  const TaskRuntime::Demonstrations demos =
      task->Demonstrate(config.count(), config.seed(), context.threads(), [&](int done) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        v1::Progress progress;
        progress.set_step(done);
        progress.set_total_steps(config.count());
        progress.set_eta_seconds(elapsed / done * (config.count() - done));
        progress.set_message(absl::StrCat(done, " demonstrations recorded"));
        context.SetProgress(progress);
        return !context.ShouldStop();
      });
  if (demos.stopped) return absl::AbortedError("collect: stopped");
  for (size_t i = 0; i < demos.rollouts.size(); ++i) {
    Record(demos.rollouts[i], demos.endpoints[i].first, demos.endpoints[i].second, dataset);
  }
  if (demos.evaluation_pairs) values["evaluation_pairs"] = *demos.evaluation_pairs;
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
