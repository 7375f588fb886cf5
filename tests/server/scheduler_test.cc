#include "server/scheduler.h"

#include <set>

#include "absl/strings/str_cat.h"
#include "common/sha256.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/job_key.h"
#include "storage/blob_store.h"
#include "storage/event_log.h"
#include "storage/job_store.h"
#include "storage/result_store.h"
#include "testing/sweeps.h"
#include "testing/temp_dir.h"

namespace stitchlab::server {
namespace {

using ::testing::HasSubstr;
using testing::ProbeStage;
using testing::Sweep;

class SchedulerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = storage::Database::Open(dir_.File("s.db"));
    ASSERT_TRUE(opened.ok()) << opened.status();
    db_ = *std::move(opened);
    options_.backoff_jitter = 0;  // exact backoff arithmetic in assertions.
    MakeScheduler();
    v1::RegisterRequest request;
    request.set_name("w");
    worker_ = *scheduler_->RegisterWorker(request);
  }
  void MakeScheduler() { scheduler_ = std::make_unique<Scheduler>(db_.get(), &clock_, options_); }

  v1::LeasedJob MustLease() {
    auto leased = scheduler_->Lease(worker_, {});
    EXPECT_TRUE(leased.ok()) << leased.status();
    EXPECT_TRUE(leased->has_value()) << "no job ready";
    return leased->value_or(v1::LeasedJob());
  }
  bool NothingReady() {
    auto leased = scheduler_->Lease(worker_, {});
    return leased.ok() && !leased->has_value();
  }
  v1::Job Job(const std::string& id) {
    return *db_->Read([&] { return storage::JobStore(db_.get()).Get(id); });
  }
  std::string Blob(const std::string& data) {
    return db_->Transaction([&] { return storage::BlobStore(db_.get()).Put(data, "", 0); })->digest;
  }
  absl::Status Complete(const v1::LeasedJob& l, std::map<std::string, std::string> outputs = {}) {
    v1::JobResult result;
    (*result.mutable_values())["value"] = 1;
    return scheduler_->Complete(l.job().id(), l.job().lease().token(), outputs, result);
  }

  testing::TempDir dir_;
  FakeClock clock_;
  SchedulerOptions options_;
  std::unique_ptr<storage::Database> db_;
  std::unique_ptr<Scheduler> scheduler_;
  std::string worker_;
};

TEST_F(SchedulerTest, IdenticalWorkIsOneJobAndResubmissionReusesIt) {
  // Three trials share the same probe: one job.
  auto first = scheduler_->Submit(Sweep("dedup", {ProbeStage("p", 1)}, 3));
  ASSERT_TRUE(first.ok()) << first.status();
  EXPECT_EQ(first->created, 1);
  EXPECT_EQ(first->sweep.counts().total(), 1);
  v1::LeasedJob leased = MustLease();
  ASSERT_TRUE(Complete(leased, {{"probe", Blob("out")}}).ok());
  auto second = scheduler_->Submit(Sweep("dedup-again", {ProbeStage("p", 1)}));
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->created, 0);
  EXPECT_EQ(second->reused, 1);
  EXPECT_EQ(second->sweep.counts().succeeded(), 1);  // outputs are there already.
  EXPECT_TRUE(NothingReady());
}

TEST_F(SchedulerTest, ChildBecomesReadyOnlyWhenParentSucceedsAndGetsItsOutputs) {
  ASSERT_TRUE(
      scheduler_->Submit(Sweep("dag", {ProbeStage("a", 1), ProbeStage("b", 2, {"a"})})).ok());
  v1::LeasedJob parent = MustLease();
  EXPECT_TRUE(NothingReady());  // b waits for a.
  const std::string digest = Blob("dataset bytes");
  ASSERT_TRUE(Complete(parent, {{"dataset", digest}}).ok());
  v1::LeasedJob child = MustLease();
  EXPECT_THAT(child.job().parent_ids(), ::testing::ElementsAre(parent.job().id()));
  EXPECT_EQ(child.inputs().at("dataset"), digest);
}

