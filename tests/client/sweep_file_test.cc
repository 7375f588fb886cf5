#include "client/sweep_file.h"

#include <set>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "proto/job_key.h"

namespace stitchlab {
namespace {

using ::google::protobuf::util::MessageDifferencer;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::UnorderedElementsAre;

// A valid three-stage pipeline; tests append parameters, zip and random sections.
const char kPipeline[] = R"(name: t
stages:
  collect:
    kind: collect
    count: 50
    task: {kind: maze, maze: {size: 5}}
    seed: 0
  train:
    kind: train
    after: [collect]
    model: {architecture: eqnet, eqnet: {channels: 64, depth: 8}}
    train: {steps: 3000}
  sample: {kind: sample, after: train, count: 200}
)";

v1::SweepSpec Parse(const std::string& text) {
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepText(text, "t.yaml");
  EXPECT_TRUE(spec.ok()) << spec.status();
  return spec.ok() ? *spec : v1::SweepSpec();
}

std::string ErrorOf(const std::string& text) {
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepText(text, "t.yaml");
  EXPECT_FALSE(spec.ok());
  if (spec.ok()) return "";
  EXPECT_EQ(spec.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(spec.status().message());
}

// "t.yaml:LINE:COL" of the first occurrence of `needle` in `text` (1-based).
std::string Where(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  const size_t line_start =
      text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  int line = 1;
  for (size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return absl::StrCat("t.yaml:", line, ":", at - line_start + 1);
}

const v1::StageSpec& StageOf(const v1::TrialSpec& trial, const std::string& name) {
  for (const v1::StageSpec& stage : trial.stages()) {
    if (stage.name() == name) return stage;
  }
  ADD_FAILURE() << "no stage " << name;
  return v1::StageSpec::default_instance();
}

TEST(SweepFileTest, SinglePipelineIsOneTrial) {
  const v1::SweepSpec spec = Parse(kPipeline);
  EXPECT_EQ(spec.name(), "t");
  EXPECT_EQ(spec.source(), kPipeline);
  EXPECT_EQ(spec.source_path(), "t.yaml");
  ASSERT_EQ(spec.trials_size(), 1);
  const v1::TrialSpec& trial = spec.trials(0);
  EXPECT_EQ(trial.index(), 0);
  EXPECT_TRUE(trial.params().empty());
  ASSERT_EQ(trial.stages_size(), 3);
  EXPECT_EQ(trial.stages(0).name(), "collect");
  EXPECT_EQ(trial.stages(1).name(), "train");
  EXPECT_EQ(trial.stages(2).name(), "sample");
  const v1::CollectConfig& collect = trial.stages(0).spec().collect().collect();
  EXPECT_EQ(collect.count(), 50);
  EXPECT_EQ(collect.task().kind(), v1::TASK_KIND_MAZE);
  EXPECT_EQ(collect.task().maze().size(), 5);
  const v1::TrainSpec& train = trial.stages(1).spec().train();
  EXPECT_EQ(train.model().architecture(), v1::ARCHITECTURE_EQNET);
  EXPECT_EQ(train.model().eqnet().channels(), 64);
  EXPECT_EQ(train.model().eqnet().depth(), 8);
  EXPECT_EQ(train.train().steps(), 3000);
  EXPECT_THAT(trial.stages(1).depends_on(), ElementsAre("collect"));
  EXPECT_THAT(trial.stages(2).depends_on(), ElementsAre("train"));
  EXPECT_EQ(trial.stages(2).spec().sample().sample().count(), 200);
}

TEST(SweepFileTest, GridIsCrossedInFileOrderLastFastest) {
  const v1::SweepSpec spec = Parse(std::string(kPipeline) + R"(parameters:
  train.model.architecture: {values: [eqnet, unet]}
  collect.seed: {values: [0, 1, 2]}
)");
  ASSERT_EQ(spec.trials_size(), 6);
  const char* arch[] = {"eqnet", "eqnet", "eqnet", "unet", "unet", "unet"};
  const char* seed[] = {"0", "1", "2", "0", "1", "2"};
  for (int i = 0; i < 6; ++i) {
    const v1::TrialSpec& trial = spec.trials(i);
    EXPECT_EQ(trial.index(), i);
    EXPECT_THAT(trial.params(), UnorderedElementsAre(Pair("train.model.architecture", arch[i]),
                                                     Pair("collect.seed", seed[i])));
    EXPECT_EQ(StageOf(trial, "collect").spec().collect().collect().seed(), uint64_t(i % 3));
    EXPECT_EQ(StageOf(trial, "train").spec().train().model().architecture(),
              i < 3 ? v1::ARCHITECTURE_EQNET : v1::ARCHITECTURE_UNET);
    // Fields the parameters do not touch stay as written.
    EXPECT_EQ(StageOf(trial, "collect").spec().collect().collect().count(), 50);
    EXPECT_EQ(StageOf(trial, "train").spec().train().model().eqnet().depth(), 8);
  }
}

TEST(SweepFileTest, ZipGroupsArePairedNotCrossed) {
  const v1::SweepSpec spec = Parse(std::string(kPipeline) + R"(parameters:
  collect.seed: {values: [3, 4]}
zip:
  - train.model.eqnet.channels: [32, 128]
    train.model.eqnet.depth: [4, 12]
)");
  ASSERT_EQ(spec.trials_size(), 4);
  const int seeds[] = {3, 3, 4, 4}, channels[] = {32, 128, 32, 128}, depths[] = {4, 12, 4, 12};
  for (int i = 0; i < 4; ++i) {
    const v1::TrialSpec& trial = spec.trials(i);
    EXPECT_THAT(trial.params(),
                UnorderedElementsAre(Pair("collect.seed", absl::StrCat(seeds[i])),
                                     Pair("train.model.eqnet.channels", absl::StrCat(channels[i])),
                                     Pair("train.model.eqnet.depth", absl::StrCat(depths[i]))));
    const v1::EqNetConfig& eqnet = StageOf(trial, "train").spec().train().model().eqnet();
    EXPECT_EQ(eqnet.channels(), channels[i]);
    EXPECT_EQ(eqnet.depth(), depths[i]);
    EXPECT_EQ(StageOf(trial, "collect").spec().collect().collect().seed(), uint64_t(seeds[i]));
  }
}

TEST(SweepFileTest, ZipBeforeParametersVariesSlowest) {
  const v1::SweepSpec spec = Parse(std::string(kPipeline) + R"(zip:
  - collect.seed: [7, 8]
parameters:
  sample.seed: {values: [1, 2]}
)");
  ASSERT_EQ(spec.trials_size(), 4);
  EXPECT_EQ(spec.trials(1).params().at("collect.seed"), "7");
  EXPECT_EQ(spec.trials(1).params().at("sample.seed"), "2");
  EXPECT_EQ(spec.trials(2).params().at("collect.seed"), "8");
}

TEST(SweepFileTest, ZipWithUnequalListsNamesTheGroup) {
  const std::string text = std::string(kPipeline) + R"(zip:
  - collect.seed: [1, 2]
  - train.model.eqnet.channels: [64, 128]
    train.model.eqnet.depth: [8, 12, 16]
)";
  EXPECT_EQ(ErrorOf(text), Where(text, "train.model.eqnet.channels") +
                               ": zip[1]: lists must have equal lengths, got "
                               "train.model.eqnet.channels: 2, train.model.eqnet.depth: 3");
}

const char kRandom[] = R"(parameters:
  collect.seed: {values: [0, 1]}
  train.train.learning_rate: {distribution: log_uniform, min: 1.0e-4, max: 1.0e-3}
  train.train.batch_size: {distribution: int_uniform, min: 16, max: 20}
  train.model.eqnet.padding: {distribution: choice, values: [circular, zeros, replicate]}
  sample.temperature: {distribution: uniform, min: 0.25, max: 0.75}
)";

TEST(SweepFileTest, RandomDrawsAreDeterministicBoundedAndRepeated) {
  const std::string text = std::string(kPipeline) + kRandom + "random: {seed: 7, count: 4}\n";
  const v1::SweepSpec spec = Parse(text);
  ASSERT_EQ(spec.trials_size(), 8);
  std::set<std::string> rates, paddings;
  for (int i = 0; i < 8; ++i) {
    const v1::TrialSpec& trial = spec.trials(i);
    EXPECT_EQ(trial.params().at("collect.seed"), i < 4 ? "0" : "1");
    EXPECT_EQ(trial.params_size(), 5);
    const v1::TrainSpec& train = StageOf(trial, "train").spec().train();
    const double rate = train.train().learning_rate();
    EXPECT_GE(rate, 1e-4);
    EXPECT_LE(rate, 1e-3);
    double text_rate = 0;
    ASSERT_TRUE(absl::SimpleAtod(trial.params().at("train.train.learning_rate"), &text_rate));
    EXPECT_EQ(text_rate, rate);  // the params text is exactly the value applied
    rates.insert(trial.params().at("train.train.learning_rate"));
    EXPECT_GE(train.train().batch_size(), 16);
    EXPECT_LE(train.train().batch_size(), 20);
    EXPECT_EQ(trial.params().at("train.train.batch_size"),
              absl::StrCat(train.train().batch_size()));
    EXPECT_NE(train.model().eqnet().padding(), v1::PADDING_UNSPECIFIED);
    paddings.insert(trial.params().at("train.model.eqnet.padding"));
    const double temperature = StageOf(trial, "sample").spec().sample().sample().temperature();
    EXPECT_GE(temperature, 0.25);
    EXPECT_LE(temperature, 0.75);
  }
  EXPECT_EQ(rates.size(), 8u);  // fresh draws for every repeat
  for (const std::string& padding : paddings) {
    EXPECT_TRUE(padding == "circular" || padding == "zeros" || padding == "replicate") << padding;
  }

  const v1::SweepSpec again = Parse(text);
  for (int i = 0; i < 8; ++i) {
    EXPECT_TRUE(MessageDifferencer::Equals(again.trials(i), spec.trials(i))) << i;
  }
  const v1::SweepSpec other =
      Parse(std::string(kPipeline) + kRandom + "random: {seed: 8, count: 4}\n");
  ASSERT_EQ(other.trials_size(), 8);
  EXPECT_NE(other.trials(0).params().at("train.train.learning_rate"),
            spec.trials(0).params().at("train.train.learning_rate"));
}

TEST(SweepFileTest, RandomCountDefaultsToOne) {
  const v1::SweepSpec spec = Parse(std::string(kPipeline) + kRandom + "random: {seed: 1}\n");
  EXPECT_EQ(spec.trials_size(), 2);
}

TEST(SweepFileTest, DistributionNeedsRandomAndRandomNeedsDistribution) {
  const std::string text = std::string(kPipeline) + kRandom;
  EXPECT_EQ(ErrorOf(text), Where(text, "train.train.learning_rate") +
                               ": train.train.learning_rate: a distribution needs a top-level "
                               "`random: {seed: N}`");
  const std::string unused = std::string(kPipeline) + "random: {seed: 1}\n";
  EXPECT_EQ(ErrorOf(unused), Where(unused, "random") + ": random: no parameter has a distribution");
}

TEST(SweepFileTest, BadDistributionsAreRefused) {
  std::string text = std::string(kPipeline) +
                     "parameters:\n  train.train.learning_rate: {distribution: log_uniform, "
                     "min: 0, max: 1}\nrandom: {seed: 1}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "0, max") +
                               ": train.train.learning_rate: min: must be > 0 for log_uniform");
  text = std::string(kPipeline) +
         "parameters:\n  train.train.steps: {distribution: gaussian}\nrandom: {seed: 1}\n";
  EXPECT_THAT(ErrorOf(text), HasSubstr(Where(text, "gaussian") +
                                       ": train.train.steps: unknown distribution 'gaussian'"));
  text = std::string(kPipeline) +
         "parameters:\n  train.train.steps: {distribution: int_uniform, min: 9, max: 3}\n"
         "random: {seed: 1}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "3}") + ": train.train.steps: max must be >= min");
}

