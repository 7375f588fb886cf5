#include "worker/job_session.h"

#include "absl/strings/str_cat.h"
#include "common/logging.h"
#include "spdlog/spdlog.h"

namespace stitchlab::worker {

JobSession::JobSession(WorkerClient* client, std::string worker_id, v1::LeasedJob leased,
                       int64_t heartbeat_ms, int threads, const std::atomic<bool>* draining)
    : client_(client),
      worker_id_(std::move(worker_id)),
      leased_(std::move(leased)),
      heartbeat_ms_(heartbeat_ms),
      threads_(threads),
      draining_(draining) {
  heartbeat_ = std::thread([this] { HeartbeatLoop(); });
}

JobSession::~JobSession() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_heartbeats_ = true;
  }
  wake_.notify_all();
  heartbeat_.join();
}

void JobSession::HeartbeatLoop() {
  ScopedLogContext log_context(leased_.job().id(), leased_.job().attempt());
  // Beats every heartbeat_ms, and sooner (at most once a second) when progress changed, so
  // watchers see progress live without a beat per training step.
  const auto progress_gap = std::chrono::milliseconds(std::min<int64_t>(1000, heartbeat_ms_));
  auto last_beat = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_heartbeats_) {
    wake_.wait_until(lock, last_beat + std::chrono::milliseconds(heartbeat_ms_), [&] {
      return stop_heartbeats_ ||
             (progress_dirty_ && std::chrono::steady_clock::now() >= last_beat + progress_gap);
    });
    if (stop_heartbeats_) break;
    if (progress_dirty_ && std::chrono::steady_clock::now() < last_beat + progress_gap) {
      wake_.wait_until(lock, last_beat + progress_gap, [&] { return stop_heartbeats_; });
      if (stop_heartbeats_) break;
    }
    v1::HeartbeatRequest request;
    request.set_worker_id(worker_id_);
    request.set_job_id(leased_.job().id());
    request.set_token(leased_.job().lease().token());
    *request.mutable_progress() = progress_;
    progress_dirty_ = false;
    last_beat = std::chrono::steady_clock::now();
    lock.unlock();
    absl::StatusOr<v1::HeartbeatResponse> reply = client_->Heartbeat(request);
    lock.lock();
    if (reply.ok()) {
      if (reply->cancel()) cancelled_ = true;
    } else if (absl::IsFailedPrecondition(reply.status()) || absl::IsNotFound(reply.status())) {
      spdlog::warn("job {}: lease lost: {}", leased_.job().id(), reply.status().ToString());
      lease_lost_ = true;
    } else {
      spdlog::warn("job {}: heartbeat failed: {}", leased_.job().id(), reply.status().ToString());
    }
  }
}

absl::StatusOr<std::string> JobSession::FetchInput(const std::string& name) {
  auto it = leased_.inputs().find(name);
  if (it == leased_.inputs().end()) {
    return absl::FailedPreconditionError(
        absl::StrCat("job ", leased_.job().id(), ": no input named '", name, "'"));
  }
  return FetchBlob(it->second);
}

absl::StatusOr<std::string> JobSession::FetchBlob(const std::string& digest) {
  return client_->GetBlob(digest, leased_.job().id(), leased_.job().lease().token());
}

absl::StatusOr<std::string> JobSession::PutBlob(const std::string& data) {
  return client_->PutBlob(data);
}

void JobSession::SetProgress(const v1::Progress& progress) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    progress_ = progress;
    progress_dirty_ = true;
  }
  wake_.notify_all();
}

absl::Status JobSession::ReportMetrics(const std::vector<v1::MetricPoint>& points) {
  v1::ReportMetricsRequest request;
  request.set_job_id(leased_.job().id());
  request.set_token(leased_.job().lease().token());
  for (const v1::MetricPoint& p : points) *request.add_points() = p;
  return client_->ReportMetrics(request);
}

absl::Status JobSession::SaveCheckpoint(int64_t step, const std::string& data) {
  absl::StatusOr<std::string> digest = client_->PutBlob(data);
  if (!digest.ok()) return digest.status();
  v1::SaveCheckpointRequest request;
  request.set_job_id(leased_.job().id());
  request.set_token(leased_.job().lease().token());
  request.set_step(step);
  request.set_digest(*digest);
  return client_->SaveCheckpoint(request);
}

}  // namespace stitchlab::worker
