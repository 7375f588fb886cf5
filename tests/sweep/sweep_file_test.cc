#include "sweep/sweep_file.h"

#include <set>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "proto/job_key.h"
#include "testing/sweep_text.h"

namespace stitchlab {
namespace {

using ::google::protobuf::util::MessageDifferencer;
using sweep_text::ErrorOf;
using sweep_text::kPipeline;
using sweep_text::Parse;
using sweep_text::PipelineWith;
using sweep_text::Where;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::UnorderedElementsAre;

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
  std::string text = PipelineWith("architecture: eqnet", "architecture: resnet");
  EXPECT_EQ(ErrorOf(text), Where(text, "resnet") +
                               ": train.model.architecture: unknown Architecture 'resnet' "
                               "(valid: eqnet, unet, dit, chi_unet)");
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

}  // namespace
}  // namespace stitchlab