TEST(SweepFileTest, FixedValueIsAppliedButIsNoParam) {
  const v1::SweepSpec spec = Parse(std::string(kPipeline) + R"(parameters:
  sample.temperature: {value: 0.5}
  train.model.eqnet: {value: {channels: 16, padding: circular}}
  collect.seed: {values: [5]}
)");
  ASSERT_EQ(spec.trials_size(), 1);
  EXPECT_THAT(spec.trials(0).params(), UnorderedElementsAre(Pair("collect.seed", "5")));
  EXPECT_EQ(StageOf(spec.trials(0), "sample").spec().sample().sample().temperature(), 0.5);
  const v1::EqNetConfig& eqnet = StageOf(spec.trials(0), "train").spec().train().model().eqnet();
  EXPECT_EQ(eqnet.channels(), 16);
  EXPECT_EQ(eqnet.depth(), 0);  // the whole map was replaced
  EXPECT_EQ(eqnet.padding(), v1::PADDING_CIRCULAR);
}

TEST(SweepFileTest, SettingsCreateMissingMaps) {
  const v1::SweepSpec spec = Parse(std::string(kPipeline) + R"(parameters:
  train.diffusion.schedule: {values: [linear]}
  train.model.dit.heads: {value: 8}
)");
  const v1::TrainSpec& train = StageOf(spec.trials(0), "train").spec().train();
  EXPECT_EQ(train.diffusion().schedule(), v1::NOISE_SCHEDULE_LINEAR);
  EXPECT_EQ(train.model().dit().heads(), 8);
}

