#include "report/sweep_run.h"

#include "gtest/gtest.h"

namespace stitchlab::report {
namespace {

TEST(ReportDataTest, SeedsAndSchedulingParametersNeitherGroupNorLabel) {
  EXPECT_TRUE(IsSeedParameter("train.train.seed"));
  EXPECT_TRUE(IsSchedulingParameter("train.priority"));
  EXPECT_TRUE(IsSchedulingParameter("sample.max_attempts"));
  EXPECT_FALSE(IsSchedulingParameter("priority"));
  EXPECT_FALSE(IsSchedulingParameter("train.train.priority"));  // a config field, not the stage's.
  EXPECT_FALSE(IsSchedulingParameter("sample.temperature"));
  const std::map<std::string, std::string> params = {
      {"train.model", "{architecture: eqnet, eqnet: {channels: 64}}"},
      {"train.priority", "10"},
      {"train.train.seed", "2"},
      {"sample.temperature", "0.5"}};
  EXPECT_EQ(GroupLabel(params), "temperature=0.5, eqnet");
}

TEST(ReportDataTest, GroupsThatDifferOnlyInsideTheirModelMapGetDistinctLabels) {
  const std::string plain = "{architecture: eqnet, eqnet: {channels: 64, depth: 6}}";
  const std::string fourier =
      "{architecture: eqnet, eqnet: {channels: 64, depth: 6, fourier_features: 8}}";
  const std::string unet = "{architecture: unet, unet: {model_dim: 16}}";
  std::vector<TrialGroup> groups;
  for (const std::string& model : {plain, fourier, unet}) {
    const std::map<std::string, std::string> params = {{"train.model", model}};
    groups.push_back(TrialGroup{GroupLabel(params), params, {}});
  }
  ASSERT_EQ(groups[0].label, groups[1].label);
  DistinguishGroupLabels(groups);
  EXPECT_EQ(groups[0].label, "eqnet");
  EXPECT_EQ(groups[1].label, "eqnet, fourier_features=8");
  EXPECT_EQ(groups[2].label, "unet");
}

}  // namespace
}  // namespace stitchlab::report