// The last heartbeat of a long job comes a few steps before its end; once it succeeded, its
// progress reads as finished.
TEST_F(SchedulerTest, SucceededJobShowsAllItsSteps) {
  ASSERT_TRUE(scheduler_->Submit(Sweep("progress", {ProbeStage("p", 1)})).ok());
  v1::LeasedJob leased = MustLease();
  v1::Progress progress;
  progress.set_step(9996);
  progress.set_total_steps(10000);
  progress.set_loss(0.03);
  progress.set_eta_seconds(0.9);
  ASSERT_TRUE(
      scheduler_->Heartbeat(worker_, leased.job().id(), leased.job().lease().token(), progress)
          .ok());
  EXPECT_EQ(Job(leased.job().id()).progress().step(), 9996);
  ASSERT_TRUE(Complete(leased).ok());
  const v1::Job done = Job(leased.job().id());
  EXPECT_EQ(done.progress().step(), 10000);
  EXPECT_EQ(done.progress().total_steps(), 10000);
  EXPECT_EQ(done.progress().eta_seconds(), 0);
  EXPECT_EQ(done.progress().loss(), 0.03);  // the last loss reported stays.
}

TEST_F(SchedulerTest, ExpiredLeaseIsReapedAndStaleTokenIsFenced) {
  ASSERT_TRUE(scheduler_->Submit(Sweep("lease", {ProbeStage("p", 1)})).ok());
  v1::LeasedJob first = MustLease();
  // Heartbeats keep it alive past the original expiry.
  clock_.AdvanceMs(options_.lease_ms - 1000);
  ASSERT_TRUE(
      scheduler_->Heartbeat(worker_, first.job().id(), first.job().lease().token(), {}).ok());
  clock_.AdvanceMs(options_.lease_ms - 1000);
  EXPECT_EQ(*scheduler_->ReapExpiredLeases(), 0);
  // Silence past the lease: reaped, back to ready after the first backoff.
  clock_.AdvanceMs(2000);
  EXPECT_EQ(*scheduler_->ReapExpiredLeases(), 1);
  EXPECT_EQ(Job(first.job().id()).state(), v1::JOB_STATE_READY);
  EXPECT_TRUE(NothingReady());  // backoff not yet passed.
  clock_.AdvanceMs(options_.backoff_base_ms);
  v1::LeasedJob second = MustLease();
  EXPECT_EQ(second.job().attempt(), 2);
  EXPECT_GT(second.job().lease().token(), first.job().lease().token());
  // The presumed-dead first holder wakes up: every write is refused.
  absl::Status late = Complete(first, {});
  EXPECT_TRUE(absl::IsFailedPrecondition(late)) << late;
  EXPECT_THAT(std::string(late.message()), HasSubstr("superseded"));
  EXPECT_FALSE(
      scheduler_->Heartbeat(worker_, first.job().id(), first.job().lease().token(), {}).ok());
  EXPECT_FALSE(scheduler_->ReportMetrics(first.job().id(), first.job().lease().token(), {}).ok());
  // The current holder's completion stands, with exactly one result.
  ASSERT_TRUE(Complete(second).ok());
  EXPECT_EQ(Job(first.job().id()).state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(*db_->Read([&] { return storage::ResultStore(db_.get()).Count(); }), 1);
}

TEST_F(SchedulerTest, RetriesBackOffExponentiallyThenFailAndTakeDescendantsDown) {
  ASSERT_TRUE(scheduler_
                  ->Submit(Sweep("retry", {ProbeStage("a", 1, {}, /*max_attempts=*/3),
                                           ProbeStage("b", 2, {"a"})}))
                  .ok());
  int64_t expected_wait = options_.backoff_base_ms;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    v1::LeasedJob l = MustLease();
    ASSERT_EQ(l.job().attempt(), attempt);
    auto retry = scheduler_->Fail(l.job().id(), l.job().lease().token(), "boom", false);
    ASSERT_TRUE(retry.ok());
    EXPECT_EQ(*retry, attempt < 3);
    if (attempt < 3) {
      EXPECT_EQ(Job(l.job().id()).not_before_unix_ms() - clock_.NowMs(), expected_wait);
      clock_.AdvanceMs(expected_wait - 1);
      EXPECT_TRUE(NothingReady());
      clock_.AdvanceMs(1);
      expected_wait *= 2;
    }
  }
  auto list =
      db_->Read([&] { return storage::JobStore(db_.get()).WithState(v1::JOB_STATE_FAILED, 10); });
  ASSERT_TRUE(list.ok());
  EXPECT_EQ(list->size(), 2u);  // a exhausted its attempts; b was marked with it.
}