TEST(SweepFileTest, EnumsTakeShortOrFullNamesInAnyCase) {
  const v1::SweepSpec spec = Parse(R"(name: e
stages:
  collect: {kind: collect, count: 1, task: {kind: MAZE_GC}}
  train:
    kind: Train
    after: collect
    model: {architecture: ARCHITECTURE_UNET, eqnet: {padding: Circular}}
    diffusion: {form: discrete, prediction: prediction_target_clean}
    train: {steps: 1}
)");
  const v1::TrialSpec& trial = spec.trials(0);
  EXPECT_EQ(StageOf(trial, "collect").spec().collect().collect().task().kind(),
            v1::TASK_KIND_MAZE_GC);
  const v1::TrainSpec& train = StageOf(trial, "train").spec().train();
  EXPECT_EQ(train.model().architecture(), v1::ARCHITECTURE_UNET);
  EXPECT_EQ(train.model().eqnet().padding(), v1::PADDING_CIRCULAR);
  EXPECT_EQ(train.diffusion().form(), v1::TIME_FORM_DISCRETE);
  EXPECT_EQ(train.diffusion().prediction(), v1::PREDICTION_TARGET_CLEAN);
}

TEST(SweepFileTest, UnknownEnumValueListsShortNames) {
  std::string text = kPipeline;
  text.replace(text.find("architecture: eqnet"), 19, "architecture: resnet");
  EXPECT_EQ(ErrorOf(text), Where(text, "resnet") +
                               ": train.model.architecture: unknown Architecture 'resnet' "
                               "(valid: eqnet, unet, dit)");
}

