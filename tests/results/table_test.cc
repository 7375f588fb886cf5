#include "results/table.h"

#include "gtest/gtest.h"

namespace stitchlab {
namespace {

TEST(TableTest, RendersAlignedTextCsvAndTypedJson) {
  Table table({"name", "value"});
  table.AddRow({"eqnet", "0.75"});
  table.AddRow({"u,net \"x\"", "12"});
  EXPECT_EQ(table.Text(), "name       value\neqnet      0.75\nu,net \"x\"  12\n");
  EXPECT_EQ(table.Csv(), "name,value\neqnet,0.75\n\"u,net \"\"x\"\"\",12\n");
  EXPECT_EQ(table.Json(),
            "[\n {\"name\": \"eqnet\", \"value\": 0.75},\n {\"name\": \"u,net \\\"x\\\"\", "
            "\"value\": 12}\n]\n");
}

TEST(TableTest, FormatNumberTrimsTrailingZeros) {
  EXPECT_EQ(FormatNumber(0.5), "0.5");
  EXPECT_EQ(FormatNumber(3), "3");
  EXPECT_EQ(FormatNumber(0.123456), "0.1235");
  EXPECT_EQ(FormatNumber(-0.00001), "0");
}

}  // namespace
}  // namespace stitchlab