TEST_F(SchedulerTest, NonRetryableErrorFailsAtOnce) {
  ASSERT_TRUE(scheduler_->Submit(Sweep("fatal", {ProbeStage("a", 1, {}, 5)})).ok());
  v1::LeasedJob l = MustLease();
  auto retry = scheduler_->Fail(l.job().id(), l.job().lease().token(), "bad spec", true);
  ASSERT_TRUE(retry.ok());
  EXPECT_FALSE(*retry);
  v1::Job job = Job(l.job().id());
  EXPECT_EQ(job.state(), v1::JOB_STATE_FAILED);
  EXPECT_THAT(job.error(), HasSubstr("bad spec"));
}

TEST_F(SchedulerTest, CancelStopsRunningJobThroughHeartbeatAndRetryRevivesIt) {
  ASSERT_TRUE(
      scheduler_->Submit(Sweep("cancel", {ProbeStage("a", 1), ProbeStage("b", 2, {"a"})})).ok());
  v1::LeasedJob l = MustLease();
  auto cancelled = scheduler_->CancelSweep("cancel");
  ASSERT_TRUE(cancelled.ok());
  EXPECT_EQ(*cancelled, 2);
  auto beat = scheduler_->Heartbeat(worker_, l.job().id(), l.job().lease().token(), {});
  ASSERT_TRUE(beat.ok());
  EXPECT_TRUE(beat->cancel);
  EXPECT_FALSE(Complete(l).ok());  // a cancelled job takes no outputs.
  auto retried = scheduler_->Retry(l.job().id().substr(0, 6));
  ASSERT_TRUE(retried.ok()) << retried.status();
  EXPECT_EQ(retried->job.state(), v1::JOB_STATE_READY);
  EXPECT_EQ(retried->descendants_reset, 1);
  v1::LeasedJob again = MustLease();
  EXPECT_EQ(again.job().attempt(), 1);
}

// `stitchlab sweep priority`: a later sweep moved ahead of an earlier one, then back behind it;
// only waiting jobs move.
TEST_F(SchedulerTest, ASweepsWaitingJobsTakeTheirNewPriority) {
  ASSERT_TRUE(scheduler_->Submit(Sweep("first", {ProbeStage("a", 1), ProbeStage("b", 2)})).ok());
  clock_.AdvanceMs(10);
  ASSERT_TRUE(scheduler_->Submit(Sweep("second", {ProbeStage("c", 3), ProbeStage("d", 4)})).ok());
  // Seeds 1, 2 are the first sweep's jobs, 3, 4 the second's (a sweep's own jobs lease in id
  // order).
  v1::LeasedJob running = MustLease();
  ASSERT_LE(running.job().spec().probe().probe().seed(), 2u);
  auto moved = scheduler_->SetSweepPriority("second", 7);
  ASSERT_TRUE(moved.ok()) << moved.status();
  EXPECT_EQ(*moved, 2);
  const v1::LeasedJob moved_ahead = MustLease();
  const uint64_t ahead = moved_ahead.job().spec().probe().probe().seed();
  EXPECT_GE(ahead, 3u);
  auto back = scheduler_->SetSweepPriority("second", -1);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, 1);  // one of the second's jobs runs: the other alone waits
  EXPECT_LE(MustLease().job().spec().probe().probe().seed(), 2u);
  EXPECT_EQ(MustLease().job().spec().probe().probe().seed(), 7 - ahead);
  EXPECT_EQ(Job(moved_ahead.job().id()).priority(), 7);  // leased before the second call
  auto refused = scheduler_->SetSweepPriority("second", 1001);
  ASSERT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.status().message(), HasSubstr("priority: must be in [-1000, 1000]"));
  EXPECT_EQ(scheduler_->SetSweepPriority("nonesuch", 1).status().code(),
            absl::StatusCode::kNotFound);
}

