// Multi-process runs: a real stitchlabd and real stitchlab-worker processes on loopback running
// probe sweeps, with workers killed (SIGKILL) or drained (SIGTERM) mid-job.
#include "testing/cluster.h"

#include <signal.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <set>
#include <thread>

#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "google/protobuf/unknown_field_set.h"
#include "gtest/gtest.h"
#include "sweep/sweep_file.h"
#include "testing/sweeps.h"

namespace stitchlab {
namespace {

using testing::Cluster;
using ::testing::HasSubstr;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Probe trials of `seconds` over `steps` progress steps each, each its own job.
v1::SweepSpec ProbeSweep(const std::string& name, int trials, double seconds, int steps) {
  v1::ProbeConfig probe;
  probe.set_sleep_seconds(seconds);
  probe.set_steps(steps);
  return testing::SeededProbeSweep(name, trials, probe, /*first_seed=*/100);
}

void SubmitOrDie(Cluster& cluster, const v1::SweepSpec& spec) {
  v1::SubmitSweepRequest request;
  *request.mutable_spec() = spec;
  v1::SubmitSweepResponse response;
  grpc::Status s = cluster.user().SubmitSweep(Cluster::UserContext().get(), request, &response);
  ASSERT_TRUE(s.ok()) << s.error_message();
}

// Polls until some job of the sweep is leased with progress of at least `min_step`.
std::optional<v1::Job> AwaitRunningJob(Cluster& cluster, const std::string& sweep, int min_step) {
  for (int i = 0; i < 600; ++i) {
    v1::ListJobsRequest request;
    request.mutable_sweep()->set_ref(sweep);
    request.set_state(v1::JOB_STATE_LEASED);
    v1::ListJobsResponse response;
    if (cluster.user().ListJobs(Cluster::UserContext().get(), request, &response).ok()) {
      for (const v1::Job& job : response.jobs()) {
        if (job.progress().step() >= min_step) return job;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::nullopt;
}

std::string WorkerName(Cluster& cluster, const std::string& worker_id) {
  v1::ListWorkersResponse response;
  cluster.user().ListWorkers(Cluster::UserContext().get(), {}, &response);
  for (const auto& w : response.workers()) {
    if (w.id() == worker_id) return w.name();
  }
  return "";
}

v1::SweepStatus AwaitDone(Cluster& cluster, const std::string& sweep, int timeout_s) {
  v1::SweepStatus status;
  for (int i = 0; i < timeout_s * 10; ++i) {
    v1::GetSweepStatusRequest request;
    request.mutable_sweep()->set_ref(sweep);
    if (cluster.user().GetSweepStatus(Cluster::UserContext().get(), request, &status).ok() &&
        status.sweep().done()) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return status;
}

TEST(ClusterTest, KilledWorkersJobIsReleasedResumedAndCountedOnce) {
  testing::TempDir dir;
  Cluster cluster(dir);
  cluster.StartCoordinator(/*lease_seconds=*/2);
  const size_t a = cluster.StartWorker("worker-a", {"--log-format", "json"});
  const size_t b = cluster.StartWorker("worker-b", {"--log-format", "json"});
  SubmitOrDie(cluster, ProbeSweep("kill", /*trials=*/4, /*seconds=*/2.0, /*steps=*/10));

  std::optional<v1::Job> victim = AwaitRunningJob(cluster, "kill", /*min_step=*/4);
  ASSERT_TRUE(victim.has_value()) << "no job reached step 4";
  const std::string name = WorkerName(cluster, victim->lease().worker_id());
  ASSERT_FALSE(name.empty());
  const int completed_steps = static_cast<int>(victim->progress().step());
  cluster.worker(name == "worker-a" ? a : b).Signal(SIGKILL);

  v1::SweepStatus status = AwaitDone(cluster, "kill", 60);
  ASSERT_TRUE(status.sweep().done()) << "sweep did not finish";
  EXPECT_EQ(status.sweep().counts().succeeded(), 4);
  EXPECT_EQ(status.sweep().counts().failed(), 0);

  v1::QueryResultsRequest query;
  query.mutable_sweep()->set_ref("kill");
  v1::QueryResultsResponse results;
  ASSERT_TRUE(cluster.user().QueryResults(Cluster::UserContext().get(), query, &results).ok());
  ASSERT_EQ(results.rows_size(), 4);  // exactly one result row per job
  std::set<std::string> jobs;
  for (const auto& row : results.rows()) jobs.insert(row.job_id());
  EXPECT_EQ(jobs.size(), 4u);

  v1::DescribeJobRequest describe;
  describe.set_job_id(victim->id());
  v1::DescribeJobResponse described;
  ASSERT_TRUE(cluster.user().DescribeJob(Cluster::UserContext().get(), describe, &described).ok());
  EXPECT_EQ(described.job().attempt(), 2);
  // The retry resumed from the last checkpoint: it redid fewer steps than the first attempt had
  // completed when it was killed.
  const double resumed_from = described.result().values().at("resumed_from");
  EXPECT_GE(resumed_from, completed_steps - 1);
  EXPECT_LT(described.result().values().at("steps_run"), 10);
  bool expired = false;
  for (const auto& e : described.events())
    expired |= e.detail().find("expired") != std::string::npos;
  EXPECT_TRUE(expired);

  // Operators see the same story on /metrics, and the killed worker's JSON log names the job.
  const std::string metrics = cluster.ScrapeMetrics();
  EXPECT_THAT(metrics, HasSubstr("stitchlab_jobs{state=\"succeeded\",kind=\"probe\"} 4\n"));
  EXPECT_THAT(metrics, HasSubstr("stitchlab_lease_expirations_total 1\n"));
  EXPECT_THAT(metrics, HasSubstr("stitchlab_job_retries_total{kind=\"probe\"} 1\n"));
  EXPECT_THAT(metrics, HasSubstr("stitchlab_job_duration_seconds_count{kind=\"probe\"} 4\n"));
  const std::string log = ReadFile(dir.File(name + ".log"));
  EXPECT_THAT(log, HasSubstr(absl::StrCat("\"job\":\"", victim->id(), "\",\"attempt\":1}")));
  // Tokens never reach a log.
  EXPECT_THAT(log, ::testing::Not(HasSubstr(testing::kWorkerToken)));
  EXPECT_THAT(ReadFile(dir.File("stitchlabd-1.log")),
              ::testing::Not(HasSubstr(testing::kWorkerToken)));
  for (absl::string_view line : absl::StrSplit(log, '\n', absl::SkipEmpty())) {
    EXPECT_EQ(line.rfind("{\"ts\":\"", 0), 0u) << line;
    EXPECT_EQ(line.back(), '}') << line;
  }
}

TEST(ClusterTest, FrozenWorkersLateWritesAreRefusedAndTheNewerAttemptStands) {
  testing::TempDir dir;
  Cluster cluster(dir);
  cluster.StartCoordinator(/*lease_seconds=*/2);
  const size_t frozen = cluster.StartWorker("frozen");
  SubmitOrDie(cluster, ProbeSweep("freeze", /*trials=*/1, /*seconds=*/4.0, /*steps=*/8));
  std::optional<v1::Job> first = AwaitRunningJob(cluster, "freeze", /*min_step=*/2);
  ASSERT_TRUE(first.has_value());
  cluster.worker(frozen).Signal(SIGSTOP);
  cluster.StartWorker("successor");
  // The successor holds the job on attempt 2 before the frozen worker wakes up.
  std::optional<v1::Job> second;
  for (int i = 0; i < 200 && !second; ++i) {
    std::optional<v1::Job> running = AwaitRunningJob(cluster, "freeze", /*min_step=*/0);
    if (running && running->attempt() == 2) second = running;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(second.has_value()) << "no second attempt";
  ASSERT_NE(second->lease().worker_id(), first->lease().worker_id());
  cluster.worker(frozen).Signal(SIGCONT);

  v1::SweepStatus status = AwaitDone(cluster, "freeze", 40);
  ASSERT_TRUE(status.sweep().done());
  EXPECT_EQ(status.sweep().counts().succeeded(), 1);
  v1::DescribeJobRequest describe;
  describe.set_job_id(first->id());
  v1::DescribeJobResponse described;
  ASSERT_TRUE(cluster.user().DescribeJob(Cluster::UserContext().get(), describe, &described).ok());
  EXPECT_EQ(described.job().attempt(), 2);
  int completions = 0;
  for (const auto& e : described.events()) {
    if (e.to_state() != v1::JOB_STATE_SUCCEEDED) continue;
    ++completions;
    EXPECT_EQ(e.detail(), "completed by " + second->lease().worker_id());
  }
  EXPECT_EQ(completions, 1);
  v1::QueryResultsRequest query;
  query.mutable_sweep()->set_ref("freeze");
  v1::QueryResultsResponse results;
  ASSERT_TRUE(cluster.user().QueryResults(Cluster::UserContext().get(), query, &results).ok());
  EXPECT_EQ(results.rows_size(), 1);
  // The woken worker learnt that its lease was gone (a heartbeat, checkpoint or completion was
  // refused) and lives on.
  bool refused = false;
  for (int i = 0; i < 100 && !refused; ++i) {
    const std::string log = ReadFile(dir.File("frozen.log"));
    refused = log.find("lease lost") != std::string::npos ||
              log.find("completion refused") != std::string::npos ||
              log.find("superseded") != std::string::npos;
    if (!refused) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(refused) << ReadFile(dir.File("frozen.log"));
  EXPECT_TRUE(cluster.worker(frozen).Wait(0) == std::nullopt);
}

TEST(ClusterTest, KilledTrainingJobResumesFromItsLastCheckpoint) {
  testing::TempDir dir;
  Cluster cluster(dir);
  cluster.StartCoordinator(/*lease_seconds=*/2);
  absl::StatusOr<v1::SweepSpec> spec = ParseSweepText(R"(name: kill-train
stages:
  collect: {kind: collect, count: 8, seed: 0, task: {kind: maze, maze: {size: 5}}}
  train:
    kind: train
    after: collect
    model: {architecture: eqnet, eqnet: {channels: 16, depth: 2, kernel_expansion_rate: 1}}
    train: {steps: 1200, batch_size: 8, horizon: 64, skip: 8, checkpoint_every: 50, threads: 1}
)",
                                                      "kill-train.yaml");
  ASSERT_TRUE(spec.ok()) << spec.status();
  SubmitOrDie(cluster, *spec);
  const size_t first = cluster.StartWorker("trainer-a");
  std::optional<v1::Job> victim = AwaitRunningJob(cluster, "kill-train", /*min_step=*/200);
  ASSERT_TRUE(victim.has_value()) << "training never reached step 200";
  ASSERT_EQ(victim->kind(), v1::JOB_KIND_TRAIN);
  const int completed = static_cast<int>(victim->progress().step());
  cluster.worker(first).Signal(SIGKILL);
  cluster.StartWorker("trainer-b");

  v1::SweepStatus status = AwaitDone(cluster, "kill-train", 120);
  ASSERT_TRUE(status.sweep().done());
  EXPECT_EQ(status.sweep().counts().succeeded(), 2);
  v1::DescribeJobRequest describe;
  describe.set_job_id(victim->id());
  v1::DescribeJobResponse described;
  ASSERT_TRUE(cluster.user().DescribeJob(Cluster::UserContext().get(), describe, &described).ok());
  EXPECT_EQ(described.job().attempt(), 2);
  const auto& values = described.result().values();
  EXPECT_EQ(values.at("steps"), 1200);
  // Resumed from a checkpoint (every 50 steps) no older than the last one before the step seen
  // running. It may be newer: the worker trains on between its progress beat and the kill.
  EXPECT_GE(values.at("resumed_from"), completed - 50);
  EXPECT_LT(values.at("resumed_from"), 1200);
  EXPECT_EQ(static_cast<int64_t>(values.at("resumed_from")) % 50, 0);
  EXPECT_EQ(values.at("steps_run"), 1200 - values.at("resumed_from"));
  v1::QueryResultsRequest query;
  query.mutable_sweep()->set_ref("kill-train");
  v1::QueryResultsResponse results;
  ASSERT_TRUE(cluster.user().QueryResults(Cluster::UserContext().get(), query, &results).ok());
  EXPECT_EQ(results.rows_size(), 2);  // collect and train, once each
}

TEST(ClusterTest, SigtermDrainsWorkerAndReleasesItsJobWithoutSpendingAnAttempt) {
  testing::TempDir dir;
  Cluster cluster(dir);
  cluster.StartCoordinator(/*lease_seconds=*/30);
  const size_t a = cluster.StartWorker("drained");
  SubmitOrDie(cluster, ProbeSweep("drain", /*trials=*/1, /*seconds=*/3.0, /*steps=*/10));
  std::optional<v1::Job> running = AwaitRunningJob(cluster, "drain", /*min_step=*/2);
  ASSERT_TRUE(running.has_value());
  cluster.worker(a).Signal(SIGTERM);
  std::optional<int> code = cluster.worker(a).Wait(10'000);
  ASSERT_TRUE(code.has_value()) << "worker did not exit after SIGTERM";
  EXPECT_EQ(*code, 0);
  // Released at once (no lease expiry wait): a new worker finishes it on attempt 1.
  cluster.StartWorker("successor");
  v1::SweepStatus status = AwaitDone(cluster, "drain", 20);
  ASSERT_TRUE(status.sweep().done());
  v1::DescribeJobRequest describe;
  describe.set_job_id(running->id());
  v1::DescribeJobResponse described;
  ASSERT_TRUE(cluster.user().DescribeJob(Cluster::UserContext().get(), describe, &described).ok());
  EXPECT_EQ(described.job().state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(described.job().attempt(), 1);
  EXPECT_GE(described.result().values().at("resumed_from"), 2);
}

TEST(ClusterTest, CoordinatorKilledMidSweepRestartsWithNothingLostOrDoubled) {
  testing::TempDir dir;
  Cluster cluster(dir);
  cluster.StartCoordinator(/*lease_seconds=*/3);
  cluster.StartWorker("worker-a");
  cluster.StartWorker("worker-b");
  SubmitOrDie(cluster, ProbeSweep("crash", /*trials=*/8, /*seconds=*/1.5, /*steps=*/3));
  ASSERT_TRUE(AwaitRunningJob(cluster, "crash", /*min_step=*/1).has_value());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  cluster.coordinator().Signal(SIGKILL);
  ASSERT_TRUE(cluster.coordinator().Wait(5000).has_value());
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // workers see it gone.
  cluster.StartCoordinator(/*lease_seconds=*/3, cluster.address());

  v1::SweepStatus status = AwaitDone(cluster, "crash", 60);
  ASSERT_TRUE(status.sweep().done());
  EXPECT_EQ(status.sweep().counts().succeeded(), 8);
  v1::QueryResultsRequest query;
  query.mutable_sweep()->set_ref("crash");
  v1::QueryResultsResponse results;
  ASSERT_TRUE(cluster.user().QueryResults(Cluster::UserContext().get(), query, &results).ok());
  EXPECT_EQ(results.rows_size(), 8);
  std::set<std::string> jobs;
  for (const auto& row : results.rows()) jobs.insert(row.job_id());
  EXPECT_EQ(jobs.size(), 8u);
  // Both workers carried on against the restarted coordinator.
  v1::ListWorkersResponse workers;
  ASSERT_TRUE(cluster.user().ListWorkers(Cluster::UserContext().get(), {}, &workers).ok());
  int done = 0;
  for (const auto& w : workers.workers()) done += w.jobs_done();
  EXPECT_GE(done, 1);
  EXPECT_TRUE(cluster.worker(0).Wait(0) == std::nullopt);  // still running
  EXPECT_TRUE(cluster.worker(1).Wait(0) == std::nullopt);
}

TEST(ClusterTest, IdleWorkerExitsOnItsOwn) {
  testing::TempDir dir;
  Cluster cluster(dir);
  cluster.StartCoordinator(/*lease_seconds=*/30);
  const size_t w = cluster.StartWorker("idle", {"--idle-exit", "1"});
  std::optional<int> code = cluster.worker(w).Wait(15'000);
  ASSERT_TRUE(code.has_value()) << "worker did not exit when idle";
  EXPECT_EQ(*code, 0);
}

// A spec holding a field this worker's build does not know (set by a newer client through a
// newer coordinator) is not run with the field ignored: the attempt fails naming the field.
TEST(ClusterTest, AWorkerRefusesAJobWhoseSpecHoldsFieldsItDoesNotKnow) {
  testing::TempDir dir;
  Cluster cluster(dir);
  cluster.StartCoordinator(/*lease_seconds=*/30);
  v1::SweepSpec spec = ProbeSweep("newer", 1, 0.1, 1);
  v1::StageSpec* stage = spec.mutable_trials(0)->mutable_stages(0);
  stage->set_max_attempts(1);
  v1::ProbeConfig* probe = stage->mutable_spec()->mutable_probe()->mutable_probe();
  probe->GetReflection()->MutableUnknownFields(probe)->AddVarint(99, 7);
  SubmitOrDie(cluster, spec);
  cluster.StartWorker("older");
  std::optional<v1::Job> failed;
  for (int i = 0; i < 600 && !failed; ++i) {
    v1::ListJobsRequest request;
    request.mutable_sweep()->set_ref("newer");
    request.set_state(v1::JOB_STATE_FAILED);
    v1::ListJobsResponse response;
    if (cluster.user().ListJobs(Cluster::UserContext().get(), request, &response).ok() &&
        response.jobs_size() > 0) {
      failed = response.jobs(0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(failed.has_value()) << "the job was not refused";
  EXPECT_THAT(failed->error(),
              HasSubstr("job spec: probe.probe: field 99 is unknown to this worker"));
}

}  // namespace
}  // namespace stitchlab
