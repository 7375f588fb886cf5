#include "worker/study/analyze_runner.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/status_macros.h"
#include "proto/dataset_check.h"
#include "render/png.h"
#include "stitchlab/v1/dataset.pb.h"
#include "worker/planner/analysis/heatmap_png.h"
#include "worker/planner/analysis/receptive_field.h"
#include "worker/study/closed_loop.h"
#include "worker/study/parent_checkpoint.h"
#include "worker/study/planner_config.h"

namespace stitchlab::worker {
namespace {

// The appendix's probe sizes relative to its horizon of 128.
constexpr double kProbeHorizon = 128;

planner::ShiftProbeOptions ProbeOptions(const v1::AnalysisConfig& config, int64_t horizon,
                                        int64_t state_dim) {
  const double scale = horizon / kProbeHorizon;
  planner::ShiftProbeOptions options;
  options.horizon = horizon;
  options.state_dim = state_dim;
  options.patch_width = config.patch_width() > 0
                            ? config.patch_width()
                            : std::max<int64_t>(3, std::lround(options.patch_width * scale));
  options.shift = config.shift() > 0 ? config.shift()
                                     : std::max<int64_t>(1, std::lround(options.shift * scale));
  options.patch_variance = config.patch_variance() > 0 ? config.patch_variance()
                                                       : options.patch_variance * scale * scale;
  return options;
}

}  // namespace

absl::StatusOr<JobOutcome> AnalyzeRunner::Run(JobContext& context) {
  const v1::AnalysisConfig& config = context.leased().job().spec().analyze().analysis();
  torch::set_num_threads(context.threads());
  STITCHLAB_ASSIGN_OR_RETURN(TrainedModel trained,
                             FetchParentModel(context, config.checkpoint_step()));
  const int64_t horizon = trained.checkpoint.train.horizon;
  const int64_t state_dim = trained.checkpoint.normalizer.dim();
  JobOutcome outcome;
  auto& values = *outcome.result.mutable_values();
  values["trained_steps"] =
      static_cast<double>(trained.checkpoint.step);  // of the weights analyzed

  STITCHLAB_ASSIGN_OR_RETURN(planner::Diffusion diffusion,
                             planner::Diffusion::Create(trained.checkpoint.diffusion));
  // A conditioned network (Diffusion Policy's history, its goal) is measured with the condition
  // of an episode's first plan, as it was trained, never with the encoder's half of the embedding
  // left empty: the task's start repeated as the history and, on a goal-conditioned task, the
  // first evaluation pair's goal.
  torch::Tensor condition;
  if (trained.model->condition_states() > 0 || trained.model->reads_goal()) {
    STITCHLAB_ASSIGN_OR_RETURN(const std::string bytes, context.FetchInput("dataset"));
    STITCHLAB_ASSIGN_OR_RETURN(const v1::Dataset dataset,
                               ParseDataset(bytes, "analyze: input 'dataset'"));
    STITCHLAB_ASSIGN_OR_RETURN(std::unique_ptr<TaskRuntime> task, TaskRuntime::Create(dataset));
    const auto& pairs = task->evaluation_pairs();
    condition = pairs.empty() ? FirstPlanCondition(*task, trained, 0, -1)
                              : FirstPlanCondition(*task, trained, pairs[0].first, pairs[0].second);
  }
  if (config.shift_equivariance()) {
    planner::ShiftProbeOptions probe = ProbeOptions(config, horizon, state_dim);
    probe.condition = condition;
    // Halfway through the trained noise levels, in the network's own time units.
    probe.network_time = (diffusion.MinNetworkTime() + diffusion.MaxNetworkTime()) / 2;
    STITCHLAB_ASSIGN_OR_RETURN(values["equivariance_error"],
                               planner::ShiftEquivarianceError(*trained.model, probe));
  }
  if (config.receptive_field()) {
    planner::SamplerOptions sampler_options;
    sampler_options.steps = config.steps() > 0 ? config.steps() : 100;
    sampler_options.seed = config.seed();
    STITCHLAB_ASSIGN_OR_RETURN(planner::Sampler sampler,
                               planner::Sampler::Create(diffusion, sampler_options));
    planner::ReceptiveFieldOptions options;
    options.samples = config.samples() > 0 ? config.samples() : 50;
    options.horizon = horizon;
    options.state_dim = state_dim;
    options.of = config.gradient_of() == v1::GRADIENT_TARGET_SAMPLER_STEP
                     ? planner::GradientOf::kStep
                     : planner::GradientOf::kCleanEstimate;
    options.chunks = config.chunks();
    options.condition = condition;
    v1::Progress progress;
    progress.set_message("receptive field");
    context.SetProgress(progress);
    STITCHLAB_ASSIGN_OR_RETURN(planner::ReceptiveFieldMap map,
                               planner::MeasureReceptiveField(*trained.model, sampler, options));
    const torch::Tensor gradient = map.gradient.to(torch::kFloat32).contiguous();
    v1::ReceptiveFieldRecord record;
    record.set_steps(static_cast<int32_t>(gradient.size(0)));
    record.set_horizon(static_cast<int32_t>(gradient.size(1)));
    record.set_centre(static_cast<int32_t>(map.centre));
    record.mutable_gradient()->Add(gradient.data_ptr<float>(),
                                   gradient.data_ptr<float>() + gradient.numel());
    record.mutable_window()->Add(map.window.begin(), map.window.end());
    record.set_locality_integral(map.locality_integral);
    record.set_locality_fraction(map.locality_fraction);
    STITCHLAB_ASSIGN_OR_RETURN(outcome.outputs["receptive_field"],
                               context.PutBlob(record.SerializeAsString()));

    planner::Heatmap heatmap;
    heatmap.title = absl::StrFormat("|d %s[%d] / d x_t[j]|; locality_integral %.2f",
                                    options.of == planner::GradientOf::kStep ? "x_next" : "x0_hat",
                                    map.centre, map.locality_integral);
    heatmap.x_label = "denoising step (from noise)";
    heatmap.y_label = "position in the plan";
    heatmap.columns = record.steps();
    heatmap.rows = record.horizon();
    heatmap.values.assign(record.gradient().begin(), record.gradient().end());  // [step][pos]
    heatmap.window.assign(map.window.begin(), map.window.end());
    std::string png;
    STITCHLAB_RETURN_IF_ERROR(planner::WriteHeatmapPng(heatmap, render::PngTarget::Bytes(&png)));
    STITCHLAB_ASSIGN_OR_RETURN(outcome.outputs["receptive_field_png"], context.PutBlob(png));

    std::vector<v1::MetricPoint> windows;
    for (size_t s = 0; s < map.window.size(); ++s) {
      v1::MetricPoint& p = windows.emplace_back();
      p.set_key("rf_window");
      p.set_step(static_cast<int64_t>(s));
      p.set_value(static_cast<double>(map.window[s]));
    }
    STITCHLAB_RETURN_IF_ERROR(context.ReportMetrics(windows));
    values["locality_integral"] = map.locality_integral;
    values["locality_fraction"] = map.locality_fraction;
    if (!map.window.empty()) {
      values["rf_first_window"] = static_cast<double>(map.window.front());
      values["rf_last_window"] = static_cast<double>(map.window.back());
    }
    if (config.executed_states() > 0) {
      // An executed state of a closed-loop planner is generated from one window: the plan's
      // horizon, behind an observation encoder also the observed states before it.
      const int64_t executed = config.executed_states();
      const int64_t window_states = horizon + trained.spec.model().chi_unet().observation_states();
      double integral = 0;
      for (int64_t w : map.window) integral += static_cast<double>(w) / executed;
      values["executed_states"] = static_cast<double>(executed);
      values["executed_field_states"] = static_cast<double>(window_states);
      values["executed_locality_integral"] = integral;
      values["executed_locality_fraction"] =
          map.window.empty() ? 0 : integral / static_cast<double>(map.window.size());
    }
  }
  return outcome;
}

}  // namespace stitchlab::worker