TEST_F(SchedulerTest, HigherPriorityAndOlderJobsLeaseFirst) {
  v1::StageSpec low = ProbeStage("low", 1), high = ProbeStage("high", 2);
  high.set_priority(5);
  ASSERT_TRUE(scheduler_->Submit(Sweep("prio", {low, high})).ok());
  clock_.AdvanceMs(10);
  ASSERT_TRUE(scheduler_->Submit(Sweep("later", {ProbeStage("later", 3)})).ok());
  EXPECT_EQ(MustLease().job().spec().probe().probe().seed(), 2u);
  EXPECT_EQ(MustLease().job().spec().probe().probe().seed(), 1u);
  EXPECT_EQ(MustLease().job().spec().probe().probe().seed(), 3u);
}

// A sweep that asks again for waiting or cancelled work at a higher priority moves it forward;
// asking at a lower priority does not hold it back.
TEST_F(SchedulerTest, ResubmissionAtHigherPriorityMovesWaitingAndCancelledWorkForward) {
  v1::StageSpec waiting = ProbeStage("waiting", 1), cancelled = ProbeStage("cancelled", 2);
  waiting.set_priority(-10);
  cancelled.set_priority(-10);
  const v1::StageSpec other = ProbeStage("other", 3);
  ASSERT_TRUE(scheduler_->Submit(Sweep("first", {waiting, cancelled, other})).ok());
  const std::string waiting_id = JobKey(waiting.spec(), {});
  const std::string cancelled_id = JobKey(cancelled.spec(), {});
  const std::string other_id = JobKey(other.spec(), {});
  ASSERT_TRUE(scheduler_->CancelJob(cancelled_id).ok());
  waiting.set_priority(5);
  cancelled.set_priority(5);
  v1::StageSpec other_lower = other;
  other_lower.set_priority(-20);
  ASSERT_TRUE(scheduler_->Submit(Sweep("again", {waiting, cancelled, other_lower})).ok());
  EXPECT_EQ(Job(waiting_id).priority(), 5);
  EXPECT_EQ(Job(cancelled_id).priority(), 5);
  EXPECT_EQ(Job(cancelled_id).state(), v1::JOB_STATE_READY);
  EXPECT_EQ(Job(other_id).priority(), 0);
  std::set<uint64_t> first_two = {MustLease().job().spec().probe().probe().seed(),
                                  MustLease().job().spec().probe().probe().seed()};
  EXPECT_EQ(first_two, (std::set<uint64_t>{1, 2}));
  EXPECT_EQ(MustLease().job().spec().probe().probe().seed(), 3u);
}

TEST_F(SchedulerTest, ReleaseReturnsJobWithoutSpendingAnAttempt) {
  ASSERT_TRUE(scheduler_->Submit(Sweep("release", {ProbeStage("a", 1)})).ok());
  v1::LeasedJob l = MustLease();
  ASSERT_TRUE(scheduler_->Release(l.job().id(), l.job().lease().token()).ok());
  EXPECT_EQ(MustLease().job().attempt(), 1);
}

TEST_F(SchedulerTest, RestartHonoursValidLeasesAndReapsExpiredOnes) {
  ASSERT_TRUE(scheduler_->Submit(Sweep("restart", {ProbeStage("a", 1), ProbeStage("b", 2)})).ok());
  v1::LeasedJob a = MustLease();
  clock_.AdvanceMs(options_.lease_ms / 2);
  v1::LeasedJob b = MustLease();
  // "Crash" and restart on the same file after a's lease ran out but b's did not.
  scheduler_.reset();
  clock_.AdvanceMs(options_.lease_ms / 2 + 1);
  MakeScheduler();
  EXPECT_EQ(*scheduler_->ReapExpiredLeases(), 1);
  EXPECT_EQ(Job(a.job().id()).state(), v1::JOB_STATE_READY);
  EXPECT_EQ(Job(b.job().id()).state(), v1::JOB_STATE_LEASED);
  EXPECT_TRUE(Complete(b).ok());
}

