// Sweep files that must be refused: each error names the file, the line and column, and the
// field, so that a researcher can find the mistake without reading the parser.

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "sweep/sweep_file.h"
#include "testing/sweep_text.h"

namespace stitchlab {
namespace {

using sweep_text::ErrorOf;
using sweep_text::kPipeline;
using sweep_text::PipelineWith;
using sweep_text::Where;
using ::testing::HasSubstr;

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
  std::string text = PipelineWith("    seed: 0", "    sede: 0");
  EXPECT_EQ(ErrorOf(text), Where(text, "sede") +
                               ": collect.sede: unknown field 'sede' of CollectConfig (valid: "
                               "kind, after, priority, max_attempts, task, count, seed)");
  text = PipelineWith("size: 5", "sizes: 5");
  EXPECT_EQ(ErrorOf(text), Where(text, "sizes") +
                               ": collect.task.maze.sizes: unknown field 'sizes' of MazeConfig "
                               "(valid: size, episode_steps, strict_collision, kill_after_steps, "
                               "action_noise, max_step)");
}

TEST(SweepFileErrorTest, WrongTypes) {
  std::string text = PipelineWith("count: 50", "count: fifty");
  EXPECT_EQ(ErrorOf(text), Where(text, "fifty") +
                               ": collect.count: expected an integer in [-2147483648, "
                               "2147483647], got 'fifty'");
  text = PipelineWith("count: 50", "count: \"50\"");
  EXPECT_THAT(ErrorOf(text), HasSubstr(Where(text, "\"50\"") +
                                       ": collect.count: expected an "
                                       "integer in [-2147483648, 2147483647], got the string"));
  text = PipelineWith("count: 50", "count: 2.5");
  EXPECT_THAT(ErrorOf(text),
              HasSubstr(Where(text, "2.5") + ": collect.count: expected an integer"));
  text = PipelineWith("count: 50", "count: 3000000000");
  EXPECT_EQ(ErrorOf(text), Where(text, "3000000000") +
                               ": collect.count: must be in [-2147483648, 2147483647], got "
                               "3000000000");
  text = PipelineWith("seed: 0", "seed: -1");
  EXPECT_EQ(ErrorOf(text),
            Where(text, "-1") + ": collect.seed: expected a non-negative integer, got '-1'");
  text = PipelineWith("size: 5", "strict_collision: yes");
  EXPECT_EQ(ErrorOf(text), Where(text, "yes") +
                               ": collect.task.maze.strict_collision: expected true or false, "
                               "got 'yes'");
  text = PipelineWith("{kind: maze, maze: {size: 5}}", "maze");
  EXPECT_EQ(ErrorOf(text), Where(text, "maze\n") +
                               ": collect.task: expected a map of TaskConfig fields, got a "
                               "scalar");
  text = PipelineWith("steps: 3000", "steps: [3000]");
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
  std::string text = PipelineWith("count: 50", "count: -5");
  EXPECT_EQ(ErrorOf(text), Where(text, "-5") + ": collect.count: must be in [1, 1000000], got -5");
}

TEST(SweepFileErrorTest, MissingFieldReportsTheStageLine) {
  std::string text = PipelineWith("architecture: eqnet, ", "");
  EXPECT_EQ(ErrorOf(text), Where(text, "train:\n") +
                               ": train.model.architecture: required (eqnet, unet, dit, chi_unet)");
}

TEST(SweepFileErrorTest, StageKinds) {
  std::string text = PipelineWith("kind: sample", "kind: evaluate");
  EXPECT_EQ(ErrorOf(text), Where(text, "evaluate") +
                               ": sample.kind: unknown stage kind 'evaluate' (valid: collect, "
                               "train, sample, analyze, probe)");
  text = PipelineWith("kind: sample, ", "");
  EXPECT_EQ(ErrorOf(text), Where(text, "sample:") +
                               ": sample.kind: required (collect, train, sample, analyze, probe)");
}

TEST(SweepFileErrorTest, AfterMustNameAnEarlierStage) {
  std::string text = PipelineWith("after: train", "after: trian");
  EXPECT_EQ(ErrorOf(text), Where(text, "trian") +
                               ": sample.after: 'trian' is not an earlier stage (earlier: "
                               "collect, train)");
  text = PipelineWith("after: [collect]", "after: [sample]");
  EXPECT_EQ(ErrorOf(text), Where(text, "sample]") +
                               ": train.after: 'sample' comes later; a stage can only depend on "
                               "earlier stages");
}

TEST(SweepFileErrorTest, TrainWithoutCollect) {
  std::string text = PipelineWith("    after: [collect]\n", "");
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
