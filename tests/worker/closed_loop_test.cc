// Closed-loop execution (Diffusion Policy: sample.execution_horizon) through `stitchlab-worker
// run`'s local path, on real Bullet mazes and real LibTorch models: when the planner replans,
// what it plans from, and that what is scored is what was executed.
#include "worker/study/closed_loop.h"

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
#include "worker/planner/diffusion/sampler.h"
#include "worker/planner/train/windows.h"
#include "worker/study/default_registry.h"
#include "worker/study/planner_config.h"
#include "worker/task_runtime.h"

namespace stitchlab::worker {
namespace {

using ::testing::HasSubstr;
using testing::ResultValue;

// A tiny Maze 5×5 study whose train and sample stages (and an analyze stage, if given) are
// given as YAML.
absl::StatusOr<v1::SweepSpec> Study(const testing::TempDir& dir, const std::string& train,
                                    const std::string& sample, const std::string& analyze = "") {
  const std::string path = dir.File("sweep.yaml");
  std::ofstream(path) << "name: closed-loop\nstages:\n"
                      << "  collect: {kind: collect, count: 3, seed: 0, task: {kind: maze}}\n"
                      << "  train: {kind: train, after: collect, " << train << "}\n"
                      << "  sample: {kind: sample, after: train, count: 3, steps: 3, seed: 4"
                      << (sample.empty() ? "" : ", ") << sample << "}\n"
                      << (analyze.empty()
                              ? ""
                              : "  analyze: {kind: analyze, after: train, " + analyze + "}\n");
  return ParseSweepFile(path);
}

v1::SampleSet RunStudy(const testing::TempDir& dir, const v1::SweepSpec& spec) {
  std::unique_ptr<RunnerRegistry> registry = DefaultRegistry();
  LocalRunOptions options;
  options.out_dir = dir.File("out");
  options.threads = 1;
  const absl::Status status = RunTrialLocally(spec, *registry, options);
  EXPECT_TRUE(status.ok()) << status;
  v1::SampleSet samples;
  EXPECT_TRUE(samples.ParseFromString(testing::ReadFile(options.out_dir + "/sample/samples.pb")));
  return samples;
}

// A recorded maze plan of 64 states at skip 8, up-sampled to the control rate.
sim::Trajectory FullRate(const v1::TrajectoryRecord& plan) {
  const torch::Tensor low =
      torch::from_blob(const_cast<float*>(plan.states().data()), {1, 64, 2}, torch::kFloat32);
  const torch::Tensor full = planner::Upsample(low, 8).contiguous();
  return sim::Trajectory{2, {full.data_ptr<float>(), full.data_ptr<float>() + full.numel()}};
}

// The rollout a sample job recorded is `executed`: states, primitives and success.
void ExpectExecutedAs(const v1::TrajectoryRecord& rollout, const sim::Rollout& executed) {
  ASSERT_EQ(rollout.states_size(), static_cast<int>(executed.executed.states.size()));
  for (int k = 0; k < rollout.states_size(); ++k) {
    ASSERT_NEAR(rollout.states(k), executed.executed.states[k], 1e-5) << k;
  }
  EXPECT_EQ(std::vector<int32_t>(rollout.primitives().begin(), rollout.primitives().end()),
            executed.primitives);
  EXPECT_EQ(rollout.succeeded(), executed.succeeded);
}

constexpr char kChiUNet[] =
    "model: {architecture: chi_unet, time_embedding_dim: 16, chi_unet: {model_dim: 8, "
    "dim_mults: [1, 2], kernel_size: 3";

// The train stage of a Chi U-Net behind an observation encoder of two states, `horizon` future
// states a window.
std::string EncoderTraining(int horizon) {
  return absl::StrCat(
      kChiUNet, ", observation_states: 2}}, train: {steps: 3, batch_size: 8, horizon: ", horizon,
      ", free_start: true}");
}

TEST(ClosedLoopTest, DiffusionPolicyReplansEveryExecutionHorizonFromTheSimulatedState) {
  testing::TempDir dir;
  absl::StatusOr<v1::SweepSpec> spec =
      Study(dir, absl::StrCat(kChiUNet, "}}, train: {steps: 3, batch_size: 8, horizon: 16}"),
            "execution_horizon: 15");
  ASSERT_TRUE(spec.ok()) << spec.status();
  const v1::SampleSet samples = RunStudy(dir, *spec);
  const sim::Maze maze = sim::Maze::Create({}).value();
  ASSERT_EQ(samples.rollouts_size(), 3);
  ASSERT_EQ(samples.plans_size(), 3);
  // 500 control steps, 15 planned states of 8 steps each per plan: plans at 0, 120, …, 480.
  const std::vector<int32_t> expected = {0, 120, 240, 360, 480};
  for (int i = 0; i < 3; ++i) {
    const v1::TrajectoryRecord& rollout = samples.rollouts(i);
    const v1::TrajectoryRecord& plans = samples.plans(i);
    EXPECT_EQ(std::vector<int32_t>(rollout.replan_steps().begin(), rollout.replan_steps().end()),
              expected);
    ASSERT_EQ(rollout.length(), maze.episode_steps() + 1);
    ASSERT_EQ(plans.length(), 5 * 16);  // the plans back to back.
    for (int p = 0; p < 5; ++p) {
      // Each plan starts at the state the agent was in when it was drawn (inpainted).
      for (int d = 0; d < 2; ++d) {
        EXPECT_NEAR(plans.states(p * 16 * 2 + d), rollout.states(expected[p] * 2 + d), 1e-5)
            << "rollout " << i << " plan " << p;
      }
    }
    // The scored primitives are those of the executed trajectory.
    sim::Trajectory executed{2, {rollout.states().begin(), rollout.states().end()}};
    EXPECT_EQ(std::vector<int32_t>(rollout.primitives().begin(), rollout.primitives().end()),
              maze.Primitives(executed));
  }
  const std::string result = testing::ReadFile(dir.File("out") + "/sample/result.json");
  EXPECT_EQ(ResultValue(result, "plans_per_rollout"), 5);
  EXPECT_EQ(ResultValue(result, "execution_horizon"), 15);
}

// With one plan covering the episode, closed-loop execution is open-loop execution of that plan.
TEST(ClosedLoopTest, OnePlanForTheWholeEpisodeIsExecutedAsAnOpenLoopPlan) {
  testing::TempDir dir;
  absl::StatusOr<v1::SweepSpec> spec =
      Study(dir, absl::StrCat(kChiUNet, "}}, train: {steps: 3, batch_size: 8, horizon: 64}"),
            "execution_horizon: 63");
  ASSERT_TRUE(spec.ok()) << spec.status();
  const v1::SampleSet samples = RunStudy(dir, *spec);
  const sim::Maze maze = sim::Maze::Create({}).value();
  for (int i = 0; i < samples.rollouts_size(); ++i) {
    const v1::TrajectoryRecord& rollout = samples.rollouts(i);
    ASSERT_EQ(rollout.replan_steps_size(), 1);  // 63 · 8 = 504 ≥ 500 steps.
    ASSERT_EQ(samples.plans(i).length(), 64);
    ExpectExecutedAs(rollout, maze.Execute(FullRate(samples.plans(i))));
  }
}

TEST(ClosedLoopTest, AnObservationEncoderPlansTheWholeWindowAheadOfThePresent) {
  testing::TempDir dir;
  absl::StatusOr<v1::SweepSpec> spec = Study(dir, EncoderTraining(16), "execution_horizon: 16");
  ASSERT_TRUE(spec.ok()) << spec.status();
  const v1::SampleSet samples = RunStudy(dir, *spec);
  ASSERT_EQ(samples.rollouts_size(), 3);
  // 16 planned states of 8 steps: plans at 0, 128, 256, 384.
  EXPECT_THAT(samples.rollouts(0).replan_steps(), ::testing::ElementsAre(0, 128, 256, 384));
  EXPECT_EQ(samples.plans(0).length(), 4 * 16);
  EXPECT_EQ(samples.rollouts(0).length(), 501);
}

// Open loop, an encoder's window of future states is executed from the present it read.
TEST(ClosedLoopTest, AnEncodersOpenLoopPlanRunsFromThePresent) {
  testing::TempDir dir;
  absl::StatusOr<v1::SweepSpec> spec = Study(dir, EncoderTraining(64), "");
  ASSERT_TRUE(spec.ok()) << spec.status();
  const v1::SampleSet samples = RunStudy(dir, *spec);
  const sim::Maze maze = sim::Maze::Create({}).value();
  ASSERT_EQ(samples.plans_size(), 3);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(samples.plans(i).length(), 1 + 64);  // the present, then the window
    EXPECT_NEAR(samples.plans(i).states(0), maze.IntersectionX(0), 1e-5);
    EXPECT_NEAR(samples.plans(i).states(1), maze.IntersectionY(0), 1e-5);
    EXPECT_EQ(samples.rollouts(i).replan_steps_size(), 0);
  }
}

// The field measured within one window, reported again over the executed episode's planned
// states, beside the states one executed state is generated from.
TEST(ClosedLoopTest, ADiffusionPolicysFieldIsAlsoReportedOverTheExecutedPlan) {
  const char kAnalyze[] = "receptive_field: true, samples: 2, steps: 3, executed_states: 64";
  for (const bool encoder : {false, true}) {
    testing::TempDir dir;
    const std::string train =
        encoder ? EncoderTraining(16)
                : absl::StrCat(kChiUNet, "}}, train: {steps: 3, batch_size: 8, horizon: 16}");
    absl::StatusOr<v1::SweepSpec> spec =
        Study(dir, train, encoder ? "execution_horizon: 16" : "execution_horizon: 15", kAnalyze);
    ASSERT_TRUE(spec.ok()) << spec.status();
    RunStudy(dir, *spec);
    const std::string out = dir.File("out") + "/analyze/";
    v1::ReceptiveFieldRecord field;
    ASSERT_TRUE(field.ParseFromString(testing::ReadFile(out + "receptive_field.pb")));
    ASSERT_EQ(field.horizon(), 16);  // measured within one window
    ASSERT_EQ(field.window_size(), 3);
    double over_executed = 0;
    for (int32_t w : field.window()) over_executed += w / 64.0;
    const std::string result = testing::ReadFile(out + "result.json");
    EXPECT_EQ(ResultValue(result, "executed_states"), 64);
    EXPECT_EQ(ResultValue(result, "executed_field_states"), encoder ? 18 : 16);
    EXPECT_NEAR(ResultValue(result, "executed_locality_integral"), over_executed, 1e-9);
    EXPECT_NEAR(ResultValue(result, "executed_locality_integral"),
                ResultValue(result, "locality_integral") * 16 / 64, 1e-9);
    EXPECT_NEAR(ResultValue(result, "executed_locality_fraction"), over_executed / 3, 1e-9);
  }
  testing::TempDir dir;
  const std::string train = absl::StrCat(kChiUNet, "}}, train: {steps: 3, horizon: 16}");
  EXPECT_THAT(std::string(Study(dir, train, "execution_horizon: 15",
                                "receptive_field: true, executed_states: 8")
                              .status()
                              .message()),
              HasSubstr("executed_states: 8 is shorter than one window of stage 'train' "
                        "(train.horizon 16)"));
  EXPECT_THAT(std::string(Study(dir, train, "execution_horizon: 15",
                                "shift_equivariance: true, executed_states: 64")
                              .status()
                              .message()),
              HasSubstr("executed_states: executed_states reports the receptive field"));
}

// Diffusion Policy on Maze-GC: the network reads the evaluation pair's goal through its encoder
// at every replanning step, and the executed trajectory is scored against that pair's goal.
TEST(ClosedLoopTest, AGoalReadingPolicyIsScoredAgainstItsPairsGoal) {
  for (const int64_t horizon : {16, 64}) {
    testing::TempDir dir;
    const std::string path = dir.File("gc.yaml");
    std::ofstream(path) << "name: closed-loop-gc\nstages:\n"
                        << "  collect: {kind: collect, count: 3, seed: 0, task: {kind: maze_gc}}\n"
                        << "  train: {kind: train, after: collect, " << kChiUNet
                        << ", goal_condition: true}}, train: {steps: 3, batch_size: 8, horizon: "
                        << horizon << "}}\n"
                        << "  sample: {kind: sample, after: train, goal_conditioned: true, "
                        << "rollouts_per_pair: 1, steps: 3, seed: 4, execution_horizon: "
                        << horizon - 1 << "}\n";
    absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(path);
    ASSERT_TRUE(spec.ok()) << spec.status();
    const v1::SampleSet samples = RunStudy(dir, *spec);
    v1::Dataset dataset;
    ASSERT_TRUE(
        dataset.ParseFromString(testing::ReadFile(dir.File("out") + "/collect/dataset.pb")));
    absl::StatusOr<std::unique_ptr<TaskRuntime>> task = TaskRuntime::Create(dataset);
    ASSERT_TRUE(task.ok()) << task.status();
    ASSERT_EQ(samples.rollouts_size(), static_cast<int>((*task)->evaluation_pairs().size()));
    for (int i = 0; i < samples.rollouts_size(); ++i) {
      const v1::TrajectoryRecord& rollout = samples.rollouts(i);
      EXPECT_EQ(rollout.goal(), (*task)->evaluation_pairs()[i].second);
      if (horizon == 16) {
        // 15 planned states of 8 steps each: plans at 0, 120, …, 480.
        EXPECT_THAT(rollout.replan_steps(), ::testing::ElementsAre(0, 120, 240, 360, 480));
        continue;
      }
      // One plan covers the episode: executing it open loop toward the pair's goal gives the
      // same rollout, success included (the task's own goal corner would score it otherwise).
      ASSERT_EQ(rollout.replan_steps_size(), 1);
      ExpectExecutedAs(rollout, (*task)->Execute(FullRate(samples.plans(i)), rollout.goal()));
    }
    if (horizon != 16) continue;
    // What the network reads at every replanning step: its episode's goal state, normalised.
    absl::StatusOr<TrainedModel> trained =
        LoadTrainedModel(testing::ReadFile(dir.File("out") + "/train/checkpoint.pb"));
    ASSERT_TRUE(trained.ok()) << trained.status();
    struct GoalRecorder : planner::DenoiserImpl {
      torch::Tensor forward(const torch::Tensor& x, const torch::Tensor&) override {
        ADD_FAILURE() << "planned without the goal";
        return torch::zeros_like(x);
      }
      torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor&,
                                       const torch::Tensor& condition) override {
        seen.push_back(condition.clone());
        return torch::zeros_like(x);
      }
      bool reads_goal() const override { return true; }
      std::vector<torch::Tensor> seen;
    };
    auto recorder = std::make_shared<GoalRecorder>();
    trained->model = recorder;
    std::vector<std::vector<float>> starts;
    std::vector<int> goals;
    for (const auto& [start, goal] : (*task)->evaluation_pairs()) {
      starts.push_back((*task)->EndpointState(start));
      goals.push_back(goal);
    }
    const planner::Sampler sampler =
        *planner::Sampler::Create(*planner::Diffusion::Create(trained->checkpoint.diffusion), {});
    torch::Generator generator = planner::MakeGenerator(1);
    absl::StatusOr<ClosedLoopRollouts> closed =
        RunClosedLoop(**task, *trained, sampler, 15, starts, goals, generator, 1, nullptr);
    ASSERT_TRUE(closed.ok()) << closed.status();
    ASSERT_EQ(recorder->seen.size(), 5u * 100);  // 5 rounds of the default 100 sampler steps
    for (const torch::Tensor& condition : recorder->seen) {
      ASSERT_EQ(condition.size(1), 1);
      for (size_t k = 0; k < goals.size(); ++k) {
        const torch::Tensor goal =
            trained->checkpoint.normalizer.Normalize(torch::tensor((*task)->GoalState(goals[k])));
        ASSERT_TRUE(torch::allclose(condition[k][0], goal)) << "episode " << k;
      }
    }
    // Episodes heading for different goals read different conditions.
    EXPECT_FALSE(torch::equal(recorder->seen[0][0], recorder->seen[0][goals.size() - 1]));

    // A policy that walks from the present straight to the goal it reads succeeds between
    // intersections of one border corridor: the episodes are scored against their own goals,
    // none of which is the maze's goal corner.
    struct GoalSeeker : planner::DenoiserImpl {
      torch::Tensor forward(const torch::Tensor& x, const torch::Tensor&) override { return x; }
      torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor&,
                                       const torch::Tensor& condition) override {
        const torch::Tensor present = condition.select(1, 0).unsqueeze(1);
        const torch::Tensor goal = condition.select(1, 1).unsqueeze(1);
        const torch::Tensor along = torch::arange(1, x.size(1) + 1, torch::kFloat32) / x.size(1);
        return present + (goal - present) * along.view({1, -1, 1});
      }
      int64_t condition_states() const override { return 1; }
      bool reads_goal() const override { return true; }
    };
    trained->model = std::make_shared<GoalSeeker>();
    trained->checkpoint.train.fixed_first_states = 0;  // the present is read, not inpainted
    planner::DiffusionOptions clean = trained->checkpoint.diffusion;
    clean.prediction = planner::Prediction::kClean;  // the last step returns the prediction
    planner::SamplerOptions two_steps;
    two_steps.steps = 2;
    const planner::Sampler seeker_sampler =
        *planner::Sampler::Create(*planner::Diffusion::Create(clean), two_steps);
    // Intersection ids of the 6 × 6 grid, row-major: 1 → 4 and 4 → 1 along the top edge,
    // 6 → 24 down the left one.
    std::vector<std::vector<float>> border_starts;
    const std::vector<int> border_goals = {4, 1, 24};
    for (int start : {1, 4, 6}) border_starts.push_back((*task)->EndpointState(start));
    const std::vector<float> corner = (*task)->GoalState(-1);
    closed = RunClosedLoop(**task, *trained, seeker_sampler, 15, border_starts, border_goals,
                           generator, 1, nullptr);
    ASSERT_TRUE(closed.ok()) << closed.status();
    for (size_t k = 0; k < border_goals.size(); ++k) {
      const std::vector<float> goal = (*task)->GoalState(border_goals[k]);
      EXPECT_GT(std::hypot(goal[0] - corner[0], goal[1] - corner[1]), 0.05) << k;
      EXPECT_TRUE(closed->rollouts[k].survived) << "pair " << k;
      EXPECT_TRUE(closed->rollouts[k].succeeded) << "pair " << k;
    }
  }
}

