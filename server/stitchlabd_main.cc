// stitchlabd: the coordinator. Parses flags, starts the Coordinator, waits for SIGINT/SIGTERM.
#include <semaphore.h>

#include <csignal>
#include <cstdio>

#include "CLI/CLI.hpp"
#include "common/clock.h"
#include "common/logging.h"
#include "server/coordinator.h"
#include "spdlog/spdlog.h"

namespace {
sem_t g_stop;
void OnSignal(int) { sem_post(&g_stop); }  // async-signal-safe.
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stitchlabd: the stitchlab coordinator"};
  stitchlab::server::CoordinatorOptions options;
  std::string tokens_path;
  app.add_option("--db", options.db_path, "SQLite database file (created if missing)")->required();
  app.add_option("--listen", options.listen, "HOST:PORT to serve on; port 0 picks a free one")
      ->capture_default_str();
  app.add_option("--tokens", tokens_path, "file of 'ROLE TOKEN [NAME]' lines")->required();
  app.add_flag("--allow-remote", options.allow_remote, "listen beyond loopback");
  app.add_flag("--read-only", options.read_only,
               "serve an existing database without changing it (no new work)");
  int64_t max_db_mib = 0;
  app.add_option("--max-db-mib", max_db_mib,
                 "cap on the database file in MiB; past it writes are refused (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--tls-cert", options.tls.cert_path, "PEM server certificate");
  app.add_option("--tls-key", options.tls.key_path, "PEM server key");
  app.add_option("--tls-client-ca", options.tls.client_ca_path,
                 "PEM CA that client certificates must chain to (mutual TLS)");
  app.add_option("--metrics-listen", options.metrics_listen,
                 "HOST:PORT for Prometheus metrics (GET /metrics) and GET /healthz");
  app.add_option("--http-listen", options.http_listen,
                 "HOST:PORT for the web dashboard (HTTPS with --tls-cert and --tls-key)");
  std::string log_format_name = "text";
  app.add_option("--log-format", log_format_name, "text or json (one object per line)")
      ->capture_default_str();
  int lease_seconds = 30;
  app.add_option("--lease-seconds", lease_seconds, "lease length; heartbeats every third of it")
      ->check(CLI::Range(1, 86'400))
      ->capture_default_str();
  app.add_option("--reap-interval-ms", options.reap_interval_ms, "expired-lease scan period")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  absl::StatusOr<stitchlab::LogFormat> log_format = stitchlab::ParseLogFormat(log_format_name);
  if (!log_format.ok()) {
    std::fprintf(stderr, "stitchlabd: %s\n", std::string(log_format.status().message()).c_str());
    return 2;
  }
  stitchlab::ConfigureLogging(*log_format, "stitchlabd");

  auto tokens = stitchlab::server::TokenTable::Load(tokens_path);
  if (!tokens.ok()) {
    std::fprintf(stderr, "stitchlabd: %s\n", std::string(tokens.status().message()).c_str());
    return 2;
  }
  options.tokens = *std::move(tokens);
  options.max_db_bytes = max_db_mib << 20;
  options.scheduler.lease_ms = int64_t{lease_seconds} * 1000;
  options.scheduler.heartbeat_ms = std::max<int64_t>(100, options.scheduler.lease_ms / 3);

  sem_init(&g_stop, 0, 0);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  auto coordinator = stitchlab::server::Coordinator::Start(options, stitchlab::SystemClock::Get());
  if (!coordinator.ok()) {
    std::fprintf(stderr, "stitchlabd: %s\n", std::string(coordinator.status().message()).c_str());
    return 1;
  }
  spdlog::info("listening on {}", (*coordinator)->address());
  if (!(*coordinator)->http_address().empty()) {
    spdlog::info("dashboard on {}://{}/", options.tls.cert_path.empty() ? "http" : "https",
                 (*coordinator)->http_address());
  }
  if (!(*coordinator)->metrics_address().empty()) {
    spdlog::info("metrics on http://{}/metrics", (*coordinator)->metrics_address());
  }
  std::fflush(stdout);
  while (sem_wait(&g_stop) != 0) {
  }
  spdlog::info("shutting down");
  (*coordinator)->Shutdown();
  return 0;
}
