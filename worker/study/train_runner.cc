#include "worker/study/train_runner.h"

#include <chrono>
#include <deque>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/status_macros.h"
#include "proto/dataset_check.h"
#include "proto/spec_validator.h"
#include "worker/planner/train/trainer.h"
#include "worker/study/planner_config.h"
#include "worker/task_runtime.h"

namespace stitchlab::worker {
namespace {

// Averages the loss over blocks of steps and sends the points in batches.
class LossSeries {
 public:
  LossSeries(JobContext& context, int64_t total_steps)
      : context_(context), block_(std::max<int64_t>(1, total_steps / 2000)) {}

  absl::Status Add(const planner::TrainProgress& p) {
    sum_ += p.loss;
    ++count_;
    recent_.push_back(p.loss);
    if (recent_.size() > 100) recent_.pop_front();
    if (p.step % block_ == 0 || p.step == p.total_steps) {
      pending_.push_back(Point("loss", p.step, sum_ / count_));
      pending_.push_back(Point("learning_rate", p.step, p.learning_rate));
      sum_ = 0;
      count_ = 0;
    }
    if (pending_.size() >= 200 || p.step == p.total_steps) return Flush();
    return absl::OkStatus();
  }
  absl::Status Flush() {
    if (pending_.empty()) return absl::OkStatus();
    absl::Status status = context_.ReportMetrics(pending_);
    pending_.clear();
    return status;
  }
  double RecentMean() const {
    return recent_.empty() ? 0
                           : std::accumulate(recent_.begin(), recent_.end(), 0.0) / recent_.size();
  }

 private:
  static v1::MetricPoint Point(const char* key, int64_t step, double value) {
    v1::MetricPoint point;
    point.set_key(key);
    point.set_step(step);
    point.set_value(value);
    return point;
  }

