// Soak: 1,000 probe jobs through a real stitchlabd and 8 real workers on loopback while workers
// are killed (SIGKILL or SIGTERM, at random) and replaced every second or so. Every job must
// succeed exactly once: 0 lost, 0 duplicated. Prints the figures. Not part of the default
// suite (ctest label "soak"): `ctest --test-dir build -L soak --output-on-failure`.
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <set>
#include <thread>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "testing/cluster.h"
#include "testing/sweeps.h"

namespace stitchlab {
namespace {

using testing::Cluster;

int Metric(const std::string& text, const std::string& name) {
  const size_t at = text.find("\n" + name + " ");
  return at == std::string::npos ? -1 : std::atoi(text.c_str() + at + name.size() + 2);
}

TEST(SoakTest, ThousandJobsEightWorkersRandomKillsNothingLostOrDoubled) {
  constexpr int kJobs = 1000, kWorkers = 8;
  testing::TempDir dir;
  Cluster cluster(dir);
  cluster.StartCoordinator(/*lease_seconds=*/2);
  v1::StageSpec stage = testing::ProbeStage("probe", 0);
  stage.set_max_attempts(20);  // a job may be hit by several kills in a row.
  v1::ProbeConfig* probe = stage.mutable_spec()->mutable_probe()->mutable_probe();
  probe->set_sleep_seconds(0.2);
  probe->set_steps(2);
  v1::SweepSpec spec = testing::Sweep("soak", {stage}, kJobs);
  for (int t = 0; t < kJobs; ++t) {
    spec.mutable_trials(t)
        ->mutable_stages(0)
        ->mutable_spec()
        ->mutable_probe()
        ->mutable_probe()
        ->set_seed(1000 + t);
  }
  v1::SubmitSweepRequest request;
  *request.mutable_spec() = spec;
  v1::SubmitSweepResponse response;
  ASSERT_TRUE(cluster.user().SubmitSweep(Cluster::UserContext().get(), request, &response).ok());

  std::vector<size_t> alive;
  int started = 0;
  for (int i = 0; i < kWorkers; ++i) {
    alive.push_back(cluster.StartWorker("soak-" + std::to_string(started++)));
  }
  std::mt19937 rng(7);
  int sigkills = 0, sigterms = 0;
  const auto begin = std::chrono::steady_clock::now();
  v1::SweepStatus status;
  while (std::chrono::steady_clock::now() - begin < std::chrono::minutes(20)) {
    v1::GetSweepStatusRequest get;
    get.mutable_sweep()->set_ref("soak");
    if (cluster.user().GetSweepStatus(Cluster::UserContext().get(), get, &status).ok() &&
        status.sweep().done()) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500 + rng() % 1000));
    const size_t victim = rng() % alive.size();
    const bool hard = rng() % 2 == 0;
    cluster.worker(alive[victim]).Signal(hard ? SIGKILL : SIGTERM);
    (hard ? sigkills : sigterms)++;
    alive[victim] = cluster.StartWorker("soak-" + std::to_string(started++));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  ASSERT_TRUE(status.sweep().done()) << "not done after 20 minutes";
  EXPECT_EQ(status.sweep().counts().succeeded(), kJobs);
  EXPECT_EQ(status.sweep().counts().failed(), 0);

  v1::QueryResultsRequest query;
  query.mutable_sweep()->set_ref("soak");
  v1::QueryResultsResponse results;
  ASSERT_TRUE(cluster.user().QueryResults(Cluster::UserContext().get(), query, &results).ok());
  std::set<std::string> jobs;
  for (const auto& row : results.rows()) jobs.insert(row.job_id());
  EXPECT_EQ(results.rows_size(), kJobs);               // no duplicated result rows
  EXPECT_EQ(jobs.size(), static_cast<size_t>(kJobs));  // none lost

  const std::string metrics = cluster.ScrapeMetrics();
  std::printf(
      "soak: %d jobs, %d workers, %.1f s (%.1f jobs/s); %d SIGKILL + %d SIGTERM, %d workers "
      "started; lease expirations %d, releases %d; succeeded %d, failed %d, result rows %d, "
      "distinct jobs %zu\n",
      kJobs, kWorkers, seconds, kJobs / seconds, sigkills, sigterms, started,
      Metric(metrics, "stitchlab_lease_expirations_total"),
      Metric(metrics, "stitchlab_job_releases_total"), status.sweep().counts().succeeded(),
      status.sweep().counts().failed(), results.rows_size(), jobs.size());
}

}  // namespace
}  // namespace stitchlab