TEST_F(SchedulerTest, CompletionNamingAnUnknownBlobIsRefusedAndChangesNothing) {
  ASSERT_TRUE(scheduler_->Submit(Sweep("blob", {ProbeStage("a", 1)})).ok());
  v1::LeasedJob l = MustLease();
  absl::Status s = Complete(l, {{"probe", Sha256Hex("never uploaded")}});
  EXPECT_TRUE(absl::IsInvalidArgument(s));
  EXPECT_THAT(std::string(s.message()), HasSubstr("outputs.probe"));
  EXPECT_EQ(Job(l.job().id()).state(), v1::JOB_STATE_LEASED);
  EXPECT_EQ(*db_->Read([&] { return storage::ResultStore(db_.get()).Count(); }), 0);
}

TEST_F(SchedulerTest, InvalidSweepIsRefusedBeforeAnythingIsStored) {
  v1::SweepSpec spec = Sweep("bad", {ProbeStage("a", 1), ProbeStage("b", 2, {"missing"})});
  auto submitted = scheduler_->Submit(spec);
  ASSERT_FALSE(submitted.ok());
  EXPECT_THAT(std::string(submitted.status().message()), HasSubstr("stage b: after: 'missing'"));
  auto events = db_->Read([&] { return storage::EventLog(db_.get()).Count(); });
  EXPECT_EQ(*events, 0);
}

TEST_F(SchedulerTest, CheckpointsKeepTheNewestFewAndSeedTheRetry) {
  ASSERT_TRUE(scheduler_->Submit(Sweep("ckpt", {ProbeStage("a", 1)})).ok());
  v1::LeasedJob l = MustLease();
  for (int step = 1; step <= 5; ++step) {
    ASSERT_TRUE(scheduler_
                    ->SaveCheckpoint(l.job().id(), l.job().lease().token(), step,
                                     Blob("step " + std::to_string(step)))
                    .ok());
  }
  auto kept = db_->Read([&]() -> absl::StatusOr<int64_t> {
    storage::Statement q = db_->Prepare("SELECT COUNT(*) FROM job_checkpoints");
    auto row = q.Step();
    if (!row.ok()) return row.status();
    return q.Int(0);
  });
  EXPECT_EQ(*kept, options_.default_keep_checkpoints);
  ASSERT_TRUE(scheduler_->Fail(l.job().id(), l.job().lease().token(), "crash", false).ok());
  clock_.AdvanceMs(options_.backoff_max_ms);
  EXPECT_EQ(MustLease().resume_checkpoint(), Sha256Hex("step 5"));
}

// collect → train (10 steps, snapshot_every `every`) → sample of `checkpoint_step`.
v1::SweepSpec SnapshotPipeline(const std::string& name, int every, int checkpoint_step) {
  v1::StageSpec collect;
  collect.set_name("collect");
  v1::CollectConfig* c = collect.mutable_spec()->mutable_collect()->mutable_collect();
  c->mutable_task()->set_kind(v1::TASK_KIND_MAZE);
  c->set_count(1);
  v1::StageSpec train;
  train.set_name("train");
  train.add_depends_on("collect");
  v1::TrainSpec* t = train.mutable_spec()->mutable_train();
  t->mutable_model()->set_architecture(v1::ARCHITECTURE_EQNET);
  t->mutable_train()->set_steps(10);
  t->mutable_train()->set_snapshot_every(every);
  t->mutable_train()->set_keep_checkpoints(1);
  v1::StageSpec sample;
  sample.set_name("sample");
  sample.add_depends_on("train");
  v1::SampleConfig* s = sample.mutable_spec()->mutable_sample()->mutable_sample();
  s->set_count(1);
  s->set_checkpoint_step(checkpoint_step);
  return Sweep(name, {collect, train, sample});
}

