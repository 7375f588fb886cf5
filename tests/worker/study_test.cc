// The study's runners (collect, train, sample, analyze) on real Bullet mazes and real LibTorch
// models, through `stitchlab-worker run`'s local path: outputs, metrics, inpainting, resumption.
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/spec_validator.h"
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

using ::testing::HasSubstr;
using testing::ResultValue;

std::string RepoPath(const std::string& relative) {
  const std::string here = __FILE__;
  return here.substr(0, here.rfind('/') + 1) + "../../" + relative;
}

v1::SweepSpec TinyStudy() {
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(RepoPath("tests/testdata/tiny-study.yaml"));
  EXPECT_TRUE(spec.ok()) << spec.status();
  return *spec;
}

class StudyTest : public ::testing::Test {
 protected:
  absl::Status Run(int trial, const std::string& dir, const std::string& stage = "",
                   const std::atomic<bool>* stop = nullptr) {
    LocalRunOptions options;
    options.out_dir = dir;
    options.trial = trial;
    options.only_stage = stage;
    options.threads = 1;  // ctest runs tests side by side on two cores
    options.stop = stop;
    return RunTrialLocally(spec_, *registry_, options);
  }

  v1::SweepSpec spec_ = TinyStudy();
  std::unique_ptr<RunnerRegistry> registry_ = DefaultRegistry();
  testing::TempDir dir_;
};

TEST_F(StudyTest, EveryStageStoresItsOutputsAndResults) {
  const std::string out = dir_.File("eqnet");
  ASSERT_TRUE(Run(0, out).ok());

  EXPECT_EQ(ResultValue(testing::ReadFile(out + "/collect/result.json"), "trajectories"), 12);
  const std::string train = testing::ReadFile(out + "/train/result.json");
  EXPECT_EQ(ResultValue(train, "steps"), 60);
  EXPECT_GT(ResultValue(train, "parameters"), 1000);
  EXPECT_GT(ResultValue(train, "receptive_field"), 1);  // Eq-Net: bounded
  const std::string loss = testing::ReadFile(out + "/train/metrics.csv");
  EXPECT_THAT(loss, HasSubstr("loss,1,"));
  EXPECT_THAT(loss, HasSubstr("loss,60,"));
  EXPECT_THAT(loss, HasSubstr("learning_rate,60,"));

  const std::string sample = testing::ReadFile(out + "/sample/result.json");
  EXPECT_EQ(ResultValue(sample, "samples"), 20);
  for (const char* rate : {"success_rate", "completion_rate", "novelty_rate"}) {
    const double v = ResultValue(sample, rate);
    EXPECT_TRUE(v >= 0 && v <= 1) << rate << " = " << v;
  }
  EXPECT_THAT(testing::ReadFile(out + "/sample/metrics.csv"), HasSubstr("memorization,20,"));
  v1::SampleSet samples;
  ASSERT_TRUE(samples.ParseFromString(testing::ReadFile(out + "/sample/samples.pb")));
  ASSERT_EQ(samples.plans_size(), 20);
  ASSERT_EQ(samples.rollouts_size(), 20);
  EXPECT_EQ(samples.novel_size(), 20);
  for (const v1::TrajectoryRecord& plan : samples.plans()) {
    ASSERT_EQ(plan.length(), 64);
    // The start is inpainted: the plan's first state is the top-left intersection.
    EXPECT_NEAR(plan.states(0), -0.96f, 1e-5);
    EXPECT_NEAR(plan.states(1), 0.96f, 1e-5);
  }
  for (const v1::TrajectoryRecord& rollout : samples.rollouts()) {
    EXPECT_EQ(rollout.length(), 501);  // the start and the 5×5 maze's 500 steps
  }

  v1::ReceptiveFieldRecord field;
  ASSERT_TRUE(field.ParseFromString(testing::ReadFile(out + "/analyze/receptive_field.pb")));
  EXPECT_EQ(field.steps(), 10);
  EXPECT_EQ(field.horizon(), 64);
  EXPECT_EQ(field.gradient_size(), 10 * 64);
  EXPECT_EQ(field.window_size(), 10);
  EXPECT_EQ(testing::ReadFile(out + "/analyze/receptive_field_png.png").substr(1, 3), "PNG");
  const std::string analyze = testing::ReadFile(out + "/analyze/result.json");
  EXPECT_GT(ResultValue(analyze, "locality_fraction"), 0);
  EXPECT_LE(ResultValue(analyze, "locality_fraction"), 1);
}

