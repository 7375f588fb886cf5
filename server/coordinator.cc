#include "server/coordinator.h"

#include <chrono>
#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "grpcpp/security/server_credentials.h"
#include "grpcpp/server_builder.h"
#include "spdlog/spdlog.h"
#include "storage/blob_store.h"

namespace stitchlab::server {
namespace {

absl::StatusOr<std::string> ReadFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat(what, " ", path, " cannot be read"));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> Credentials(const TlsOptions& tls) {
  if (tls.cert_path.empty() && tls.key_path.empty()) return grpc::InsecureServerCredentials();
  if (tls.cert_path.empty() || tls.key_path.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together");
  }
  grpc::SslServerCredentialsOptions ssl;
  absl::StatusOr<std::string> cert = ReadFile(tls.cert_path, "TLS certificate");
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadFile(tls.key_path, "TLS key");
  if (!key.ok()) return key.status();
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  if (!tls.client_ca_path.empty()) {
    absl::StatusOr<std::string> ca = ReadFile(tls.client_ca_path, "client CA");
    if (!ca.ok()) return ca.status();
    ssl.pem_root_certs = *ca;
    ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(ssl);
}

}  // namespace

bool IsLoopbackAddress(const std::string& host_port) {
  std::string host = host_port.substr(0, host_port.rfind(':'));
  if (absl::StartsWith(host, "[") && absl::EndsWith(host, "]")) {
    host = host.substr(1, host.size() - 2);
  }
  return host == "localhost" || host == "::1" || absl::StartsWith(host, "127.");
}

absl::StatusOr<std::unique_ptr<Coordinator>> Coordinator::Start(CoordinatorOptions options,
                                                                const Clock* clock) {
  // Lock order is simple (the database lock, then the change lock, never the reverse), and
  // absl's run-time deadlock detection costs several percent of the queue's throughput.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  if (!options.allow_remote && !IsLoopbackAddress(options.listen)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--listen ", options.listen,
                     " is not a loopback address; pass --allow-remote to serve "
                     "other machines (and use TLS)"));
  }
  if (!options.metrics_listen.empty() && !options.allow_remote &&
      !IsLoopbackAddress(options.metrics_listen)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--metrics-listen ", options.metrics_listen,
        " is not a loopback address; pass --allow-remote to expose metrics to other machines"));
  }
  if (!options.http_listen.empty() && !options.allow_remote &&
      !IsLoopbackAddress(options.http_listen)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--http-listen ", options.http_listen,
        " is not a loopback address; pass --allow-remote to serve the dashboard to other "
        "machines (and use TLS)"));
  }
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = Credentials(options.tls);
  if (!credentials.ok()) return credentials.status();

  std::unique_ptr<Coordinator> c(new Coordinator(std::move(options)));
  c->clock_ = clock;
  storage::DatabaseOptions db_options;
  db_options.read_only = c->options_.read_only;
  db_options.max_bytes = c->options_.max_db_bytes;
  absl::StatusOr<std::unique_ptr<storage::Database>> db =
      storage::Database::Open(c->options_.db_path, db_options);
  if (!db.ok()) return db.status();
  c->db_ = *std::move(db);
  c->scheduler_ = std::make_unique<Scheduler>(c->db_.get(), clock, c->options_.scheduler);
  c->catalog_ = std::make_unique<Catalog>(c->db_.get());
  c->user_service_ = std::make_unique<UserService>(c->scheduler_.get(), c->catalog_.get(),
                                                   c->db_.get(), &c->options_.tokens);
  c->worker_service_ = std::make_unique<WorkerService>(
      c->scheduler_.get(), c->db_.get(), clock, &c->options_.tokens, c->options_.max_blob_bytes);

  // Leases that expired while the coordinator was down go back to the queue before any worker
  // can lease; leases still valid are honoured.
  if (!c->options_.read_only) {
    absl::StatusOr<int> reaped = c->scheduler_->ReapExpiredLeases();
    if (!reaped.ok()) return reaped.status();
    if (*reaped > 0) spdlog::info("start-up: {} expired leases returned to the queue", *reaped);
  }

  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(c->options_.listen, *credentials, &port);
  builder.RegisterService(c->user_service_.get());
  builder.RegisterService(c->worker_service_.get());
  builder.SetMaxReceiveMessageSize(8 << 20);
  builder.SetMaxSendMessageSize(8 << 20);
  c->server_ = builder.BuildAndStart();
  if (c->server_ == nullptr || port == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on ", c->options_.listen));
  }
  const std::string host = c->options_.listen.substr(0, c->options_.listen.rfind(':'));
  c->address_ = absl::StrCat(host, ":", port);
  if (!c->options_.metrics_listen.empty()) {
    c->operator_metrics_ =
        std::make_unique<OperatorMetrics>(c->db_.get(), clock, c->options_.scheduler.lease_ms);
    absl::StatusOr<std::unique_ptr<MetricsHttpServer>> http = MetricsHttpServer::Start(
        c->options_.metrics_listen, [raw = c->operator_metrics_.get()] { return raw->Render(); });
    if (!http.ok()) return http.status();
    c->metrics_http_ = *std::move(http);
  }
  if (!c->options_.http_listen.empty()) {
    DashboardOptions dashboard;
    dashboard.listen = c->options_.http_listen;
    dashboard.cert_path = c->options_.tls.cert_path;
    dashboard.key_path = c->options_.tls.key_path;
    dashboard.lease_ms = c->options_.scheduler.lease_ms;
    absl::StatusOr<std::unique_ptr<Dashboard>> started =
        Dashboard::Start(dashboard, c->catalog_.get(), c->scheduler_.get(), c->db_.get(),
                         &c->options_.tokens, clock);
    if (!started.ok()) return started.status();
    c->dashboard_ = *std::move(started);
  }
  if (!c->options_.read_only) c->reaper_ = std::thread([raw = c.get()] { raw->ReapLoop(); });
  return c;
}