TEST(ClosedLoopTest, ExecutionHorizonsAPlanCannotServeAreRefusedNamingTheField) {
  testing::TempDir dir;
  // Sweep files are validated as they are read; the error names the stage and the field.
  const auto refusal = [&](const std::string& train, const std::string& sample) {
    return std::string(Study(dir, train, sample).status().message());
  };
  const std::string train = absl::StrCat(kChiUNet, "}}, train: {steps: 3, horizon: 16}");
  EXPECT_THAT(refusal(train, "execution_horizon: 16"),
              HasSubstr("sample.execution_horizon: 16 exceeds the 15 future states"));
  EXPECT_TRUE(Study(dir, train, "execution_horizon: 15").ok());
  EXPECT_THAT(
      refusal(absl::StrCat(kChiUNet, "}}, train: {steps: 3, horizon: 16, free_start: true}"),
              "execution_horizon: 8"),
      HasSubstr("execution_horizon: a closed-loop planner must know the present"));
  EXPECT_THAT(refusal(absl::StrCat(kChiUNet, ", observation_states: 2}}, train: {steps: 3}"), ""),
              HasSubstr("train.free_start: must be true with model.chi_unet.observation_states"));
  EXPECT_THAT(refusal(train, "execution_horizon: 8, goal_conditioned: true"),
              HasSubstr("execution_horizon: closed-loop execution of a goal-conditioned task "
                        "needs a planner that reads its goal; stage 'train' does not"));
  // The goal is read on goal-conditioned tasks only, and never by a chunk network.
  EXPECT_THAT(refusal(absl::StrCat(kChiUNet, ", goal_condition: true}}, train: {steps: 3}"), ""),
              HasSubstr("model.chi_unet.goal_condition: needs a goal-conditioned task"));
  EXPECT_THAT(
      refusal("model: {architecture: unet, chi_unet: {goal_condition: true}}, train: {steps: 3}",
              ""),
      HasSubstr("model.chi_unet.goal_condition: is the Chi U-Net's"));
  EXPECT_THAT(refusal(absl::StrCat(kChiUNet,
                                   ", goal_condition: true}, neighbour_overlap: 4}, "
                                   "train: {steps: 3, horizon: 16, free_start: true}"),
                      "chunks: 3"),
              HasSubstr("drop model.chi_unet.goal_condition"));
  EXPECT_THAT(refusal("model: {architecture: unet, unet: {model_dim: 8}, neighbour_overlap: 4}, "
                      "train: {steps: 3, horizon: 16, free_start: true, goal_states: 3}",
                      "chunks: 3"),
              HasSubstr("train.goal_states: pins a window's last states to its goal"));
  EXPECT_THAT(refusal(absl::StrCat(kChiUNet, "}}, train: {steps: 3, horizon: 17}"), ""),
              HasSubstr("train.horizon: must be divisible by 2"));
}

}  // namespace
}  // namespace stitchlab::worker
