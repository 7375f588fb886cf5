#include "server/operator_metrics.h"

#include "absl/strings/numbers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/scheduler.h"
#include "testing/sweeps.h"
#include "testing/temp_dir.h"

namespace stitchlab::server {
namespace {

using ::testing::HasSubstr;

class OperatorMetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = storage::Database::Open(dir_.File("m.db"));
    ASSERT_TRUE(opened.ok()) << opened.status();
    db_ = *std::move(opened);
    options_.backoff_jitter = 0;
    options_.default_max_attempts = 2;
    scheduler_ = std::make_unique<Scheduler>(db_.get(), &clock_, options_);
    v1::RegisterRequest request;
    request.set_name("w");
    worker_ = *scheduler_->RegisterWorker(request);
  }

  v1::LeasedJob MustLease() {
    auto leased = scheduler_->Lease(worker_, {});
    EXPECT_TRUE(leased.ok() && leased->has_value());
    return leased->value_or(v1::LeasedJob());
  }

  std::string Render() {
    OperatorMetrics metrics(db_.get(), &clock_, options_.lease_ms);
    absl::StatusOr<std::string> text = metrics.Render();
    EXPECT_TRUE(text.ok()) << text.status();
    return text.value_or("");
  }

  testing::TempDir dir_;
  FakeClock clock_;
  SchedulerOptions options_;
  std::unique_ptr<storage::Database> db_;
  std::unique_ptr<Scheduler> scheduler_;
  std::string worker_;
};

TEST_F(OperatorMetricsTest, QueueCountersAndDurationsFollowTheJobs) {
  // Job a succeeds after 7 s; b loses its lease and runs again; c fails twice (attempts spent).
  ASSERT_TRUE(scheduler_->Submit(testing::Sweep("a", {testing::ProbeStage("a", 1)})).ok());
  std::string text = Render();
  EXPECT_THAT(text, HasSubstr("stitchlab_jobs{state=\"ready\",kind=\"probe\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("stitchlab_jobs{state=\"leased\",kind=\"probe\"} 0\n"));
  EXPECT_THAT(text, HasSubstr("# TYPE stitchlab_job_duration_seconds histogram\n"));
  v1::LeasedJob a = MustLease();
  clock_.AdvanceMs(7000);
  ASSERT_TRUE(scheduler_->Complete(a.job().id(), a.job().lease().token(), {}, {}).ok());

  ASSERT_TRUE(scheduler_->Submit(testing::Sweep("b", {testing::ProbeStage("b", 2)})).ok());
  MustLease();
  clock_.AdvanceMs(options_.lease_ms + 1);
  ASSERT_EQ(*scheduler_->ReapExpiredLeases(), 1);
  clock_.AdvanceMs(options_.backoff_base_ms);
  EXPECT_EQ(MustLease().job().attempt(), 2);

  ASSERT_TRUE(scheduler_->Submit(testing::Sweep("c", {testing::ProbeStage("c", 3)})).ok());
  v1::LeasedJob c = MustLease();
  ASSERT_TRUE(*scheduler_->Fail(c.job().id(), c.job().lease().token(), "boom", false));
  clock_.AdvanceMs(options_.backoff_base_ms);
  c = MustLease();
  ASSERT_FALSE(*scheduler_->Fail(c.job().id(), c.job().lease().token(), "boom", false));

  text = Render();
  EXPECT_THAT(text, HasSubstr("stitchlab_jobs{state=\"succeeded\",kind=\"probe\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("stitchlab_jobs{state=\"failed\",kind=\"probe\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("stitchlab_jobs{state=\"leased\",kind=\"probe\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("stitchlab_lease_expirations_total 1\n"));
  // The expired lease and c's first "boom" went back to the queue; the second "boom" did not.
  EXPECT_THAT(text, HasSubstr("stitchlab_job_retries_total{kind=\"probe\"} 2\n"));
  EXPECT_THAT(text, HasSubstr("stitchlab_job_failures_total{kind=\"probe\"} 1\n"));
  EXPECT_THAT(text,
              HasSubstr("stitchlab_job_duration_seconds_bucket{kind=\"probe\",le=\"5\"} 0\n"));
  EXPECT_THAT(text,
              HasSubstr("stitchlab_job_duration_seconds_bucket{kind=\"probe\",le=\"15\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("stitchlab_job_duration_seconds_sum{kind=\"probe\"} 7.000\n"));
  EXPECT_THAT(text, HasSubstr("stitchlab_job_duration_seconds_count{kind=\"probe\"} 1\n"));
  EXPECT_THAT(text, HasSubstr("stitchlab_workers{status=\"live\"} 1\n"));

  // The worker falls silent for three leases: stale.
  clock_.AdvanceMs(3 * options_.lease_ms + 1);
  EXPECT_THAT(Render(), HasSubstr("stitchlab_workers{status=\"stale\"} 1\n"));
}

TEST_F(OperatorMetricsTest, EveryLineIsACommentOrANameWithANumber) {
  ASSERT_TRUE(scheduler_->Submit(testing::Sweep("ops", {testing::ProbeStage("a", 1)})).ok());
  const std::string text = Render();
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  size_t start = 0;
  int samples = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    if (line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) continue;
    ASSERT_EQ(line.rfind("stitchlab_", 0), 0u) << line;
    const size_t space = line.rfind(' ');
    ASSERT_NE(space, std::string::npos) << line;
    double value = 0;
    EXPECT_TRUE(absl::SimpleAtod(line.substr(space + 1), &value)) << line;
    ++samples;
  }
  EXPECT_GE(samples, 10);
}

}  // namespace
}  // namespace stitchlab::server
