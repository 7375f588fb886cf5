#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/service.pb.h"

namespace stitchlab::worker {

// What a running job may ask of the worker. Implemented by the worker's job session (against a
// coordinator) and by local runs. Methods may be called from the runner's thread only.
class JobContext {
 public:
  virtual ~JobContext() = default;
  virtual const v1::LeasedJob& leased() const = 0;
  // Fetches (and verifies) an input blob named in leased().inputs(), or any digest.
  virtual absl::StatusOr<std::string> FetchInput(const std::string& name) = 0;
  virtual absl::StatusOr<std::string> FetchBlob(const std::string& digest) = 0;
  // Uploads a blob and returns its digest.
  virtual absl::StatusOr<std::string> PutBlob(const std::string& data) = 0;
  // Published with the next heartbeat.
  virtual void SetProgress(const v1::Progress& progress) = 0;
  virtual absl::Status ReportMetrics(const std::vector<v1::MetricPoint>& points) = 0;
  // Uploads a checkpoint; a retry of this job starts from the newest (leased().resume_checkpoint).
  virtual absl::Status SaveCheckpoint(int64_t step, const std::string& data) = 0;
  // True once the job should stop: cancelled, lease lost, or the worker is shutting down. A
  // runner checks it between steps, saves a checkpoint if it can, and returns.
  virtual bool ShouldStop() const = 0;
  virtual int threads() const = 0;
};

struct JobOutcome {
  std::map<std::string, std::string> outputs;  // name → digest of an uploaded blob.
  v1::JobResult result;
};

// Runs one kind of job. Errors: INVALID_ARGUMENT, UNIMPLEMENTED, OUT_OF_RANGE and
// FAILED_PRECONDITION mean the spec itself cannot succeed and are not retried; any other error
// is retried by the coordinator. Runners are stateless and may run jobs on several threads.
class Runner {
 public:
  virtual ~Runner() = default;
  virtual absl::StatusOr<JobOutcome> Run(JobContext& context) = 0;
};

bool IsRetryable(const absl::Status& status);

// Job kind → runner. Filled at start-up, read-only afterwards.
class RunnerRegistry {
 public:
  void Register(v1::JobKind kind, std::unique_ptr<Runner> runner);
  Runner* Find(v1::JobKind kind) const;
  std::vector<v1::JobKind> kinds() const;

 private:
  std::map<v1::JobKind, std::unique_ptr<Runner>> runners_;
};

}  // namespace stitchlab::worker
