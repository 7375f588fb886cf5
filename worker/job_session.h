#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "worker/runner.h"
#include "worker/worker_client.h"

namespace stitchlab::worker {

// One leased job on this worker: the JobContext its runner sees, plus the heartbeat thread that
// renews the lease and carries progress. Writes carry the lease token, so a session whose lease
// was lost can no longer change anything. The heartbeat thread runs from construction until
// destruction; the other methods belong to the runner's thread.
class JobSession final : public JobContext {
 public:
  // `client` and `draining` must outlive the session.
  JobSession(WorkerClient* client, std::string worker_id, v1::LeasedJob leased,
             int64_t heartbeat_ms, int threads, const std::atomic<bool>* draining);
  ~JobSession() override;

  const v1::LeasedJob& leased() const override { return leased_; }
  absl::StatusOr<std::string> FetchInput(const std::string& name) override;
  absl::StatusOr<std::string> FetchBlob(const std::string& digest) override;
  absl::StatusOr<std::string> PutBlob(const std::string& data) override;
  void SetProgress(const v1::Progress& progress) override;
  absl::Status ReportMetrics(const std::vector<v1::MetricPoint>& points) override;
  absl::Status SaveCheckpoint(int64_t step, const std::string& data) override;
  bool ShouldStop() const override { return cancelled_ || lease_lost_ || *draining_; }
  int threads() const override { return threads_; }

  bool cancelled() const { return cancelled_; }
  bool lease_lost() const { return lease_lost_; }

 private:
  void HeartbeatLoop();

  WorkerClient* client_;
  const std::string worker_id_;
  const v1::LeasedJob leased_;
  const int64_t heartbeat_ms_;
  const int threads_;
  const std::atomic<bool>* draining_;
  std::atomic<bool> cancelled_{false};
  std::atomic<bool> lease_lost_{false};

  std::mutex mu_;
  std::condition_variable wake_;
  bool stop_heartbeats_ ABSL_GUARDED_BY(mu_) = false;
  v1::Progress progress_ ABSL_GUARDED_BY(mu_);
  bool progress_dirty_ ABSL_GUARDED_BY(mu_) = false;  // progress_ changed since the last beat
  std::thread heartbeat_;
};

}  // namespace stitchlab::worker
