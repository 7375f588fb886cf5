#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "common/clock.h"
#include "grpcpp/server.h"
#include "server/auth.h"
#include "server/catalog.h"
#include "server/dashboard.h"
#include "server/metrics_http.h"
#include "server/operator_metrics.h"
#include "server/scheduler.h"
#include "server/user_service.h"
#include "server/worker_service.h"
#include "storage/database.h"

namespace stitchlab::server {

struct TlsOptions {
  std::string cert_path;       // PEM server certificate; empty: plaintext.
  std::string key_path;        // PEM private key.
  std::string client_ca_path;  // PEM CA; set: clients must present a certificate it signed.
};

struct CoordinatorOptions {
  std::string db_path;
  // Serve an existing database without changing it (queries, results, blobs, metrics); new
  // work, leases and every other write are refused with FAILED_PRECONDITION.
  bool read_only = false;
  // Cap on the database file; 0: none. Past it (or on a full disk) writes are refused with
  // RESOURCE_EXHAUSTED and what was committed stays as it was.
  int64_t max_db_bytes = 0;
  std::string listen = "127.0.0.1:0";
  bool allow_remote = false;  // listening beyond loopback must be asked for.
  TokenTable tokens;
  TlsOptions tls;
  SchedulerOptions scheduler;
  int64_t reap_interval_ms = 1000;
  // The write-ahead log is copied into the database file this often (off the request path).
  int64_t checkpoint_interval_ms = 5000;
  // Blobs no job output or checkpoint references, older than the grace period (an upload whose
  // job has not completed yet), are deleted this often.
  int64_t blob_gc_interval_ms = 10 * 60 * 1000;
  int64_t blob_gc_grace_ms = 60 * 60 * 1000;
  int64_t max_blob_bytes = int64_t{4} << 30;
  // HOST:PORT of the operators' HTTP endpoint (/metrics, /healthz); empty: none.
  std::string metrics_listen;
  // HOST:PORT of the web dashboard (server/dashboard.h); empty: none. HTTPS with `tls`'s
  // certificate and key when those are set.
  std::string http_listen;
};

// The coordinator process's parts wired together: the database, the scheduler, both services on
// one gRPC server, the operators' metrics endpoint, and the housekeeping thread that returns
// expired leases to the queue (also run once at start-up, before the first lease) and collects
// unreferenced blobs. Used by stitchlabd, tests and benchmarks alike.
class Coordinator {
 public:
  // `clock` must outlive the coordinator.
  static absl::StatusOr<std::unique_ptr<Coordinator>> Start(CoordinatorOptions options,
                                                            const Clock* clock);
  ~Coordinator();

  // "127.0.0.1:PORT", with the port actually bound.
  const std::string& address() const { return address_; }
  // "HOST:PORT" of the metrics endpoint; empty when none was asked for.
  std::string metrics_address() const { return metrics_http_ ? metrics_http_->address() : ""; }
  // "HOST:PORT" of the dashboard; empty when none was asked for.
  std::string http_address() const { return dashboard_ ? dashboard_->address() : ""; }
  Scheduler& scheduler() { return *scheduler_; }
  storage::Database& database() { return *db_; }

  // Stops accepting calls, finishes those in flight (up to `grace_ms`), stops the reaper.
  void Shutdown(int64_t grace_ms = 2000);
  void Wait();

 private:
  explicit Coordinator(CoordinatorOptions options) : options_(std::move(options)) {}
  void ReapLoop();

  CoordinatorOptions options_;
  const Clock* clock_ = nullptr;
  std::unique_ptr<storage::Database> db_;
  std::unique_ptr<Scheduler> scheduler_;
  std::unique_ptr<Catalog> catalog_;
  std::unique_ptr<UserService> user_service_;
  std::unique_ptr<WorkerService> worker_service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<OperatorMetrics> operator_metrics_;
  std::unique_ptr<MetricsHttpServer> metrics_http_;
  std::unique_ptr<Dashboard> dashboard_;
  std::string address_;
  std::atomic<bool> stopping_{false};
  std::thread reaper_;
};

// True for 127.0.0.0/8, ::1 and localhost.
bool IsLoopbackAddress(const std::string& host_port);

}  // namespace stitchlab::server
