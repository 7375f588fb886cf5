#include "results/result_filter.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace stitchlab {
namespace {

using ::testing::HasSubstr;

v1::ResultRow Row(const std::string& arch, double completion, int trial) {
  v1::ResultRow row;
  (*row.mutable_params())["train.model.architecture"] = arch;
  (*row.mutable_values())["completion"] = completion;
  row.set_trial_index(trial);
  row.set_stage("sample");
  return row;
}

TEST(ResultFilterTest, ClausesCompareNumbersNumericallyAndTextAsText) {
  auto filter = ResultFilter::Parse("train.model.architecture==eqnet and completion>=0.9");
  ASSERT_TRUE(filter.ok()) << filter.status();
  EXPECT_TRUE(filter->Matches(Row("eqnet", 0.95, 0)));
  EXPECT_FALSE(filter->Matches(Row("eqnet", 0.5, 0)));
  EXPECT_FALSE(filter->Matches(Row("unet", 0.95, 0)));
  // 10 > 9 numerically although "10" < "9" as text.
  auto numeric = ResultFilter::Parse("trial>9");
  ASSERT_TRUE(numeric.ok());
  EXPECT_TRUE(numeric->Matches(Row("x", 0, 10)));
  // A row without the key does not match.
  auto missing = ResultFilter::Parse("novelty<1");
  ASSERT_TRUE(missing.ok());
  EXPECT_FALSE(missing->Matches(Row("x", 0, 0)));
}

TEST(ResultFilterTest, MalformedClauseIsAnErrorNamingIt) {
  auto filter = ResultFilter::Parse("completion 0.5");
  ASSERT_FALSE(filter.ok());
  EXPECT_THAT(std::string(filter.status().message()), HasSubstr("'completion 0.5'"));
  EXPECT_FALSE(ResultFilter::Parse("completion>").ok());
}

TEST(ResultFilterTest, OrderRowsNumericallyDescendingWithMissingLast) {
  std::vector<v1::ResultRow> rows = {Row("a", 0.2, 0), Row("b", 0.9, 1), Row("c", 0.5, 2)};
  v1::ResultRow bare;
  bare.set_trial_index(3);
  rows.push_back(bare);
  OrderRows(rows, "-completion");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].trial_index(), 1);
  EXPECT_EQ(rows[1].trial_index(), 2);
  EXPECT_EQ(rows[2].trial_index(), 0);
  EXPECT_EQ(rows[3].trial_index(), 3);
}

}  // namespace
}  // namespace stitchlab