TEST(SweepFileTest, NestedMessagesAndRepeatedFields) {
  const std::string text = std::string(kPipeline) + R"(parameters:
  train.model.architecture: {value: unet}
  train.model.unet.dim_mults: {values: [[1, 2], [1, 2, 4, 8]]}
)";
  const v1::SweepSpec spec = Parse(text);
  ASSERT_EQ(spec.trials_size(), 2);
  EXPECT_EQ(spec.trials(0).params().at("train.model.unet.dim_mults"), "[1, 2]");
  EXPECT_EQ(spec.trials(1).params().at("train.model.unet.dim_mults"), "[1, 2, 4, 8]");
  EXPECT_THAT(StageOf(spec.trials(0), "train").spec().train().model().unet().dim_mults(),
              ElementsAre(1, 2));
  EXPECT_THAT(StageOf(spec.trials(1), "train").spec().train().model().unet().dim_mults(),
              ElementsAre(1, 2, 4, 8));

  std::string bad = kPipeline;
  bad.replace(bad.find("eqnet: {channels: 64, depth: 8}"), 31,
              "unet: {model_dim: 32, dim_mults: [1, 0]}");
  EXPECT_EQ(ErrorOf(bad),
            Where(bad, "0]}") + ": train.model.unet.dim_mults[1]: must be in [1, 64], got 0");
  bad = kPipeline;
  bad.replace(bad.find("eqnet: {channels: 64, depth: 8}"), 31, "unet: {dim_mults: 4}");
  EXPECT_EQ(ErrorOf(bad),
            Where(bad, "4}") + ": train.model.unet.dim_mults: expected a sequence, got a scalar");
}