TEST_F(StudyTest, EqNetIsShiftEquivariantWithABoundedFieldTheUNetIsNeither) {
  ASSERT_TRUE(Run(0, dir_.File("eqnet")).ok());
  ASSERT_TRUE(Run(1, dir_.File("unet")).ok());
  const std::string eqnet = testing::ReadFile(dir_.File("eqnet/analyze/result.json"));
  const std::string unet = testing::ReadFile(dir_.File("unet/analyze/result.json"));
  EXPECT_LT(ResultValue(eqnet, "equivariance_error"), 0.01);
  EXPECT_GT(ResultValue(unet, "equivariance_error"), 0.01);
  EXPECT_EQ(ResultValue(testing::ReadFile(dir_.File("unet/train/result.json")), "receptive_field"),
            0);
}

TEST_F(StudyTest, ARerunReusesFinishedJobs) {
  const std::string out = dir_.File("run");
  ASSERT_TRUE(Run(0, out, "collect").ok());
  const std::string dataset = testing::ReadFile(out + "/collect/dataset.pb");
  std::filesystem::remove(out + "/collect/dataset.pb");
  ASSERT_TRUE(Run(0, out, "collect").ok());
  EXPECT_FALSE(std::filesystem::exists(out + "/collect/dataset.pb"));  // not run again
  EXPECT_FALSE(Run(0, out, "nonexistent").ok());
}

