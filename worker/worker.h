#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "worker/runner.h"
#include "worker/worker_client.h"

namespace stitchlab::worker {

struct WorkerOptions {
  std::string name;
  std::string host;
  int threads = 2;
  int max_jobs = 0;                // stop after this many jobs; 0: no limit.
  double idle_exit_s = 0;          // stop after this long without a job; 0: never.
  std::vector<v1::JobKind> kinds;  // empty: every kind the registry runs.
};

// The lease loop: register, lease, run the job's runner under a JobSession, then complete (and
// lease the next job in the same call), fail or release. One job at a time; run more processes
// for more parallelism. Run() is called once; Drain() may be called from any thread.
class Worker {
 public:
  // `client` and `registry` must outlive the worker.
  Worker(WorkerClient* client, const RunnerRegistry* registry, WorkerOptions options);

  // Returns when max_jobs are done, the idle limit passes, or after Drain().
  absl::Status Run();
  // Stop leasing; the running job is asked to stop, checkpoints, and its lease is released.
  void Drain() { draining_ = true; }

  int jobs_done() const { return jobs_done_; }

 private:
  absl::Status Register();
  // Runs one job to its end and returns the next job leased with its completion, if any.
  absl::StatusOr<std::optional<v1::LeasedJob>> RunJob(v1::LeasedJob leased);
  v1::LeaseRequest LeaseRequestFor(int wait_ms) const;

  WorkerClient* client_;
  const RunnerRegistry* registry_;
  const WorkerOptions options_;
  std::vector<v1::JobKind> kinds_;
  std::string worker_id_;
  int64_t heartbeat_ms_ = 10'000;
  std::atomic<bool> draining_{false};
  int jobs_done_ = 0;
};

}  // namespace stitchlab::worker
