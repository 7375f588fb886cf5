// CompDiffuser's chunked plans (model.neighbour_overlap, sample.chunks) through `stitchlab-worker
// run`'s local path, on real Bullet mazes and real LibTorch models: the stitched plan's length
// and ends, where the figure marks the overlaps, that what is scored is the executed stitched
// plan, and the refusals of what cannot run.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sim/maze.h"
#include "stitchlab/v1/dataset.pb.h"
#include "sweep/sweep_file.h"
#include "testing/local_run_output.h"
#include "testing/temp_dir.h"
#include "worker/local_run.h"
#include "worker/planner/train/windows.h"
#include "worker/study/default_registry.h"
#include "worker/study/planner_config.h"
#include "worker/task_runtime.h"

namespace stitchlab::worker {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::ResultValue;

// A tiny study of `task` whose model, train and sample settings are given as YAML.
absl::StatusOr<v1::SweepSpec> Study(const testing::TempDir& dir, const std::string& model,
                                    const std::string& train, const std::string& sample,
                                    const std::string& task = "maze") {
  const std::string path = dir.File("sweep.yaml");
  std::ofstream(path) << "name: chunked\nstages:\n"
                      << "  collect: {kind: collect, count: 3, seed: 0, task: {kind: " << task
                      << "}}\n"
                      << "  train: {kind: train, after: collect, model: " << model
                      << ", train: {steps: 3, batch_size: 8, " << train << "}}\n"
                      << "  sample: {kind: sample, after: train, count: 3, steps: 3, seed: 2"
                      << (sample.empty() ? "" : ", ") << sample << "}\n";
  return ParseSweepFile(path);
}

// Runs the trial of `spec` as `stitchlab-worker run` does, on one thread, into `out`.
absl::Status RunLocally(const v1::SweepSpec& spec, const std::string& out) {
  std::unique_ptr<RunnerRegistry> registry = DefaultRegistry();
  LocalRunOptions options;
  options.out_dir = out;
  options.threads = 1;
  return RunTrialLocally(spec, *registry, options);
}

constexpr char kChunkUNet[] =
    "{architecture: unet, time_embedding_dim: 16, unet: {model_dim: 8}, neighbour_overlap: 4}";

constexpr char kChunkTraining[] = "horizon: 16, free_start: true, endpoint_conditions: 0.25";

// Runs the 4-chunk study of kChunkUNet with `sample` settings into `out`; its sample set.
v1::SampleSet RunChunkedStudy(const testing::TempDir& dir, const std::string& sample,
                              const std::string& out, const std::string& train = kChunkTraining) {
  absl::StatusOr<v1::SweepSpec> spec = Study(dir, kChunkUNet, train, sample);
  EXPECT_TRUE(spec.ok()) << spec.status();
  v1::SampleSet samples;
  if (!spec.ok()) return samples;
  EXPECT_TRUE(RunLocally(*spec, out).ok());
  EXPECT_TRUE(samples.ParseFromString(testing::ReadFile(out + "/sample/samples.pb")));
  return samples;
}

// A stitched plan of the 4-chunk study: 52 states (408 control steps at skip 8) from the
// maze's start; with `at_goal`, its last state is the maze's goal.
void ExpectStitchedFromTheStart(const v1::TrajectoryRecord& plan, const sim::Maze& maze,
                                bool at_goal) {
  ASSERT_EQ(plan.length(), 4 * 16 - 3 * 4);
  EXPECT_NEAR(plan.states(0), maze.IntersectionX(0), 1e-5);
  EXPECT_NEAR(plan.states(1), maze.IntersectionY(0), 1e-5);
  if (!at_goal) return;
  EXPECT_NEAR(plan.states(2 * 51), maze.Goal().first, 1e-5);
  EXPECT_NEAR(plan.states(2 * 51 + 1), maze.Goal().second, 1e-5);
}

// On Maze-GC the outer chunks read the evaluation pair's start and goal as their missing
// neighbours (and inpaint them), and no training window's end is pinned to a goal.
TEST(ChunkedPlanTest, AGoalConditionedTasksChunksRunFromThePairsStartToItsGoal) {
  testing::TempDir dir;
  const std::string out = dir.File("out");
  absl::StatusOr<v1::SweepSpec> spec =
      Study(dir, kChunkUNet, kChunkTraining, "chunks: 4, goal_conditioned: true", "maze_gc");
  ASSERT_TRUE(spec.ok()) << spec.status();
  ASSERT_TRUE(RunLocally(*spec, out).ok());
  v1::SampleSet samples;
  ASSERT_TRUE(samples.ParseFromString(testing::ReadFile(out + "/sample/samples.pb")));
  v1::Dataset dataset;
  ASSERT_TRUE(dataset.ParseFromString(testing::ReadFile(out + "/collect/dataset.pb")));
  absl::StatusOr<std::unique_ptr<TaskRuntime>> task = TaskRuntime::Create(dataset);
  ASSERT_TRUE(task.ok()) << task.status();
  ASSERT_EQ(samples.plans_size(), 3);
  for (int i = 0; i < 3; ++i) {
    const v1::TrajectoryRecord& plan = samples.plans(i);
    const auto& [start, goal] = (*task)->evaluation_pairs()[i];
    ASSERT_EQ(plan.length(), 52);
    EXPECT_EQ(samples.rollouts(i).goal(), goal);
    const std::vector<float> from = (*task)->EndpointState(start), to = (*task)->GoalState(goal);
    for (int d = 0; d < 2; ++d) {
      EXPECT_NEAR(plan.states(d), from[d], 1e-5) << "plan " << i;
      EXPECT_NEAR(plan.states(2 * 51 + d), to[d], 1e-5) << "plan " << i;
    }
  }
  absl::StatusOr<TrainedModel> trained =
      LoadTrainedModel(testing::ReadFile(out + "/train/checkpoint.pb"));
  ASSERT_TRUE(trained.ok()) << trained.status();
  EXPECT_EQ(trained->checkpoint.train.fixed_last_states, 0);
}

TEST(ChunkedPlanTest, ChunksAreStitchedIntoOnePlanFromTheStartToTheGoal) {
  testing::TempDir dir;
  const std::string out = dir.File("out");
  const v1::SampleSet samples = RunChunkedStudy(dir, "chunks: 4", out);
  const sim::Maze maze = sim::Maze::Create({}).value();
  ASSERT_EQ(samples.plans_size(), 3);
  int killed = 0, killed_in_overlap = 0, killed_in_first_chunk = 0;
  for (int i = 0; i < 3; ++i) {
    const v1::TrajectoryRecord& plan = samples.plans(i);
    // The start inpainted in the first chunk, the maze's goal in the last.
    ExpectStitchedFromTheStart(plan, maze, /*at_goal=*/true);
    // The centres of the overlaps: states 14, 26, 38.
    const v1::TrajectoryRecord& rollout = samples.rollouts(i);
    EXPECT_THAT(rollout.overlap_steps(), ElementsAre(14 * 8, 26 * 8, 38 * 8));
    EXPECT_EQ(rollout.replan_steps_size(), 0);
    // What is scored is the stitched plan, executed open loop.
    const torch::Tensor low =
        torch::from_blob(const_cast<float*>(plan.states().data()), {1, 52, 2}, torch::kFloat32);
    const torch::Tensor full = planner::Upsample(low, 8).contiguous();
    const sim::Rollout executed = maze.Execute(
        sim::Trajectory{2, {full.data_ptr<float>(), full.data_ptr<float>() + full.numel()}});
    ASSERT_EQ(rollout.states_size(), static_cast<int>(executed.executed.states.size()));
    for (int k = 0; k < rollout.states_size(); ++k) {
      ASSERT_NEAR(rollout.states(k), executed.executed.states[k], 1e-5) << k;
    }
    EXPECT_EQ(std::vector<int32_t>(rollout.primitives().begin(), rollout.primitives().end()),
              executed.primitives);
    // Overlaps span plan states [12c, 12c + 4), control steps [96c, 96c + 24], c = 1, 2, 3.
    if (executed.fatal_entry_step >= 0) {
      ++killed;
      const int step = executed.fatal_entry_step, c = std::max(1, std::min(3, step / 96));
      killed_in_overlap += step >= 96 * c && step <= 96 * c + 24;
      killed_in_first_chunk += step < 96;
    }
  }
  const std::string result = testing::ReadFile(out + "/sample/result.json");
  EXPECT_EQ(ResultValue(result, "chunks"), 4);
  EXPECT_EQ(ResultValue(result, "neighbour_overlap"), 4);
  EXPECT_NEAR(ResultValue(result, "overlap_share"), 3 * 25 / 409.0, 1e-9);
  EXPECT_NEAR(ResultValue(result, "killed_rate"), killed / 3.0, 1e-9);
  EXPECT_NEAR(ResultValue(result, "killed_in_overlap_rate"),
              killed > 0 ? static_cast<double>(killed_in_overlap) / killed : 0.0, 1e-9);
  EXPECT_NEAR(ResultValue(result, "first_chunk_share"), 96 / 409.0, 1e-9);
  EXPECT_NEAR(ResultValue(result, "killed_in_first_chunk_rate"),
              killed > 0 ? static_cast<double>(killed_in_first_chunk) / killed : 0.0, 1e-9);
  EXPECT_EQ(testing::ReadFile(out + "/sample/rollouts_png.png").substr(1, 3), "PNG");
}

// With chunk_endpoints: condition the start and the goal reach the plan only as the outer
// chunks' repeated neighbours: no state is inpainted (the last is not the goal), and the plan,
// executed from its first state, still begins where the agent stands.
TEST(ChunkedPlanTest, EndpointsGivenOnlyAsConditionsLeaveEveryStateDenoised) {
  testing::TempDir dir;
  const v1::SampleSet samples =
      RunChunkedStudy(dir, "chunks: 4, chunk_endpoints: condition", dir.File("out"));
  const sim::Maze maze = sim::Maze::Create({}).value();
  ASSERT_EQ(samples.plans_size(), 3);
  for (int i = 0; i < 3; ++i) {
    const v1::TrajectoryRecord& plan = samples.plans(i);
    ExpectStitchedFromTheStart(plan, maze, /*at_goal=*/false);
    const double to_goal = std::hypot(plan.states(2 * 51) - maze.Goal().first,
                                      plan.states(2 * 51 + 1) - maze.Goal().second);
    EXPECT_GT(to_goal, 1e-3) << "the goal was inpainted";
    EXPECT_NEAR(samples.rollouts(i).states(0), plan.states(0), 1e-5);
  }
}

// The interleaved schedule (chunks stepped first to last), from a network trained with its
// endpoint-conditioned sides inpainted: the same stitched plan from the start to the goal.
TEST(ChunkedPlanTest, InterleavedChunksFromInpaintedTrainingMeetTheStartAndTheGoal) {
  testing::TempDir dir;
  const v1::SampleSet samples =
      RunChunkedStudy(dir, "chunks: 4, chunk_schedule: interleaved", dir.File("out"),
                      absl::StrCat(kChunkTraining, ", inpaint_endpoint_conditions: true"));
  const sim::Maze maze = sim::Maze::Create({}).value();
  ASSERT_EQ(samples.plans_size(), 3);
  for (int i = 0; i < 3; ++i) {
    ExpectStitchedFromTheStart(samples.plans(i), maze, /*at_goal=*/true);
    EXPECT_THAT(samples.rollouts(i).overlap_steps(), ElementsAre(14 * 8, 26 * 8, 38 * 8));
  }
}

// The analyze job measures a chunk network's field over a stitched plan of analysis.chunks
// chunks (exact values on a hand-made network: AnalysisTest). 4 chunks of 16 overlapping by 4
// cover plan positions [12c, 12c + 16); the centre, 26, is blended from chunks 1 and 2, whose
// networks read [12, 28) and [24, 40) with their neighbours' overlaps: one step's gradient
// lies there and nowhere else.
TEST(ChunkedPlanTest, TheAnalysisMeasuresTheStitchedPlansField) {
  testing::TempDir dir;
  const std::string path = dir.File("sweep.yaml");
  std::ofstream(path) << "name: chunked-field\nstages:\n"
                      << "  collect: {kind: collect, count: 3, seed: 0, task: {kind: maze}}\n"
                      << "  train: {kind: train, after: collect, model: " << kChunkUNet
                      << ", train: {steps: 3, batch_size: 8, horizon: 16, free_start: true}}\n"
                      << "  analyze: {kind: analyze, after: train, receptive_field: true, "
                         "samples: 2, steps: 3, chunks: 4}\n";
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(path);
  ASSERT_TRUE(spec.ok()) << spec.status();
  const std::string out = dir.File("out");
  ASSERT_TRUE(RunLocally(*spec, out).ok());
  v1::ReceptiveFieldRecord field;
  ASSERT_TRUE(field.ParseFromString(testing::ReadFile(out + "/analyze/receptive_field.pb")));
  ASSERT_EQ(field.horizon(), 4 * 16 - 3 * 4);
  EXPECT_EQ(field.centre(), 26);
  ASSERT_EQ(field.gradient_size(), 3 * 52);
  for (int step = 0; step < 3; ++step) {
    double inside = 0;
    for (int j = 0; j < 52; ++j) {
      const float g = field.gradient(step * 52 + j);
      if (j >= 12 && j < 40) {
        inside += g;
      } else {
        EXPECT_EQ(g, 0.0f) << "step " << step << ", position " << j;
      }
    }
    EXPECT_GT(inside, 0) << "step " << step;
  }
  EXPECT_GT(field.window(0), 1);
}

TEST(ChunkedPlanTest, WhatAChunkNetworkCannotRunIsRefusedNamingTheField) {
  testing::TempDir dir;
  const auto refusal = [&](const std::string& model, const std::string& train,
                           const std::string& sample, const std::string& task = "maze") {
    return std::string(Study(dir, model, train, sample, task).status().message());
  };
  const std::string plain = "{architecture: unet, unet: {model_dim: 8}}";
  EXPECT_THAT(refusal(plain, "horizon: 16", "chunks: 4"),
              HasSubstr("sample.chunks: stage 'train' trains a whole-plan network"));
  EXPECT_THAT(refusal(kChunkUNet, "horizon: 16, free_start: true", ""),
              HasSubstr("sample.chunks: stage 'train' trains a chunk network"));
  EXPECT_THAT(refusal(kChunkUNet, "horizon: 16, free_start: true", "chunks: 1"),
              HasSubstr("sample.chunks: a chunked plan needs at least 2 chunks"));
  EXPECT_THAT(refusal(kChunkUNet, "horizon: 16", "chunks: 4"),
              HasSubstr("train.free_start: must be true with model.neighbour_overlap"));
  EXPECT_THAT(refusal(kChunkUNet, "horizon: 12, free_start: true", "chunks: 4"),
              HasSubstr("train.horizon: must be divisible by 8 for the U-Net (train.horizon + 2 · "
                        "model.neighbour_overlap), got 20"));
  EXPECT_THAT(refusal("{architecture: eqnet, neighbour_overlap: 9}",
                      "horizon: 16, free_start: true", "chunks: 4"),
              HasSubstr("model.neighbour_overlap: must be at most train.horizon / 2, got 9"));
  EXPECT_THAT(
      refusal(kChunkUNet, "horizon: 16, free_start: true", "chunks: 4, execution_horizon: 8"),
      HasSubstr("sample.chunks: chunked plans are executed open loop"));
  EXPECT_THAT(refusal(plain, "horizon: 16", "chunk_endpoints: condition"),
              HasSubstr("sample.chunk_endpoints: sets how a chunked plan meets its ends; it "
                        "needs chunks"));
  EXPECT_THAT(
      refusal(kChunkUNet, "horizon: 16, free_start: true", "chunks: 4, chunk_endpoints: nowhere"),
      HasSubstr("chunk_endpoints"));
  EXPECT_THAT(refusal(plain, "horizon: 16", "chunk_schedule: interleaved"),
              HasSubstr("sample.chunk_schedule: orders a chunked plan's chunks; it needs chunks"));
  EXPECT_THAT(
      refusal(kChunkUNet, "horizon: 16, free_start: true", "chunks: 4, chunk_schedule: serial"),
      HasSubstr("chunk_schedule"));
  EXPECT_THAT(
      refusal(kChunkUNet, "horizon: 16, free_start: true, inpaint_endpoint_conditions: true",
              "chunks: 4"),
      HasSubstr("train.inpaint_endpoint_conditions: inpaints the endpoint-conditioned "
                "sides; it needs train.endpoint_conditions > 0"));
  EXPECT_THAT(refusal(kChunkUNet, "horizon: 16, free_start: true, start_windows: 1.5", "chunks: 4"),
              HasSubstr("train.start_windows"));
  const std::string whole_plan = dir.File("whole.yaml");
  std::ofstream(whole_plan) << "name: whole\nstages:\n"
                            << "  collect: {kind: collect, count: 3, seed: 0, task: {kind: maze}}\n"
                            << "  train: {kind: train, after: collect, model: " << plain
                            << ", train: {steps: 3, batch_size: 8, horizon: 16}}\n"
                            << "  analyze: {kind: analyze, after: train, receptive_field: true, "
                               "chunks: 4}\n";
  EXPECT_THAT(std::string(ParseSweepFile(whole_plan).status().message()),
              HasSubstr("analyze.chunks: stage 'train' trains a whole-plan network"));
}

}  // namespace
}  // namespace stitchlab::worker
