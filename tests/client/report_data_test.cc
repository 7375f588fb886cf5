#include "client/report_data.h"

#include "gtest/gtest.h"

namespace stitchlab::client {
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

}  // namespace
}  // namespace stitchlab::client