TEST(SweepFileTest, StageSettingsCarryIntoStageSpec) {
  const v1::SweepSpec spec = Parse(R"(name: s
stages:
  collect: {kind: collect, count: 1, task: {kind: lights}}
  train:
    kind: train
    after: collect
    priority: 5
    max_attempts: 7
    model: {architecture: dit}
    train: {steps: 10}
  sample: {kind: sample, after: [train, collect], count: 3, priority: -2}
parameters:
  sample.max_attempts: {values: [1, 2]}
)");
  ASSERT_EQ(spec.trials_size(), 2);
  const v1::StageSpec& train = StageOf(spec.trials(0), "train");
  EXPECT_EQ(train.priority(), 5);
  EXPECT_EQ(train.max_attempts(), 7);
  EXPECT_THAT(train.depends_on(), ElementsAre("collect"));
  const v1::StageSpec& sample = StageOf(spec.trials(1), "sample");
  EXPECT_EQ(sample.priority(), -2);
  EXPECT_EQ(sample.max_attempts(), 2);
  EXPECT_THAT(sample.depends_on(), ElementsAre("train", "collect"));
  EXPECT_EQ(StageOf(spec.trials(0), "collect").priority(), 0);
  EXPECT_EQ(StageOf(spec.trials(0), "collect").max_attempts(), 0);
}

TEST(SweepFileTest, DescribeTrialsListsParamsStagesJobsAndDistinctJobs) {
  const v1::SweepSpec spec = Parse(std::string(kPipeline) + R"(parameters:
  collect.seed: {values: [0, 1]}
  train.model.architecture: {values: [unet]}
)");
  std::vector<std::string> ids;
  for (const v1::TrialSpec& trial : spec.trials()) {
    for (const StageJob& job : TrialJobs(trial)) ids.push_back(job.id);
  }
  ASSERT_EQ(ids.size(), 6u);
  EXPECT_EQ(DescribeTrials(spec),
            absl::StrCat("sweep t: 2 trials\n"
                         "trial 0  collect.seed=0  train.model.architecture=unet\n"
                         "  collect (collect)  job ",
                         ids[0],
                         "\n"
                         "  train (train) after collect  job ",
                         ids[1],
                         "\n"
                         "  sample (sample) after train  job ",
                         ids[2],
                         "\n"
                         "trial 1  collect.seed=1  train.model.architecture=unet\n"
                         "  collect (collect)  job ",
                         ids[3],
                         "\n"
                         "  train (train) after collect  job ",
                         ids[4],
                         "\n"
                         "  sample (sample) after train  job ",
                         ids[5],
                         "\n"
                         "6 distinct jobs: 2 collect, 2 train, 2 sample\n"));
  const v1::SweepSpec probe = Parse("name: p\nstages:\n  p: {kind: probe, priority: 3}\n");
  EXPECT_EQ(DescribeTrials(probe),
            absl::StrCat("sweep p: 1 trial\ntrial 0  (no parameters)\n  p (probe) priority 3  job ",
                         TrialJobs(probe.trials(0))[0].id, "\n1 distinct job: 1 probe\n"));
}

// Trials that ask for the same work share its job, within a file and across files.
TEST(SweepFileTest, DistinctJobsCountSharedWorkOnce) {
  // Two seeds of train over one dataset: one collect job, two of each other stage.
  const v1::SweepSpec seeds = Parse(std::string(kPipeline) + R"(parameters:
  train.train.seed: {values: [0, 1]}
)");
  EXPECT_EQ(DescribeDistinctJobs({seeds}), "5 distinct jobs: 1 collect, 2 train, 2 sample");
  // A second file with seed 1 and 2: seed 1's three jobs and the dataset are already counted.
  const v1::SweepSpec more = Parse(std::string(kPipeline) + R"(parameters:
  train.train.seed: {values: [1, 2]}
)");
  EXPECT_EQ(DescribeDistinctJobs({seeds, more}), "7 distinct jobs: 1 collect, 3 train, 3 sample");
  EXPECT_EQ(DescribeDistinctJobs({}), "0 distinct jobs: ");
}

