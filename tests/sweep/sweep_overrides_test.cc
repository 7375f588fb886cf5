#include "sweep/sweep_overrides.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "sweep/sweep_file.h"
#include "testing/sweep_text.h"

namespace stitchlab {
namespace {

using ::google::protobuf::util::MessageDifferencer;
using sweep_text::kPipeline;
using sweep_text::Parse;
using sweep_text::PipelineWith;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

absl::StatusOr<v1::SweepSpec> ParseWith(const std::string& text,
                                        const std::vector<std::string>& set) {
  absl::StatusOr<std::vector<SweepOverride>> overrides = ParseOverrides(set);
  if (!overrides.ok()) return overrides.status();
  return ParseSweepText(text, "t.yaml", *overrides);
}

std::string ErrorWith(const std::string& text, const std::vector<std::string>& set) {
  absl::StatusOr<v1::SweepSpec> spec = ParseWith(text, set);
  EXPECT_FALSE(spec.ok());
  return spec.ok() ? "" : std::string(spec.status().message());
}

TEST(SweepOverridesTest, AnOverrideEqualsTheEditedFileAndIsRecorded) {
  absl::StatusOr<v1::SweepSpec> overridden = ParseWith(
      kPipeline, {"train.train.steps=20000", "train.model.eqnet.channels=128", "name=longer"});
  ASSERT_TRUE(overridden.ok()) << overridden.status();
  std::string text = PipelineWith("train: {steps: 3000}", "train: {steps: 20000}");
  text.replace(text.find("channels: 64"), 12, "channels: 128");
  text.replace(0, 7, "name: longer");
  const v1::SweepSpec expected = Parse(text);
  ASSERT_EQ(overridden->trials_size(), 1);
  EXPECT_TRUE(MessageDifferencer::Equals(overridden->trials(0), expected.trials(0)));
  EXPECT_EQ(overridden->name(), "longer");
  // The stored text is the file's own; the overrides say how to get the trials from it.
  EXPECT_EQ(overridden->source(), kPipeline);
  EXPECT_THAT(
      overridden->overrides(),
      ElementsAre("train.train.steps=20000", "train.model.eqnet.channels=128", "name=longer"));
}

TEST(SweepOverridesTest, FieldsTheFileLeavesAtTheirDefaultsCanBeSet) {
  absl::StatusOr<v1::SweepSpec> spec = ParseWith(
      kPipeline,
      {"train.train.grad_clip=1.0", "train.diffusion.prediction=clean", "sample.steps=500"});
  ASSERT_TRUE(spec.ok()) << spec.status();
  const v1::TrialSpec& trial = spec->trials(0);
  EXPECT_DOUBLE_EQ(trial.stages(1).spec().train().train().grad_clip(), 1.0);
  EXPECT_EQ(trial.stages(1).spec().train().diffusion().prediction(), v1::PREDICTION_TARGET_CLEAN);
  EXPECT_EQ(trial.stages(2).spec().sample().sample().steps(), 500);
}

TEST(SweepOverridesTest, AParameterAxisIsReplacedWhole) {
  const std::string text =
      std::string(kPipeline) + "parameters:\n  train.train.seed: {values: [0, 1, 2]}\n";
  absl::StatusOr<v1::SweepSpec> spec =
      ParseWith(text, {"parameters.train.train.seed={values: [5]}"});
  ASSERT_TRUE(spec.ok()) << spec.status();
  ASSERT_EQ(spec->trials_size(), 1);
  EXPECT_EQ(spec->trials(0).params().at("train.train.seed"), "5");
  // Setting the swept field itself would be shadowed by the axis: refused, with the way out.
  EXPECT_THAT(ErrorWith(text, {"train.train=4"}), HasSubstr("parameters sweeps train.train.seed"));
  const std::string zipped =
      std::string(kPipeline) +
      "zip:\n  - train.model: [{architecture: eqnet}, {architecture: unet}]\n";
  EXPECT_THAT(ErrorWith(zipped, {"train.model.eqnet.depth=3"}),
              HasSubstr("a zip group sweeps train.model"));
  EXPECT_THAT(ErrorWith(text, {"train.train.seed=4"}),
              HasSubstr("--set train.train.seed=4: parameters sweeps train.train.seed; set "
                        "parameters.train.train.seed=VALUE"));
}

TEST(SweepOverridesTest, BadOverridesNameTheArgumentOrTheField) {
  EXPECT_THAT(ErrorWith(kPipeline, {"train.train.steps"}),
              HasSubstr("--set train.train.steps: expected PATH=VALUE"));
  EXPECT_THAT(ErrorWith(kPipeline, {"train..steps=3"}), HasSubstr("empty component"));
  EXPECT_THAT(ErrorWith(kPipeline, {"train.train.steps="}), HasSubstr("VALUE is empty"));
  EXPECT_THAT(ErrorWith(kPipeline, {"train.train.steps=[1"}), HasSubstr("VALUE is not YAML"));
  EXPECT_THAT(ErrorWith(kPipeline, {"trian.train.steps=3"}),
              HasSubstr("no stage 'trian' (stages: collect, train, sample)"));
  EXPECT_THAT(ErrorWith(kPipeline, {"train.train.steps.more=3"}),
              HasSubstr("train.train.steps is a value, not a map of fields"));
  // The value is checked as the file's own would be, by field, without a line of the file.
  EXPECT_THAT(ErrorWith(kPipeline, {"train.train.steps=-3"}),
              HasSubstr("t.yaml: train.train.steps: must be"));
  EXPECT_THAT(ErrorWith(kPipeline, {"train.train.stepz=3"}), HasSubstr("stepz"));
}

}  // namespace
}  // namespace stitchlab
