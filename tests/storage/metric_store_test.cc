#include "storage/metric_store.h"

#include "gtest/gtest.h"
#include "testing/temp_dir.h"

namespace stitchlab::storage {
namespace {

v1::MetricPoint Point(const std::string& key, int64_t step, double value) {
  v1::MetricPoint p;
  p.set_key(key);
  p.set_step(step);
  p.set_value(value);
  return p;
}

TEST(MetricStoreTest, ResentBatchIsNoOpAndSeriesIsOrdered) {
  testing::TempDir dir;
  auto db = Database::Open(dir.File("m.db"));
  ASSERT_TRUE(db.ok());
  MetricStore metrics(db->get());
  const std::vector<v1::MetricPoint> batch = {Point("loss", 2, 0.5), Point("loss", 1, 0.9),
                                              Point("lr", 1, 2e-4)};
  auto first = (*db)->Transaction([&] { return metrics.Append("job", batch); });
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(*first, 3);
  // The same batch again (a lost reply, resent) and a changed value for a stored step.
  auto again = (*db)->Transaction([&] { return metrics.Append("job", batch); });
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, 0);
  ASSERT_TRUE(
      (*db)->Transaction([&] { return metrics.Append("job", {Point("loss", 1, 7)}); }).ok());
  auto loss = (*db)->Read([&] { return metrics.Series("job", "loss"); });
  ASSERT_TRUE(loss.ok());
  ASSERT_EQ(loss->size(), 2u);
  EXPECT_EQ((*loss)[0].step(), 1);
  EXPECT_DOUBLE_EQ((*loss)[0].value(), 0.9);
  EXPECT_EQ((*loss)[1].step(), 2);
  auto keys = (*db)->Read([&] { return metrics.Keys("job"); });
  ASSERT_TRUE(keys.ok());
  EXPECT_EQ(*keys, (std::vector<std::string>{"loss", "lr"}));
}

}  // namespace
}  // namespace stitchlab::storage