// Errors: each names the file, the line and column, and the field.

TEST(SweepFileErrorTest, MalformedYaml) {
  EXPECT_THAT(ErrorOf("name: t\nstages:\n  a: [1, 2\n  b: 3\n"), HasSubstr("t.yaml:4:"));
  EXPECT_THAT(ErrorOf("name: t\nstages:\n  a: [1, 2\n  b: 3\n"), HasSubstr(": malformed YAML: "));
  EXPECT_EQ(ErrorOf("name: t\n  bad: indent\n"), "t.yaml:2:6: malformed YAML: illegal map value");
}

TEST(SweepFileErrorTest, TopLevelMustBeAMapWithKnownKeys) {
  EXPECT_THAT(ErrorOf("- a\n- b\n"), HasSubstr("t.yaml:1:1: a sweep file is a map"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("t.yaml:1:1: a sweep file is a map"));
  const std::string text = std::string(kPipeline) + "parameter:\n  collect.seed: {values: [1]}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "parameter:") +
                               ": parameter: unknown top-level key (valid: name, stages, "
                               "parameters, zip, random)");
}

TEST(SweepFileErrorTest, MissingNameAndStages) {
  std::string text = kPipeline;
  text.erase(0, text.find('\n') + 1);
  EXPECT_EQ(ErrorOf(text), "t.yaml:1:1: name: required");
  EXPECT_EQ(ErrorOf("name: t\n"), "t.yaml:1:1: stages: required");
  EXPECT_EQ(ErrorOf("name: t\nstages: {}\n"), "t.yaml:2:1: stages: needs at least one stage");
  EXPECT_EQ(ErrorOf("name: t\nstages: [a]\n"),
            "t.yaml:2:1: stages: expected a map of stage name to stage, got a sequence");
}

TEST(SweepFileErrorTest, UnknownFieldNamesItAndListsValidFields) {
  std::string text = kPipeline;
  text.replace(text.find("    seed: 0"), 11, "    sede: 0");
  EXPECT_EQ(ErrorOf(text), Where(text, "sede") +
                               ": collect.sede: unknown field 'sede' of CollectConfig (valid: "
                               "kind, after, priority, max_attempts, task, count, seed)");
  text = kPipeline;
  text.replace(text.find("size: 5"), 7, "sizes: 5");
  EXPECT_EQ(ErrorOf(text), Where(text, "sizes") +
                               ": collect.task.maze.sizes: unknown field 'sizes' of MazeConfig "
                               "(valid: size, episode_steps, strict_collision, kill_after_steps, "
                               "action_noise, max_step)");
}

TEST(SweepFileErrorTest, WrongTypes) {
  std::string text = kPipeline;
  text.replace(text.find("count: 50"), 9, "count: fifty");
  EXPECT_EQ(ErrorOf(text), Where(text, "fifty") +
                               ": collect.count: expected an integer in [-2147483648, "
                               "2147483647], got 'fifty'");
  text = kPipeline;
  text.replace(text.find("count: 50"), 9, "count: \"50\"");
  EXPECT_THAT(ErrorOf(text), HasSubstr(Where(text, "\"50\"") +
                                       ": collect.count: expected an "
                                       "integer in [-2147483648, 2147483647], got the string"));
  text = kPipeline;
  text.replace(text.find("count: 50"), 9, "count: 2.5");
  EXPECT_THAT(ErrorOf(text),
              HasSubstr(Where(text, "2.5") + ": collect.count: expected an integer"));
  text = kPipeline;
  text.replace(text.find("count: 50"), 9, "count: 3000000000");
  EXPECT_EQ(ErrorOf(text), Where(text, "3000000000") +
                               ": collect.count: must be in [-2147483648, 2147483647], got "
                               "3000000000");
  text = kPipeline;
  text.replace(text.find("seed: 0"), 7, "seed: -1");
  EXPECT_EQ(ErrorOf(text),
            Where(text, "-1") + ": collect.seed: expected a non-negative integer, got '-1'");
  text = kPipeline;
  text.replace(text.find("size: 5"), 7, "strict_collision: yes");
  EXPECT_EQ(ErrorOf(text), Where(text, "yes") +
                               ": collect.task.maze.strict_collision: expected true or false, "
                               "got 'yes'");
  text = kPipeline;
  text.replace(text.find("{kind: maze, maze: {size: 5}}"), 29, "maze");
  EXPECT_EQ(ErrorOf(text), Where(text, "maze\n") +
                               ": collect.task: expected a map of TaskConfig fields, got a "
                               "scalar");
  text = kPipeline;
  text.replace(text.find("steps: 3000"), 11, "steps: [3000]");
  EXPECT_EQ(ErrorOf(text), Where(text, "[3000]") +
                               ": train.train.steps: expected an integer in [-2147483648, "
                               "2147483647], got a sequence");
}

