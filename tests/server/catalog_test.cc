#include "server/catalog.h"

#include <algorithm>

#include "gtest/gtest.h"
#include "server/scheduler.h"
#include "storage/blob_store.h"
#include "testing/sweeps.h"
#include "testing/temp_dir.h"

namespace stitchlab::server {
namespace {

class CatalogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = *storage::Database::Open(dir_.File("c.db"));
    scheduler_ = std::make_unique<Scheduler>(db_.get(), &clock_);
    catalog_ = std::make_unique<Catalog>(db_.get());
    v1::RegisterRequest request;
    worker_ = *scheduler_->RegisterWorker(request);
  }
  // Reports `eta_seconds` left on a leased job.
  void HeartbeatEta(const v1::LeasedJob& leased, double eta_seconds) {
    v1::Progress progress;
    progress.set_eta_seconds(eta_seconds);
    ASSERT_TRUE(
        scheduler_->Heartbeat(worker_, leased.job().id(), leased.job().lease().token(), progress)
            .ok());
  }
  testing::TempDir dir_;
  FakeClock clock_;
  std::unique_ptr<storage::Database> db_;
  std::unique_ptr<Scheduler> scheduler_;
  std::unique_ptr<Catalog> catalog_;
  std::string worker_;
};

TEST_F(CatalogTest, StatusCountsJobsListsRunningOnesAndEstimatesTimeLeft) {
  v1::SweepSpec spec = testing::SeededProbeSweep("eta", 4);
  ASSERT_TRUE(scheduler_->Submit(spec).ok());
  auto first = *scheduler_->Lease(worker_, {});
  clock_.AdvanceMs(10'000);  // the first job takes 10 s.
  v1::JobResult result;
  (*result.mutable_values())["completion"] = 0.5;
  ASSERT_TRUE(
      scheduler_->Complete(first->job().id(), first->job().lease().token(), {}, result).ok());
  auto second = *scheduler_->Lease(worker_, {});
  HeartbeatEta(*second, 3);

  auto status = catalog_->Status("eta");
  ASSERT_TRUE(status.ok()) << status.status();
  EXPECT_EQ(status->sweep().counts().total(), 4);
  EXPECT_EQ(status->sweep().counts().succeeded(), 1);
  EXPECT_EQ(status->sweep().counts().leased(), 1);
  EXPECT_EQ(status->sweep().counts().ready(), 2);
  EXPECT_FALSE(status->sweep().done());
  ASSERT_EQ(status->active_jobs_size(), 1);
  EXPECT_EQ(status->active_jobs(0).id(), second->job().id());
  // 3 s left on the running job, plus 2 waiting jobs at the 10 s mean on 1 running slot.
  EXPECT_DOUBLE_EQ(status->eta_seconds(), 23.0);

  auto results = catalog_->Results("eta");
  ASSERT_TRUE(results.ok());
  ASSERT_EQ(results->rows_size(), 1);
  EXPECT_EQ(results->rows(0).job_id(), first->job().id());
  // The row carries the parameters of the trial whose job it is.
  EXPECT_EQ(results->rows(0).params().at("p.seed"),
            std::to_string(first->job().spec().probe().probe().seed()));
  EXPECT_DOUBLE_EQ(results->rows(0).values().at("completion"), 0.5);
}

// Waiting jobs are estimated at the mean run time of their own kind: a sweep's short jobs do
// not make its long ones look short, nor the other way round.
TEST_F(CatalogTest, EtaCountsEachWaitingJobAtTheRunTimeOfItsKind) {
  v1::StageSpec collect;
  collect.set_name("c");
  v1::CollectConfig* config = collect.mutable_spec()->mutable_collect()->mutable_collect();
  config->mutable_task()->set_kind(v1::TASK_KIND_MAZE);
  config->mutable_task()->mutable_maze()->set_size(5);
  config->set_count(1);
  v1::SweepSpec spec = testing::Sweep("kinds", {collect, testing::ProbeStage("p", 1, {"c"})}, 3);
  for (int t = 0; t < 3; ++t) {  // three collect jobs, each with its own probe after it.
    spec.mutable_trials(t)
        ->mutable_stages(0)
        ->mutable_spec()
        ->mutable_collect()
        ->mutable_collect()
        ->set_seed(t);
    spec.mutable_trials(t)
        ->mutable_stages(1)
        ->mutable_spec()
        ->mutable_probe()
        ->mutable_probe()
        ->set_seed(t + 1);
  }
  ASSERT_TRUE(scheduler_->Submit(spec).ok());
  auto run = [&](v1::JobKind kind, int64_t ms) {
    auto leased = *scheduler_->Lease(worker_, {kind});
    ASSERT_TRUE(leased.has_value());
    clock_.AdvanceMs(ms);
    ASSERT_TRUE(
        scheduler_->Complete(leased->job().id(), leased->job().lease().token(), {}, {}).ok());
  };
  run(v1::JOB_KIND_COLLECT, 1'000);  // collects take 1 s,
  run(v1::JOB_KIND_PROBE, 10'000);   // probes 10 s.
  auto running = *scheduler_->Lease(worker_, {v1::JOB_KIND_COLLECT});
  ASSERT_TRUE(running.has_value());
  HeartbeatEta(*running, 0.5);
  auto status = catalog_->Status("kinds");
  ASSERT_TRUE(status.ok()) << status.status();
  EXPECT_EQ(status->sweep().counts().leased(), 1);
  // 0.5 s left, one collect waiting at 1 s, two probes waiting (one blocked on the running
  // collect) at 10 s; a mean over all finished jobs (5.5 s) would say 17 s.
  EXPECT_DOUBLE_EQ(status->eta_seconds(), 0.5 + 1.0 + 2 * 10.0);
}

TEST_F(CatalogTest, ListingASweepsJobsReadsEachAsDescribeDoes) {
  // Two trials of a → b: parents, an output, a checkpoint; succeeded, leased, ready, pending.
  v1::SweepSpec spec =
      testing::Sweep("bulk", {testing::ProbeStage("a", 1), testing::ProbeStage("b", 2, {"a"})}, 2);
  spec.mutable_trials(1)
      ->mutable_stages(0)
      ->mutable_spec()
      ->mutable_probe()
      ->mutable_probe()
      ->set_seed(3);
  spec.mutable_trials(1)
      ->mutable_stages(1)
      ->mutable_spec()
      ->mutable_probe()
      ->mutable_probe()
      ->set_seed(4);
  ASSERT_TRUE(scheduler_->Submit(spec).ok());
  const std::string digest =
      db_->Transaction([&] { return storage::BlobStore(db_.get()).Put("out", "", 0); })->digest;
  auto first = *scheduler_->Lease(worker_, {});
  ASSERT_TRUE(first.has_value());
  ASSERT_TRUE(
      scheduler_->SaveCheckpoint(first->job().id(), first->job().lease().token(), 5, digest).ok());
  ASSERT_TRUE(
      scheduler_->Complete(first->job().id(), first->job().lease().token(), {{"model", digest}}, {})
          .ok());
  auto second = *scheduler_->Lease(worker_, {});  // stays leased
  ASSERT_TRUE(second.has_value());
  ASSERT_TRUE(scheduler_->Submit(testing::Sweep("other", {testing::ProbeStage("x", 9)})).ok());

  v1::ListJobsRequest request;
  request.mutable_sweep()->set_ref("bulk");
  request.set_limit(100);
  auto listed = catalog_->ListJobs(request);
  ASSERT_TRUE(listed.ok()) << listed.status();
  ASSERT_EQ(listed->jobs_size(), 4);  // not the other sweep's job
  int with_parents = 0;
  for (const v1::Job& job : listed->jobs()) {
    auto described = catalog_->Describe(job.id());
    ASSERT_TRUE(described.ok()) << described.status();
    EXPECT_EQ(job.SerializeAsString(), described->job().SerializeAsString()) << job.id();
    with_parents += job.parent_ids_size();
  }
  EXPECT_EQ(with_parents, 2);
  auto done = std::find_if(listed->jobs().begin(), listed->jobs().end(),
                           [&](const v1::Job& job) { return job.id() == first->job().id(); });
  ASSERT_NE(done, listed->jobs().end());
  EXPECT_EQ(done->outputs().at("model"), digest);
  EXPECT_EQ(done->latest_checkpoint(), digest);
  // A state filter and a limit apply to the sweep's jobs, oldest first.
  request.set_state(v1::JOB_STATE_LEASED);
  auto leased = catalog_->ListJobs(request);
  ASSERT_TRUE(leased.ok());
  ASSERT_EQ(leased->jobs_size(), 1);
  EXPECT_EQ(leased->jobs(0).id(), second->job().id());
  request.set_state(v1::JOB_STATE_UNSPECIFIED);
  request.set_limit(3);
  EXPECT_EQ(catalog_->ListJobs(request)->jobs_size(), 3);
}

}  // namespace
}  // namespace stitchlab::server