TEST_F(StudyTest, AStoppedTrainingResumesExactlyWhereItStopped) {
  const std::string straight = dir_.File("straight");
  ASSERT_TRUE(Run(0, straight, "train").ok());

  // Stop the second run as soon as its first periodic checkpoint exists.
  const std::string stopped = dir_.File("stopped");
  std::atomic<bool> stop{false};
  std::atomic<bool> done{false};
  // Files come and go while it looks (writes go through temporary files and renames): the
  // error_code forms, since a throwing iterator would end the process from this thread.
  std::thread watcher([&] {
    while (!done) {
      std::error_code error;
      for (std::filesystem::directory_iterator it(stopped + "/jobs", error), end;
           !error && it != end; it.increment(error)) {
        if (it->path().extension() == ".checkpoint") stop = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  std::filesystem::create_directories(stopped + "/jobs");
  const absl::Status first = Run(0, stopped, "train", &stop);
  done = true;
  watcher.join();
  ASSERT_FALSE(first.ok()) << "training finished before the stop";
  EXPECT_EQ(first.code(), absl::StatusCode::kAborted) << first;
  const std::string losses_before = testing::ReadFile(stopped + "/train/metrics.csv");

  ASSERT_TRUE(Run(0, stopped, "train").ok());
  const std::string losses_after = testing::ReadFile(stopped + "/train/metrics.csv");
  // The loss of every step, in order: the interrupted and the resumed attempt together equal the
  // uninterrupted run bit for bit (losses are printed with 9 significant digits).
  auto losses = [](const std::string& csv) {
    std::vector<std::string> lines;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("loss,", 0) == 0) lines.push_back(line);
    }
    return lines;
  };
  std::vector<std::string> joined = losses(losses_before);
  ASSERT_FALSE(joined.empty());
  ASSERT_LT(joined.size(), 60u);
  for (const std::string& line : losses(losses_after)) joined.push_back(line);
  EXPECT_EQ(joined, losses(testing::ReadFile(straight + "/train/metrics.csv")));
}

// train.snapshot_every publishes the checkpoints along the run; sample.checkpoint_step samples
// one of them, and the sampled weights are that step's.
TEST_F(StudyTest, ASampleOfASnapshotRunsTheWeightsOfThatStep) {
  for (v1::StageSpec& stage : *spec_.mutable_trials(0)->mutable_stages()) {
    if (stage.name() == "train") {
      stage.mutable_spec()->mutable_train()->mutable_train()->set_snapshot_every(20);
    }
    if (stage.name() == "sample") {
      stage.mutable_spec()->mutable_sample()->mutable_sample()->set_checkpoint_step(20);
    }
  }
  const std::string out = dir_.File("snapshots");
  ASSERT_TRUE(Run(0, out, "sample").ok());
  for (int step : {20, 40, 60}) {
    EXPECT_TRUE(std::filesystem::exists(absl::StrCat(out, "/train/checkpoint@", step, ".pb")))
        << step;
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/train/checkpoint@10.pb"));
  EXPECT_EQ(testing::ReadFile(out + "/train/checkpoint@60.pb"),
            testing::ReadFile(out + "/train/checkpoint.pb"));
  EXPECT_EQ(ResultValue(testing::ReadFile(out + "/sample/result.json"), "trained_steps"), 20);

  const std::string final_weights = dir_.File("final");
  spec_ = TinyStudy();
  ASSERT_TRUE(Run(0, final_weights, "sample").ok());
  EXPECT_EQ(ResultValue(testing::ReadFile(final_weights + "/sample/result.json"), "trained_steps"),
            60);
  EXPECT_NE(testing::ReadFile(out + "/sample/samples.pb"),
            testing::ReadFile(final_weights + "/sample/samples.pb"));
}

TEST_F(StudyTest, AGoalConditionedSampleOfAPlainMazeIsRefusedNamingTheField) {
  v1::SweepSpec spec = spec_;
  for (v1::StageSpec& stage : *spec.mutable_trials(0)->mutable_stages()) {
    if (stage.name() == "sample") {
      stage.mutable_spec()->mutable_sample()->mutable_sample()->set_goal_conditioned(true);
    }
  }
  spec_ = spec;
  const absl::Status status = Run(0, dir_.File("gc"), "sample");
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("sample.goal_conditioned"));
}

// The plans a model can express at horizon 64 × skip 8 are executable: every demonstration,
// down-sampled to its plan and linearly interpolated back, is followed to the goal alive. (A
// model trained on such windows can succeed; the controller and the interpolation lose nothing.)
TEST(SkipPlanningTest, DemonstrationsSurviveDownSamplingAndInterpolation) {
  absl::StatusOr<sim::Maze> maze = sim::Maze::Create({});
  ASSERT_TRUE(maze.ok());
  int succeeded = 0;
  const std::vector<sim::Rollout> demos = maze->Demonstrate(40, /*seed=*/5);
  for (const sim::Rollout& demo : demos) {
    const torch::Tensor states = torch::from_blob(const_cast<float*>(demo.executed.states.data()),
                                                  {demo.executed.length(), 2}, torch::kFloat32);
    const torch::Tensor plan = planner::SkipWindow(states, 0, 64, 8);
    const torch::Tensor full = planner::Upsample(plan, 8).contiguous();
    sim::Trajectory trajectory;
    trajectory.state_dim = 2;
    trajectory.states.assign(full.data_ptr<float>(), full.data_ptr<float>() + full.numel());
    const sim::Rollout executed = maze->Execute(trajectory);
    succeeded += executed.succeeded;
    EXPECT_EQ(executed.primitives, demo.primitives);
  }
  EXPECT_EQ(succeeded, static_cast<int>(demos.size()));
}

// The manipulation tasks through the same runners: Block-Stack plans start at the gripper's
// home, Didactic plans start above A and end above B, and both execute in Bullet.
TEST(ManipulationStudyTest, CollectTrainAndSampleBlockStackAndDidactic) {
  absl::StatusOr<v1::SweepSpec> spec =
      ParseSweepFile(RepoPath("tests/testdata/tiny-manipulation.yaml"));
  ASSERT_TRUE(spec.ok()) << spec.status();
  std::unique_ptr<RunnerRegistry> registry = DefaultRegistry();
  testing::TempDir dir;
  for (int trial = 0; trial < 2; ++trial) {
    LocalRunOptions options;
    options.out_dir = dir.File(absl::StrCat("trial", trial));
    options.trial = trial;
    options.threads = 1;
    ASSERT_TRUE(RunTrialLocally(*spec, *registry, options).ok()) << trial;
  }
  const std::string stack = dir.File("trial0"), didactic = dir.File("trial1");
  const std::string collected = testing::ReadFile(stack + "/collect/result.json");
  EXPECT_EQ(ResultValue(collected, "trajectories"), 3);
  EXPECT_EQ(ResultValue(collected, "success_rate"), 1);
  EXPECT_EQ(ResultValue(collected, "distinct_paths"), 3);  // three colour orders.
  v1::Dataset dataset;
  ASSERT_TRUE(dataset.ParseFromString(testing::ReadFile(stack + "/collect/dataset.pb")));
  EXPECT_EQ(dataset.state_dim(), 4);
  EXPECT_EQ(dataset.primitive_universe(), 36);
  EXPECT_EQ(dataset.trajectories(0).primitives_size(), 6);
  EXPECT_EQ(dataset.trajectories(0).length(), 1201);

  v1::SampleSet samples;
  ASSERT_TRUE(samples.ParseFromString(testing::ReadFile(stack + "/sample/samples.pb")));
  ASSERT_EQ(samples.rollouts_size(), 4);
  for (const v1::TrajectoryRecord& plan : samples.plans()) {
    ASSERT_EQ(plan.length(), 32);
    EXPECT_NEAR(plan.states(2), 0.1f, 1e-5);   // home z
    EXPECT_NEAR(plan.states(3), 0.08f, 1e-5);  // open
  }
  EXPECT_EQ(samples.rollouts(0).length(), 1201);
  EXPECT_EQ(testing::ReadFile(stack + "/sample/rollouts_png.png").substr(1, 3), "PNG");

  ASSERT_TRUE(samples.ParseFromString(testing::ReadFile(didactic + "/sample/samples.pb")));
  ASSERT_EQ(samples.plans_size(), 4);
  for (const v1::TrajectoryRecord& plan : samples.plans()) {
    EXPECT_EQ(plan.start(), 0);
    EXPECT_EQ(plan.goal(), 1);
    EXPECT_NEAR(plan.states(0), -0.2f, 1e-5);                       // above A ...
    EXPECT_NEAR(plan.states(4 * (plan.length() - 1)), 0.2f, 1e-5);  // ... to above B
  }
  EXPECT_EQ(ResultValue(testing::ReadFile(didactic + "/sample/result.json"), "evaluation_pairs"),
            1);
}

// sample.rollouts_per_pair on Maze-GC: that many plans for every evaluation pair, and the
// paper's per-pair count of distinct successful paths computed from them.
TEST(GoalConditionedStudyTest, RolloutsPerPairSamplesEachEvaluationPairThatOften) {
  testing::TempDir dir;
  const std::string sweep = dir.File("gc.yaml");
  std::ofstream(sweep) << R"(name: gc
stages:
  collect: {kind: collect, count: 3, seed: 0, task: {kind: maze_gc}}
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 8, depth: 1, kernel_expansion_rate: 1}}
    train: {steps: 4, batch_size: 8, horizon: 64, skip: 8}
  sample: {kind: sample, after: train, goal_conditioned: true, rollouts_per_pair: 2, steps: 3}
)";
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(sweep);
  ASSERT_TRUE(spec.ok()) << spec.status();
  std::unique_ptr<RunnerRegistry> registry = DefaultRegistry();
  LocalRunOptions options;
  options.out_dir = dir.File("out");
  options.threads = 1;
  ASSERT_TRUE(RunTrialLocally(*spec, *registry, options).ok());
  const std::string result = testing::ReadFile(options.out_dir + "/sample/result.json");
  const double pairs = ResultValue(result, "evaluation_pairs");
  ASSERT_GE(pairs, 2);
  EXPECT_EQ(ResultValue(result, "samples"), 2 * pairs);
  EXPECT_EQ(ResultValue(result, "rollouts_per_pair"), 2);
  v1::SampleSet samples;
  ASSERT_TRUE(samples.ParseFromString(testing::ReadFile(options.out_dir + "/sample/samples.pb")));
  std::map<std::pair<int, int>, int> per_pair;
  std::map<std::pair<int, int>, std::set<std::vector<int32_t>>> successful;
  for (const v1::TrajectoryRecord& rollout : samples.rollouts()) {
    const std::pair<int, int> pair{rollout.start(), rollout.goal()};
    ++per_pair[pair];
    if (rollout.succeeded()) {
      successful[pair].insert({rollout.primitives().begin(), rollout.primitives().end()});
    }
  }
  EXPECT_EQ(per_pair.size(), static_cast<size_t>(pairs));
  for (const auto& [pair, n] : per_pair) EXPECT_EQ(n, 2) << pair.first << "->" << pair.second;
  double distinct = 0;
  for (const auto& [pair, paths] : successful) distinct += static_cast<double>(paths.size());
  EXPECT_DOUBLE_EQ(ResultValue(result, "unique_successful_paths_per_pair"), distinct / pairs);

  // Without a goal-conditioned sample there are no pairs to count per.
  v1::SweepSpec plain = *spec;
  plain.mutable_trials(0)
      ->mutable_stages(2)
      ->mutable_spec()
      ->mutable_sample()
      ->mutable_sample()
      ->set_goal_conditioned(false);
  EXPECT_THAT(std::string(ValidateSweepSpec(plain).message()),
              HasSubstr("rollouts_per_pair: needs"));
}