TEST(SweepFileErrorTest, OutOfRangeParameterValueReportsTheParameterLine) {
  const std::string text = std::string(kPipeline) + R"(parameters:
  train.model.eqnet.depth: {values: [8, -3]}
)";
  EXPECT_EQ(ErrorOf(text), Where(text, "-3]") +
                               ": train.model.eqnet.depth: must be in [0, 1000], got -3 (trial 1)");
  // A map value keeps its lines too, even though each trial works on a clone.
  const std::string map = std::string(kPipeline) + R"(parameters:
  train.model.eqnet:
    value:
      channels: 64
      depth: 5000
)";
  EXPECT_EQ(ErrorOf(map),
            Where(map, "5000") + ": train.model.eqnet.depth: must be in [0, 1000], got 5000");
  const std::string drawn = std::string(kPipeline) + R"(parameters:
  train.train.steps: {distribution: uniform, min: 1, max: 5}
random: {seed: 3}
)";
  EXPECT_THAT(ErrorOf(drawn), HasSubstr(Where(drawn, "train.train.steps") +
                                        ": train.train.steps: expected an integer"));
}

TEST(SweepFileErrorTest, SweptStageSettingOutOfRangeReportsTheParameterLine) {
  const std::string text = std::string(kPipeline) + R"(parameters:
  train.max_attempts: {values: [3, 500]}
)";
  EXPECT_EQ(ErrorOf(text),
            Where(text, "500") + ": train.max_attempts: must be in [0, 100] (trial 1)");
  std::string fixed = kPipeline;
  fixed.replace(fixed.find("    after: [collect]\n"), 21,
                "    after: [collect]\n    priority: 2000\n");
  EXPECT_EQ(ErrorOf(fixed), Where(fixed, "2000") + ": train.priority: must be in [-1000, 1000]");
}

TEST(SweepFileErrorTest, NegativeCountIsCaughtByTheValidator) {
  std::string text = kPipeline;
  text.replace(text.find("count: 50"), 9, "count: -5");
  EXPECT_EQ(ErrorOf(text), Where(text, "-5") + ": collect.count: must be in [1, 1000000], got -5");
}

TEST(SweepFileErrorTest, MissingFieldReportsTheStageLine) {
  std::string text = kPipeline;
  text.replace(text.find("architecture: eqnet, "), 21, "");
  EXPECT_EQ(ErrorOf(text),
            Where(text, "train:\n") + ": train.model.architecture: required (eqnet, unet, dit)");
}

TEST(SweepFileErrorTest, StageKinds) {
  std::string text = kPipeline;
  text.replace(text.find("kind: sample"), 12, "kind: evaluate");
  EXPECT_EQ(ErrorOf(text), Where(text, "evaluate") +
                               ": sample.kind: unknown stage kind 'evaluate' (valid: collect, "
                               "train, sample, analyze, probe)");
  text = kPipeline;
  text.replace(text.find("kind: sample, "), 14, "");
  EXPECT_EQ(ErrorOf(text), Where(text, "sample:") +
                               ": sample.kind: required (collect, train, sample, analyze, probe)");
}

