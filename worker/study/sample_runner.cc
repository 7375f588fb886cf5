#include "worker/study/sample_runner.h"

#include <chrono>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/status_macros.h"
#include "metrics/metrics.h"
#include "proto/dataset_check.h"
#include "worker/planner/diffusion/chunked.h"
#include "worker/planner/train/windows.h"
#include "worker/study/chunk_overlaps.h"
#include "worker/study/closed_loop.h"
#include "worker/study/parent_checkpoint.h"
#include "worker/study/planner_config.h"
#include "worker/task_runtime.h"

namespace stitchlab::worker {
namespace {

constexpr int64_t kDrawn = 30;  // rollouts drawn in the "rollouts_png" figure.

struct PlanTarget {
  int start = 0;  // endpoint ids (TaskRuntime); goal -1: the task's own goal.
  int goal = -1;
};

// Known entries of a batch: the first fixed_first states at the start, the last fixed_last at
// the goal, and a conditioned network's condition (its history the start repeated, as closed-loop
// execution's first plan reads it, then the goal where it reads one); in the model's normalised
// space.
planner::Inpainting MakeInpainting(const TaskRuntime& task, const TrainedModel& trained,
                                   const std::vector<PlanTarget>& targets) {
  const planner::TrainOptions& train = trained.checkpoint.train;
  const int64_t batch = static_cast<int64_t>(targets.size());
  const int64_t horizon = train.horizon;
  const int64_t dim = task.state_dim();
  planner::Inpainting inpainting;
  if (trained.model->condition_states() > 0 || trained.model->reads_goal()) {
    std::vector<torch::Tensor> conditions;
    for (const PlanTarget& target : targets) {
      conditions.push_back(FirstPlanCondition(task, trained, target.start, target.goal));
    }
    inpainting.observations = torch::cat(conditions, 0);
  }
  if (train.fixed_first_states + train.fixed_last_states == 0) return inpainting;
  inpainting.mask = torch::zeros({batch, horizon, dim}, torch::kBool);
  torch::Tensor prior = torch::zeros({batch, horizon, dim});
  for (int64_t b = 0; b < batch; ++b) {
    const std::vector<float> start = task.EndpointState(targets[b].start);
    const torch::Tensor s = torch::tensor(start);
    if (train.fixed_first_states > 0) {
      prior[b]
          .slice(0, 0, train.fixed_first_states)
          .copy_(s.expand({train.fixed_first_states, dim}));
      inpainting.mask[b].slice(0, 0, train.fixed_first_states).fill_(true);
    }
    if (train.fixed_last_states > 0 && targets[b].goal >= 0) {
      const torch::Tensor g = torch::tensor(task.EndpointState(targets[b].goal));
      prior[b]
          .slice(0, horizon - train.fixed_last_states)
          .copy_(g.expand({train.fixed_last_states, dim}));
      inpainting.mask[b].slice(0, horizon - train.fixed_last_states).fill_(true);
    }
  }
  inpainting.prior = trained.checkpoint.normalizer.Normalize(prior);
  return inpainting;
}

// CompDiffuser's plans for a batch (planner/diffusion/chunked.h), stitched: [batch, chunks ·
// horizon − (chunks − 1) · N, D], normalised; the start and, where the task has one, the goal
// condition the outer chunks, inpainted or not as config.chunk_endpoints says; the chunks step
// in config.chunk_schedule's order.
absl::StatusOr<torch::Tensor> SampleChunkedPlans(const TaskRuntime& task,
                                                 const TrainedModel& trained,
                                                 const planner::Sampler& sampler,
                                                 const v1::SampleConfig& config,
                                                 const std::vector<PlanTarget>& targets,
                                                 torch::Generator& generator) {
  const int64_t batch = static_cast<int64_t>(targets.size()), dim = task.state_dim();
  const planner::Normalizer& normalizer = trained.checkpoint.normalizer;
  planner::ChunkedPlan plan;
  plan.chunks = config.chunks();
  plan.inpaint_endpoints = config.chunk_endpoints() != v1::CHUNK_ENDPOINTS_CONDITION;
  plan.schedule = config.chunk_schedule() == v1::CHUNK_SCHEDULE_INTERLEAVED
                      ? planner::ChunkSchedule::kInterleaved
                      : planner::ChunkSchedule::kParallel;
  torch::Tensor start = torch::empty({batch, dim}), goal = torch::empty({batch, dim});
  bool goals = true;
  for (int64_t k = 0; k < batch; ++k) {
    start[k].copy_(torch::tensor(task.EndpointState(targets[k].start)));
    const std::vector<float> g = task.GoalState(targets[k].goal);
    if (g.empty()) {
      goals = false;
    } else {
      goal[k].copy_(torch::tensor(g));
    }
  }
  plan.start = normalizer.Normalize(start);
  if (goals) plan.goal = normalizer.Normalize(goal);
  STITCHLAB_ASSIGN_OR_RETURN(
      const torch::Tensor parts,
      planner::SampleChunks(sampler, *trained.model, batch, trained.checkpoint.train.horizon, dim,
                            plan, generator));
  torch::Tensor stitched = planner::BlendChunks(parts, trained.model->neighbour_overlap());
  // A plan is executed from its first state: it must be where the agent stands.
  if (!plan.inpaint_endpoints) stitched.select(1, 0).copy_(plan.start);
  return stitched;
}

void AddRecord(const sim::Trajectory& t, v1::TrajectoryRecord* record) {
  record->set_length(t.length());
  record->mutable_states()->Add(t.states.begin(), t.states.end());
}

}  // namespace

absl::StatusOr<JobOutcome> SampleRunner::Run(JobContext& context) {
  const auto started = std::chrono::steady_clock::now();
  const v1::SampleConfig& config = context.leased().job().spec().sample().sample();
  STITCHLAB_ASSIGN_OR_RETURN(const std::string dataset_bytes, context.FetchInput("dataset"));
  STITCHLAB_ASSIGN_OR_RETURN(const v1::Dataset dataset,
                             ParseDataset(dataset_bytes, "sample: input 'dataset'"));
  torch::set_num_threads(context.threads());
  STITCHLAB_ASSIGN_OR_RETURN(TrainedModel trained,
                             FetchParentModel(context, config.checkpoint_step()));
  STITCHLAB_ASSIGN_OR_RETURN(std::unique_ptr<TaskRuntime> task, TaskRuntime::Create(dataset));
  if (config.goal_conditioned() != task->goal_conditioned()) {
    return absl::InvalidArgumentError(
        absl::StrCat("sample.goal_conditioned: ", config.goal_conditioned() ? "true" : "false",
                     " does not match the dataset's task (goal-conditioned: ",
                     task->goal_conditioned() ? "yes" : "no", ")"));
  }
  if (task->goal_conditioned() && task->evaluation_pairs().empty()) {
    return absl::FailedPreconditionError(
        "sample: the training walks connect every border pair; nothing is left to evaluate");
  }
  STITCHLAB_ASSIGN_OR_RETURN(planner::Diffusion diffusion,
                             planner::Diffusion::Create(trained.checkpoint.diffusion));
  STITCHLAB_ASSIGN_OR_RETURN(planner::Sampler sampler,
                             planner::Sampler::Create(diffusion, SamplerOptionsFrom(config)));
  std::vector<std::vector<int32_t>> training;
  for (const v1::TrajectoryRecord& t : dataset.trajectories()) {
    training.emplace_back(t.primitives().begin(), t.primitives().end());
  }
  const metrics::NoveltyRule rule = config.novelty_rule() == v1::NOVELTY_RULE_EQUALITY
                                        ? metrics::NoveltyRule::kEquality
                                        : metrics::NoveltyRule::kSubset;
  STITCHLAB_ASSIGN_OR_RETURN(
      metrics::NoveltyScorer scorer,
      metrics::NoveltyScorer::Create(training, task->primitive_universe(), rule));

  const int64_t count =
      config.rollouts_per_pair() > 0
          ? config.rollouts_per_pair() * static_cast<int64_t>(task->evaluation_pairs().size())
          : config.count();
  const int64_t batch_size = config.batch_size() > 0 ? config.batch_size() : 50;
  const int64_t horizon = trained.checkpoint.train.horizon;
  const int64_t skip = trained.checkpoint.train.skip;
  const int threads = std::max(1, context.threads());
  torch::Generator generator = planner::MakeGenerator(config.seed());
  v1::SampleSet samples;
  *samples.mutable_task() = dataset.task();
  samples.set_state_dim(task->state_dim());
  samples.set_skip(static_cast<int32_t>(skip));
  std::vector<sim::Rollout> rollouts(count);
  // Chunked plans' overlaps; none (chunks 0) for whole plans.
  const ChunkOverlaps overlaps{config.chunks(), horizon, trained.model->neighbour_overlap(), skip};
  std::vector<PlanTarget> all_targets(count);
  for (int64_t i = 0; i < count; ++i) {
    if (task->goal_conditioned()) {
      const auto& pair = task->evaluation_pairs()[i % task->evaluation_pairs().size()];
      all_targets[i] = {pair.first, pair.second};
    }
  }
  for (int64_t done = 0; done < count;) {
    if (context.ShouldStop()) return absl::AbortedError("sample: stopped");
    const int64_t b = std::min(batch_size, count - done);
    std::vector<PlanTarget> targets(all_targets.begin() + done, all_targets.begin() + done + b);
    if (config.execution_horizon() > 0) {
      std::vector<std::vector<float>> starts;
      std::vector<int> goals;
      for (const PlanTarget& target : targets) {
        starts.push_back(task->EndpointState(target.start));
        goals.push_back(target.goal);
      }
      STITCHLAB_ASSIGN_OR_RETURN(
          ClosedLoopRollouts closed,
          RunClosedLoop(*task, trained, sampler, config.execution_horizon(), starts, goals,
                        generator, threads, [&] { return context.ShouldStop(); }));
      for (int64_t k = 0; k < b; ++k) {
        rollouts[done + k] = std::move(closed.rollouts[k]);
        v1::TrajectoryRecord* record = samples.add_plans();
        AddRecord(closed.plans[k], record);
        record->set_start(targets[k].start);
        record->set_goal(targets[k].goal);
      }
    } else {
      torch::Tensor plans;
      if (config.chunks() > 0) {
        STITCHLAB_ASSIGN_OR_RETURN(
            plans, SampleChunkedPlans(*task, trained, sampler, config, targets, generator));
      } else {
        const planner::Inpainting inpainting = MakeInpainting(*task, trained, targets);
        STITCHLAB_ASSIGN_OR_RETURN(
            plans, sampler.Sample(*trained.model, b, horizon, task->state_dim(), inpainting, {},
                                  generator));
        const int64_t history = trained.model->condition_states();
        if (history > 0) {
          // Behind an encoder the window holds future states only; the plan runs from the
          // present, the history's last state, as closed-loop plans do.
          plans = torch::cat({inpainting.observations.slice(1, history - 1, history), plans}, 1);
        }
      }
      const torch::Tensor raw = trained.checkpoint.normalizer.Unnormalize(plans).contiguous();
      const torch::Tensor full = planner::Upsample(raw, skip).contiguous();
      std::vector<sim::Trajectory> batch_plans(b);
      for (int64_t k = 0; k < b; ++k) {
        batch_plans[k].state_dim = task->state_dim();
        const float* data = full[k].data_ptr<float>();
        batch_plans[k].states.assign(data, data + full[k].numel());
        sim::Trajectory short_plan;
        short_plan.state_dim = task->state_dim();
        const float* low = raw[k].data_ptr<float>();
        short_plan.states.assign(low, low + raw[k].numel());
        v1::TrajectoryRecord* record = samples.add_plans();
        AddRecord(short_plan, record);
        record->set_start(targets[k].start);
        record->set_goal(targets[k].goal);
      }
      const std::vector<int32_t> overlap_steps = overlaps.CentreSteps();
      std::vector<std::thread> pool;
      for (int w = 0; w < threads; ++w) {
        pool.emplace_back([&, w] {
          for (int64_t k = w; k < b; k += threads) {
            rollouts[done + k] = task->Execute(batch_plans[k], targets[k].goal);
            rollouts[done + k].marked_steps = overlap_steps;
          }
        });
      }
      for (std::thread& t : pool) t.join();
    }
    done += b;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    v1::Progress progress;
    progress.set_step(done);
    progress.set_total_steps(count);
    progress.set_eta_seconds(elapsed / done * (count - done));
    progress.set_message(absl::StrFormat("%d plans executed", done));
    context.SetProgress(progress);
  }

  std::vector<std::vector<int32_t>> outcomes;
  std::vector<bool> succeeded;
  for (int64_t i = 0; i < count; ++i) {
    const sim::Rollout& rollout = rollouts[i];
    outcomes.push_back(rollout.primitives);
    succeeded.push_back(rollout.succeeded);
    v1::TrajectoryRecord* record = samples.add_rollouts();
    AddRecord(rollout.executed, record);
    record->mutable_primitives()->Add(rollout.primitives.begin(), rollout.primitives.end());
    record->set_succeeded(rollout.succeeded);
    auto* marks =
        config.chunks() > 0 ? record->mutable_overlap_steps() : record->mutable_replan_steps();
    marks->Add(rollout.marked_steps.begin(), rollout.marked_steps.end());
    record->set_start(all_targets[i].start);
    record->set_goal(all_targets[i].goal);
    STITCHLAB_ASSIGN_OR_RETURN(const metrics::OutcomeScore score,
                               scorer.Score(rollout.primitives, rollout.succeeded));
    samples.add_novel(score.novel);
    samples.add_complete(score.complete);
  }
  STITCHLAB_ASSIGN_OR_RETURN(
      metrics::NoveltySummary summary,
      scorer.Summarize(outcomes, succeeded, metrics::LogSpacedCounts(count)));
  std::vector<v1::MetricPoint> curve;
  for (const metrics::CurvePoint& point : summary.curve) {
    v1::MetricPoint& p = curve.emplace_back();
    p.set_key("memorization");
    p.set_step(point.samples);
    p.set_value(static_cast<double>(point.unique_novel_and_complete));
  }
  STITCHLAB_RETURN_IF_ERROR(context.ReportMetrics(curve));

  RolloutFigure figure;
  figure.title =
      absl::StrFormat("%d of %d executed plans", std::min<int64_t>(count, kDrawn), count);
  figure.legend = {"novel and complete", "memorized or incomplete", "failed"};
  figure.colours = {{0.17, 0.63, 0.17}, {0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}};
  for (int64_t i = 0; i < count && i < kDrawn; ++i) {
    figure.rollouts.push_back(rollouts[i]);
    figure.groups.push_back(!rollouts[i].succeeded                    ? 2
                            : samples.novel(i) && samples.complete(i) ? 0
                                                                      : 1);
  }
  JobOutcome outcome;
  STITCHLAB_ASSIGN_OR_RETURN(const std::string png, task->RenderPng(figure));
  STITCHLAB_ASSIGN_OR_RETURN(outcome.outputs["rollouts_png"], context.PutBlob(png));
  STITCHLAB_ASSIGN_OR_RETURN(outcome.outputs["samples"],
                             context.PutBlob(samples.SerializeAsString()));
  auto& values = *outcome.result.mutable_values();
  values["samples"] = static_cast<double>(count);
  values["trained_steps"] = static_cast<double>(trained.checkpoint.step);  // of the weights sampled
  values["success_rate"] = summary.success_rate;
  values["completion_rate"] = summary.completion_rate;
  values["novelty_rate"] = summary.novelty_rate;
  values["novel_and_complete_rate"] = summary.novel_and_complete_rate;
  values["unique_novel_and_complete"] = static_cast<double>(summary.unique_novel_and_complete);
  values["unique_outcomes"] = static_cast<double>(summary.unique_outcomes);
  values["unique_successful_outcomes"] = static_cast<double>(summary.unique_successful_outcomes);
  values["unique_successful_novel_by_equality"] =
      static_cast<double>(summary.unique_successful_novel_by_equality);
  if (task->goal_conditioned()) {
    const size_t pairs = task->evaluation_pairs().size();
    values["evaluation_pairs"] = static_cast<double>(pairs);
    // The paper's count (Table gc_results); plans cycle through the pairs, so each gets
    // count / pairs rollouts or one more.
    std::vector<int64_t> pair_of(count);
    for (int64_t i = 0; i < count; ++i) pair_of[i] = i % static_cast<int64_t>(pairs);
    STITCHLAB_ASSIGN_OR_RETURN(values["unique_successful_paths_per_pair"],
                               metrics::MeanDistinctSuccessfulPerGroup(
                                   outcomes, succeeded, pair_of, static_cast<int64_t>(pairs)));
    values["rollouts_per_pair"] = static_cast<double>(count / static_cast<int64_t>(pairs));
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  values["plans_per_second"] = wall > 0 ? count / wall : 0;
  if (config.execution_horizon() > 0) {
    int64_t replans = 0;
    for (const sim::Rollout& rollout : rollouts) replans += rollout.marked_steps.size();
    values["execution_horizon"] = config.execution_horizon();
    values["plans_per_rollout"] = static_cast<double>(replans) / count;
  }
  if (config.chunks() > 0) {
    values["chunks"] = config.chunks();
    values["neighbour_overlap"] = static_cast<double>(trained.model->neighbour_overlap());
    if (dataset.task().kind() == v1::TASK_KIND_MAZE) {  // the only task with a kill rule
      const OverlapKills kills = CountOverlapKills(rollouts, overlaps);
      values["killed_rate"] = kills.killed_rate;
      values["killed_in_overlap_rate"] = kills.killed_in_overlap_rate;
      values["overlap_share"] = kills.overlap_share;
      values["killed_in_first_chunk_rate"] = kills.killed_in_first_chunk_rate;
      values["first_chunk_share"] = kills.first_chunk_share;
    }
  }
  return outcome;
}

}  // namespace stitchlab::worker