void Coordinator::ReapLoop() {
  int64_t last_gc_ms = clock_->NowMs(), last_checkpoint_ms = clock_->NowMs();
  while (!stopping_.load()) {
    if (clock_->NowMs() - last_checkpoint_ms >= options_.checkpoint_interval_ms) {
      last_checkpoint_ms = clock_->NowMs();
      if (absl::Status s = db_->Checkpoint(); !s.ok()) spdlog::warn("checkpoint: {}", s.ToString());
    }
    if (clock_->NowMs() - last_gc_ms >= options_.blob_gc_interval_ms) {
      last_gc_ms = clock_->NowMs();
      storage::BlobStore blobs(db_.get());
      absl::StatusOr<int> collected = db_->Transaction(
          [&] { return blobs.CollectGarbage(last_gc_ms, options_.blob_gc_grace_ms); });
      if (!collected.ok()) {
        spdlog::warn("blob gc: {}", collected.status().ToString());
      } else if (*collected > 0) {
        spdlog::info("blob gc: {} unreferenced blobs deleted", *collected);
      }
    }
    absl::StatusOr<int> reaped = scheduler_->ReapExpiredLeases();
    if (!reaped.ok()) {
      spdlog::warn("reaper: {}", reaped.status().ToString());
    } else if (*reaped > 0) {
      spdlog::info("reaper: {} expired leases returned to the queue", *reaped);
    }
    for (int64_t slept = 0; slept < options_.reap_interval_ms && !stopping_.load(); slept += 50) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
}

void Coordinator::Shutdown(int64_t grace_ms) {
  if (stopping_.exchange(true)) return;
  // Start() may have failed part way: only what was built is stopped.
  if (server_) {
    server_->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(grace_ms));
  }
  if (reaper_.joinable()) reaper_.join();
  metrics_http_.reset();
  dashboard_.reset();
  if (db_) db_->Checkpoint(/*truncate=*/true).IgnoreError();
}

void Coordinator::Wait() { server_->Wait(); }

Coordinator::~Coordinator() { Shutdown(0); }

}  // namespace stitchlab::server