TEST(SweepFileErrorTest, AfterMustNameAnEarlierStage) {
  std::string text = kPipeline;
  text.replace(text.find("after: train"), 12, "after: trian");
  EXPECT_EQ(ErrorOf(text), Where(text, "trian") +
                               ": sample.after: 'trian' is not an earlier stage (earlier: "
                               "collect, train)");
  text = kPipeline;
  text.replace(text.find("after: [collect]"), 16, "after: [sample]");
  EXPECT_EQ(ErrorOf(text), Where(text, "sample]") +
                               ": train.after: 'sample' comes later; a stage can only depend on "
                               "earlier stages");
}

TEST(SweepFileErrorTest, TrainWithoutCollect) {
  std::string text = kPipeline;
  text.replace(text.find("    after: [collect]\n"), 21, "");
  EXPECT_EQ(ErrorOf(text),
            Where(text, "train:\n") + ": train.after: a train stage needs a collect stage");
  text = "name: t\nstages:\n  sample: {kind: sample, count: 1}\n";
  EXPECT_EQ(ErrorOf(text), "t.yaml:3:3: sample.after: this stage needs a train stage");
}

TEST(SweepFileErrorTest, BadParameterPaths) {
  std::string text = std::string(kPipeline) + "parameters:\n  trian.train.steps: {values: [1]}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "trian") +
                               ": trian.train.steps: no stage named 'trian' (stages: collect, "
                               "train, sample)");
  text = std::string(kPipeline) + "parameters:\n  train.model.eqnet.width: {values: [1]}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "train.model.eqnet.width") +
                               ": train.model.eqnet.width: unknown field 'width' of EqNetConfig "
                               "(valid: channels, depth, kernel_expansion_rate, base_kernel, "
                               "padding, positional_encoding, fourier_features)");
  text = std::string(kPipeline) + "parameters:\n  collect.count.x: {values: [1]}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "collect.count.x") +
                               ": collect.count.x: 'count' is not a message, so it has no field "
                               "'x'");
  text = std::string(kPipeline) + "parameters:\n  collect.kind: {values: [train]}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "collect.kind") +
                               ": collect.kind: a stage's kind and after cannot be swept");
  text = std::string(kPipeline) +
         "parameters:\n  collect.seed: {values: [1]}\nzip:\n"
         "  - collect.seed: [2]\n";
  EXPECT_EQ(ErrorOf(text),
            Where(text, "collect.seed: [2]") + ": collect.seed: set twice in parameters or zip");
  text = std::string(kPipeline) + "parameters:\n  collect.seed: {vals: [1]}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "vals") +
                               ": collect.seed: unknown key 'vals' (valid: values, value, "
                               "distribution, min, max)");
  text = std::string(kPipeline) + "parameters:\n  collect.seed: {values: []}\n";
  EXPECT_EQ(ErrorOf(text),
            Where(text, "values") + ": collect.seed: values: expected a non-empty list");
}

TEST(SweepFileErrorTest, TooManyTrialsAreRefusedBeforeExpansion) {
  std::string list = "[0";
  for (int i = 1; i < 100; ++i) absl::StrAppend(&list, ", ", i);
  list += "]";
  const std::string text =
      std::string(kPipeline) + "parameters:\n  collect.seed: {values: " + list +
      "}\n  sample.seed: {values: " + list + "}\n  train.train.seed: {values: " + list + "}\n";
  EXPECT_EQ(ErrorOf(text), Where(text, "parameters:") +
                               ": parameters: the sweep expands to 1e+06 trials, more than the "
                               "limit of 100000");
}

TEST(SweepFileErrorTest, StageNamesAreIdentifiers) {
  const std::string text = "name: t\nstages:\n  a.b: {kind: probe}\n";
  EXPECT_THAT(ErrorOf(text),
              HasSubstr("t.yaml:3:3: stages: stage name 'a.b' is not an identifier"));
}

TEST(SweepFileErrorTest, UnreadableFile) {
  const absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile("/nonexistent/sweep.yaml");
  ASSERT_FALSE(spec.ok());
  EXPECT_EQ(spec.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(spec.status().message(), HasSubstr("/nonexistent/sweep.yaml"));
}

}  // namespace
}  // namespace stitchlab
