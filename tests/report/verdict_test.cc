#include "report/verdict.h"

#include <array>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace stitchlab::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A group of one trial per (completion, novelty, novel-and-complete) triple, as sample results.
TrialGroup Group(const std::string& label, std::vector<std::array<double, 3>> seeds) {
  TrialGroup group{label, {}, {}};
  for (const auto& [completion, novelty, both] : seeds) {
    TrialRun trial;
    StageRun& sample = trial.stages[v1::JOB_KIND_SAMPLE];
    sample.state = v1::JOB_STATE_SUCCEEDED;
    sample.values = {{"completion_rate", completion},
                     {"novelty_rate", novelty},
                     {"novel_and_complete_rate", both}};
    group.trials.push_back(trial);
  }
  return group;
}

TEST(VerdictTest, ComposingBesideMemorizingIsThePapersContrast) {
  SweepRun run;
  run.groups = {Group("eqnet", {{0.59, 0.53, 0.365}}), Group("unet", {{0.92, 0.005, 0.005}})};
  const std::vector<GroupVerdict> verdicts = Verdicts(run);
  ASSERT_EQ(verdicts.size(), 2u);
  EXPECT_EQ(verdicts[0].behaviour, Behaviour::kComposed);
  EXPECT_EQ(verdicts[1].behaviour, Behaviour::kMemorized);
  const std::string text = VerdictText(verdicts);
  EXPECT_THAT(text, HasSubstr("eqnet composed: 59.0 % of its plans complete, 53.0 % novel, "
                              "36.5 % novel and complete (1 seed)"));
  EXPECT_THAT(text, HasSubstr("unet memorized: 92.0 % of its plans complete, 0.5 % novel"));
  EXPECT_THAT(text, HasSubstr("shows the paper's contrast: eqnet composed"));
}

TEST(VerdictTest, TheTextSaysPlainlyWhenTheContrastDidNotAppear) {
  SweepRun run;
  // Means over seeds decide: 0.2 and 0.26 average below the composing threshold.
  run.groups = {Group("eqnet", {{0.3, 0.8, 0.2}, {0.35, 0.8, 0.26}}),
                Group("unet", {{0.175, 0.0, 0.0}})};
  const std::vector<GroupVerdict> verdicts = Verdicts(run);
  EXPECT_EQ(verdicts[0].behaviour, Behaviour::kNotGrounded);
  EXPECT_EQ(verdicts[0].seeds, 2);
  EXPECT_DOUBLE_EQ(verdicts[0].novel_and_complete, 0.23);
  EXPECT_EQ(verdicts[1].behaviour, Behaviour::kNotGrounded);
  const std::string text = VerdictText(verdicts);
  EXPECT_THAT(text, HasSubstr("eqnet is not grounded yet"));
  EXPECT_THAT(text, HasSubstr("does not show the paper's contrast: no configuration composed"));
  EXPECT_THAT(text, Not(HasSubstr("shows the paper's contrast:")));

  run.groups = {Group("eqnet", {{0.6, 0.6, 0.4}}), Group("unet", {{0.6, 0.02, 0.01}})};
  const std::vector<GroupVerdict> half = Verdicts(run);
  EXPECT_EQ(half[1].behaviour, Behaviour::kBetween);  // grounded, but not 80 % complete
  EXPECT_THAT(VerdictText(half), HasSubstr("no configuration memorized"));
}

TEST(VerdictTest, AGroupWithoutPlansSaysNothingWasMeasured) {
  SweepRun run;
  run.groups = {Group("dit", {})};
  const std::vector<GroupVerdict> verdicts = Verdicts(run);
  EXPECT_EQ(verdicts[0].behaviour, Behaviour::kNoPlans);
  EXPECT_THAT(VerdictText(verdicts), HasSubstr("dit: no sample job succeeded"));
}

}  // namespace
}  // namespace stitchlab::report