// A train job with snapshot_every keeps those checkpoints through pruning and through a retry
// that resumed after them, and publishes each as "checkpoint@STEP" when it succeeds; a child
// sample stage gets them as inputs.
TEST_F(SchedulerTest, SnapshotsOutliveCheckpointPruningAndRetriesAndArePublishedOnSuccess) {
  auto submitted = scheduler_->Submit(SnapshotPipeline("snapshots", 4, 4));
  ASSERT_TRUE(submitted.ok()) << submitted.status();
  ASSERT_TRUE(Complete(MustLease(), {{"dataset", Blob("dataset")}}).ok());

  v1::LeasedJob first = MustLease();
  ASSERT_EQ(first.job().kind(), v1::JOB_KIND_TRAIN);
  const std::string id = first.job().id();
  for (int step = 1; step <= 5; ++step) {
    ASSERT_TRUE(scheduler_
                    ->SaveCheckpoint(id, first.job().lease().token(), step,
                                     Blob("step " + std::to_string(step)))
                    .ok());
  }
  ASSERT_TRUE(scheduler_->Fail(id, first.job().lease().token(), "crash", false).ok());
  clock_.AdvanceMs(options_.backoff_max_ms);
  v1::LeasedJob retry = MustLease();
  ASSERT_EQ(retry.job().id(), id);
  EXPECT_EQ(retry.resume_checkpoint(), Sha256Hex("step 5"));
  for (int step = 6; step <= 9; ++step) {
    ASSERT_TRUE(scheduler_
                    ->SaveCheckpoint(id, retry.job().lease().token(), step,
                                     Blob("step " + std::to_string(step)))
                    .ok());
  }
  auto steps = db_->Read([&] { return storage::JobStore(db_.get()).Checkpoints(id); });
  ASSERT_TRUE(steps.ok());
  std::vector<int64_t> kept;
  for (const auto& [step, digest] : *steps) kept.push_back(step);
  EXPECT_THAT(kept, ::testing::ElementsAre(4, 8, 9));  // the snapshots and the newest one

  const std::string final_digest = Blob("final");
  ASSERT_TRUE(
      Complete(retry, {{"checkpoint", final_digest}, {"checkpoint@10", final_digest}}).ok());
  const v1::Job done = Job(id);
  EXPECT_EQ(done.outputs().at("checkpoint@4"), Sha256Hex("step 4"));
  EXPECT_EQ(done.outputs().at("checkpoint@8"), Sha256Hex("step 8"));
  EXPECT_EQ(done.outputs().at("checkpoint@10"), final_digest);
  EXPECT_EQ(done.outputs().count("checkpoint@9"), 0u);
  EXPECT_EQ(MustLease().inputs().at("checkpoint@4"), Sha256Hex("step 4"));
}

TEST_F(SchedulerTest, ASampleOfAStepTheTrainStageDoesNotSnapshotIsRefusedNamingTheField) {
  auto refused = scheduler_->Submit(SnapshotPipeline("no-snapshots", 0, 4));
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(std::string(refused.status().message()),
              HasSubstr("stage sample: checkpoint_step: 4 is not a snapshot of stage 'train'"));
  EXPECT_THAT(std::string(refused.status().message()), HasSubstr("set train.snapshot_every"));

  refused = scheduler_->Submit(SnapshotPipeline("off-grid", 3, 4));
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(std::string(refused.status().message()), HasSubstr("train.snapshot_every 3"));

  // Multiples of snapshot_every below steps, and steps itself.
  for (int step : {3, 6, 9, 10}) {
    EXPECT_TRUE(scheduler_->Submit(SnapshotPipeline(absl::StrCat("ok-", step), 3, step)).ok())
        << step;
  }
}

}  // namespace
}  // namespace stitchlab::server
