#include "server/dashboard_cache.h"

#include <chrono>
#include <thread>

#include "gtest/gtest.h"
#include "server/dashboard_reader.h"
#include "server/scheduler.h"
#include "testing/sweeps.h"
#include "testing/temp_dir.h"

namespace stitchlab::server {
namespace {

// The cache over a real database, scheduler and catalog: a sweep of four probe jobs.
class DashboardCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = *storage::Database::Open(dir_.File("d.db"));
    scheduler_ = std::make_unique<Scheduler>(db_.get(), &clock_);
    catalog_ = std::make_unique<Catalog>(db_.get());
    reader_ = std::make_unique<CatalogStudyReader>(catalog_.get(), db_.get());
    cache_ = std::make_unique<DashboardCache>(catalog_.get(), scheduler_.get(), reader_.get());
    v1::SweepSpec spec = testing::SeededProbeSweep("cached", 4);
    ASSERT_TRUE(scheduler_->Submit(spec).ok());
    worker_ = *scheduler_->RegisterWorker(v1::RegisterRequest());
  }
  void FinishOne() {
    auto leased = *scheduler_->Lease(worker_, {});
    ASSERT_TRUE(leased.has_value());
    v1::JobResult result;
    (*result.mutable_values())["completion"] = 1;
    ASSERT_TRUE(
        scheduler_->Complete(leased->job().id(), leased->job().lease().token(), {}, result).ok());
  }
  // GetSweep until its results are not stale (the background refresh is done), or 10 s.
  std::shared_ptr<const DashboardCache::Sweep> AwaitFresh() {
    for (int i = 0; i < 1000; ++i) {
      auto sweep = cache_->GetSweep("cached");
      EXPECT_TRUE(sweep.ok()) << sweep.status();
      if (!sweep.ok()) return nullptr;
      if ((*sweep)->results != nullptr && !(*sweep)->stale) return *sweep;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "the results were never refreshed";
    return nullptr;
  }

  testing::TempDir dir_;
  FakeClock clock_;
  std::unique_ptr<storage::Database> db_;
  std::unique_ptr<Scheduler> scheduler_;
  std::unique_ptr<Catalog> catalog_;
  std::unique_ptr<CatalogStudyReader> reader_;
  std::unique_ptr<DashboardCache> cache_;
  std::string worker_;
};

TEST_F(DashboardCacheTest, AFirstViewHasCountsAndTheResultsFollowOffTheRequest) {
  FinishOne();
  auto first = cache_->GetSweep("cached");
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ((*first)->status.sweep().counts().succeeded(), 1);
  EXPECT_EQ((*first)->results, nullptr);  // not read on this request
  auto fresh = AwaitFresh();
  ASSERT_NE(fresh, nullptr);
  EXPECT_EQ(fresh->results->finished, "1/0/0");
  ASSERT_EQ(fresh->results->rows.size(), 1u);
  EXPECT_EQ(fresh->results->rows[0].values().at("completion"), 1);
  ASSERT_TRUE(fresh->results->report.ok());
  EXPECT_EQ((*fresh->results->report)->run.trials, 1);
}

TEST_F(DashboardCacheTest, WaitingComputesTheResultsOnTheRequest) {
  FinishOne();
  auto sweep = cache_->GetSweep("cached", /*wait=*/true);
  ASSERT_TRUE(sweep.ok()) << sweep.status();
  ASSERT_NE((*sweep)->results, nullptr);
  EXPECT_FALSE((*sweep)->stale);
  EXPECT_EQ((*sweep)->results->rows.size(), 1u);
}

TEST_F(DashboardCacheTest, AFinishedJobServesTheOldResultsMarkedStaleUntilRefreshed) {
  FinishOne();
  ASSERT_NE(AwaitFresh(), nullptr);
  FinishOne();
  auto stale = cache_->GetSweep("cached");
  ASSERT_TRUE(stale.ok());
  EXPECT_EQ((*stale)->status.sweep().counts().succeeded(), 2);  // counts are current
  // The results are the earlier ones until the refresh lands (it may have already).
  if ((*stale)->stale) {
    EXPECT_EQ((*stale)->results->finished, "1/0/0");
    EXPECT_EQ((*stale)->results->rows.size(), 1u);
  }
  auto fresh = AwaitFresh();
  ASSERT_NE(fresh, nullptr);
  EXPECT_EQ(fresh->results->finished, "2/0/0");
  EXPECT_EQ(fresh->results->rows.size(), 2u);
  // A change that finishes nothing (a lease) keeps the results and moves the counts.
  ASSERT_TRUE(scheduler_->Lease(worker_, {})->has_value());
  auto leased = cache_->GetSweep("cached");
  ASSERT_TRUE(leased.ok());
  EXPECT_EQ((*leased)->status.sweep().counts().leased(), 1);
  EXPECT_FALSE((*leased)->stale);
  EXPECT_EQ((*leased)->results, fresh->results);
}

}  // namespace
}  // namespace stitchlab::server