  JobContext& context_;
  const int64_t block_;
  double sum_ = 0;
  int64_t count_ = 0;
  std::deque<double> recent_;
  std::vector<v1::MetricPoint> pending_;
};

// Whether a goal-conditioned task's plans reach their goal by inpainting, so training pins each
// window's last states: not for a network that reads its goal, nor for a chunk network, whose
// last chunk reads the goal as its neighbour (CompDiffuser).
bool PinsGoal(const v1::ModelConfig& model, v1::TaskKind task) {
  return IsGoalConditioned(task) && !model.chi_unet().goal_condition() &&
         model.neighbour_overlap() == 0;
}

}  // namespace

absl::StatusOr<JobOutcome> TrainRunner::Run(JobContext& context) {
  const auto started = std::chrono::steady_clock::now();
  const v1::TrainSpec& spec = context.leased().job().spec().train();
  STITCHLAB_ASSIGN_OR_RETURN(const std::string dataset_bytes, context.FetchInput("dataset"));
  STITCHLAB_ASSIGN_OR_RETURN(const v1::Dataset dataset,
                             ParseDataset(dataset_bytes, "train: input 'dataset'"));
  if (dataset.trajectories_size() == 0) {
    return absl::FailedPreconditionError("train: the dataset has no trajectories");
  }
  if (spec.model().chi_unet().goal_condition() && !IsGoalConditioned(dataset.task().kind())) {
    return absl::InvalidArgumentError(
        "train: model.chi_unet.goal_condition: the dataset's task has no goal per plan (it "
        "needs maze_gc or didactic)");
  }
  torch::set_num_threads(spec.train().threads() > 0 ? spec.train().threads() : context.threads());
  const std::vector<torch::Tensor> trajectories = TrajectoryTensors(dataset);

  const planner::ModelOptions model_options = ModelOptionsFrom(spec.model(), spec.diffusion());
  std::unique_ptr<planner::Trainer> trainer;
  const std::string& resume = context.leased().resume_checkpoint();
  if (!resume.empty()) {
    STITCHLAB_ASSIGN_OR_RETURN(const std::string bytes, context.FetchBlob(resume));
    auto factory = [](const planner::Checkpoint& checkpoint)
        -> absl::StatusOr<std::shared_ptr<planner::DenoiserImpl>> {
      v1::TrainSpec saved;
      if (!saved.ParseFromString(checkpoint.model_config)) {
        return absl::DataLossError("checkpoint: model_config is not a stitchlab.v1.TrainSpec");
      }
      return planner::MakeDenoiser(ModelOptionsFrom(saved.model(), saved.diffusion()),
                                   checkpoint.normalizer.dim(), checkpoint.train.horizon);
    };
    STITCHLAB_ASSIGN_OR_RETURN(trainer, planner::Trainer::Resume(bytes, factory, trajectories));
  } else {
    const planner::TrainOptions options =
        TrainOptionsFrom(spec.train(), PinsGoal(spec.model(), dataset.task().kind()));
    STITCHLAB_ASSIGN_OR_RETURN(std::shared_ptr<planner::DenoiserImpl> model,
                               planner::MakeSeededDenoiser(model_options, dataset.state_dim(),
                                                           options.horizon, options.seed));
    STITCHLAB_ASSIGN_OR_RETURN(
        trainer, planner::Trainer::Create(model, spec.SerializeAsString(), trajectories,
                                          DiffusionOptionsFrom(spec.diffusion()), options));
  }

  // Not stored in checkpoints: BF16 as the job asks; on the fast path the fused update, and
  // data-parallel steps where they pay.
  trainer->SetCompute(spec.train().bf16(),
                      planner::DataParallelPays(model_options, dataset.state_dim()),
                      model_options.kernels == planner::Kernels::kFast);
  const int64_t every =
      spec.train().checkpoint_every() > 0 ? spec.train().checkpoint_every() : 1000;
  const int64_t first_step = trainer->step();
  LossSeries series(context, trainer->options().steps);
  absl::Status trained = trainer->Train([&](const planner::TrainProgress& p) -> absl::Status {
    v1::Progress progress;
    progress.set_step(p.step);
    progress.set_total_steps(p.total_steps);
    progress.set_loss(p.loss);
    if (p.steps_per_second > 0) {
      progress.set_eta_seconds((p.total_steps - p.step) / p.steps_per_second);
    }
    progress.set_message(absl::StrFormat("%.2f steps/s", p.steps_per_second));
    context.SetProgress(progress);
    STITCHLAB_RETURN_IF_ERROR(series.Add(p));
    const bool stop = context.ShouldStop();
    // Snapshots are checkpoints the coordinator keeps and publishes as outputs on success.
    const bool periodic = p.step % every == 0 || IsSnapshotStep(spec.train(), p.step);
    if ((periodic && p.step < p.total_steps) || stop) {
      STITCHLAB_RETURN_IF_ERROR(series.Flush());
      STITCHLAB_ASSIGN_OR_RETURN(const std::string bytes, trainer->SaveCheckpoint());
      STITCHLAB_RETURN_IF_ERROR(context.SaveCheckpoint(p.step, bytes));
    }
    if (stop) return absl::AbortedError(absl::StrCat("train: stopped at step ", p.step));
    return absl::OkStatus();
  });
  STITCHLAB_RETURN_IF_ERROR(trained);
  STITCHLAB_RETURN_IF_ERROR(series.Flush());

  JobOutcome outcome;
  STITCHLAB_ASSIGN_OR_RETURN(const std::string final_bytes, trainer->SaveCheckpoint());
  STITCHLAB_ASSIGN_OR_RETURN(outcome.outputs["checkpoint"], context.PutBlob(final_bytes));
  if (spec.train().snapshot_every() > 0) {
    outcome.outputs[SnapshotOutput(trainer->step())] = outcome.outputs["checkpoint"];
  }
  outcome.outputs["dataset"] = context.leased().inputs().at("dataset");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  auto& values = *outcome.result.mutable_values();
  values["final_loss"] = series.RecentMean();
  values["steps"] = static_cast<double>(trainer->step());
  values["parameters"] = static_cast<double>(planner::CountParameters(*trainer->model()));
  values["receptive_field"] = static_cast<double>(trainer->model()->receptive_field());
  values["wall_seconds"] = wall;
  values["steps_per_second"] = wall > 0 ? (trainer->step() - first_step) / wall : 0;
  // A retry that resumed from a checkpoint: where it started, and how many steps it ran.
  values["resumed_from"] = static_cast<double>(first_step);
  values["steps_run"] = static_cast<double>(trainer->step() - first_step);
  return outcome;
}

}  // namespace stitchlab::worker