// Same seed, same dataset bytes, for every task and whatever the number of threads recording
// it; another seed, other bytes.
TEST(CollectDeterminismTest, EveryTaskRecordsTheSameBytesForASeed) {
  testing::TempDir dir;
  const std::string sweep = dir.File("collect.yaml");
  std::ofstream(sweep) << R"(name: collect-all
stages:
  collect: {kind: collect, count: 3, task: {kind: maze}}
zip:
  - collect.task: [{kind: maze}, {kind: maze_gc}, {kind: block_stack}, {kind: well_plate},
                   {kind: lights}, {kind: didactic}]
parameters:
  collect.seed: {values: [4, 4, 5]}
)";
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(sweep);
  ASSERT_TRUE(spec.ok()) << spec.status();
  ASSERT_EQ(spec->trials_size(), 18);
  std::unique_ptr<RunnerRegistry> registry = DefaultRegistry();
  for (int task = 0; task < 6; ++task) {
    std::vector<std::string> bytes;
    for (int seed = 0; seed < 3; ++seed) {
      const int trial = task * 3 + seed;  // parameters vary fastest.
      LocalRunOptions options;
      options.out_dir = dir.File(absl::StrCat("t", trial));
      options.trial = trial;
      options.threads = seed == 1 ? 2 : 1;
      ASSERT_TRUE(RunTrialLocally(*spec, *registry, options).ok()) << trial;
      bytes.push_back(testing::ReadFile(options.out_dir + "/collect/dataset.pb"));
      v1::Dataset dataset;
      ASSERT_TRUE(dataset.ParseFromString(bytes.back()));
      // Maze-GC: 80 border-to-corner walks besides the 3 corner walks, each mirrored 4 ways.
      EXPECT_EQ(dataset.trajectories_size(), task == 1 ? 80 + 4 * 3 : 3);
    }
    EXPECT_FALSE(bytes[0].empty());
    EXPECT_EQ(bytes[0], bytes[1]) << "task " << task;
    EXPECT_NE(bytes[0], bytes[2]) << "task " << task;
  }
}

}  // namespace
}  // namespace stitchlab::worker
