// stitchlab-worker: leases jobs from a coordinator and runs them until told to stop; or, with
// `run`, runs one trial of a sweep file locally without a coordinator.
#include <semaphore.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/strings/str_cat.h"
#include "common/logging.h"
#include "rpc/rpc_client.h"
#include "spdlog/spdlog.h"
#include "sweep/sweep_file.h"
#include "worker/local_run.h"
#include "worker/planner/allocator.h"
#include "worker/study/default_registry.h"
#include "worker/worker.h"

namespace {
sem_t g_stop;
void OnSignal(int) { sem_post(&g_stop); }  // async-signal-safe.
std::atomic<bool> g_local_stop{false};
void OnLocalSignal(int) { g_local_stop = true; }  // lock-free atomic store: signal-safe.

int RunLocally(const std::string& sweep_path, const std::vector<std::string>& set,
               stitchlab::worker::LocalRunOptions options) {
  auto overrides = stitchlab::ParseOverrides(set);
  if (!overrides.ok()) {
    std::fprintf(stderr, "stitchlab-worker run: %s\n",
                 std::string(overrides.status().message()).c_str());
    return 2;
  }
  auto sweep = stitchlab::ParseSweepFile(sweep_path, *overrides);
  if (!sweep.ok()) {
    std::fprintf(stderr, "stitchlab-worker run: %s\n",
                 std::string(sweep.status().message()).c_str());
    return 2;
  }
  std::signal(SIGTERM, OnLocalSignal);
  std::signal(SIGINT, OnLocalSignal);
  options.stop = &g_local_stop;
  auto registry = stitchlab::worker::DefaultRegistry();
  absl::Status status = stitchlab::worker::RunTrialLocally(*sweep, *registry, options);
  if (!status.ok()) {
    std::fprintf(stderr, "stitchlab-worker run: %s\n", status.ToString().c_str());
    return 1;
  }
  return 0;
}

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}
}  // namespace

int main(int argc, char** argv) {
  stitchlab::planner::UseTrainingAllocatorSettings();
  CLI::App app{"stitchlab-worker: runs stitchlab jobs leased from a coordinator"};
  stitchlab::ChannelOptions channel;
  channel.address = Env("STITCHLAB_COORDINATOR");
  channel.token = Env("STITCHLAB_TOKEN");
  stitchlab::worker::WorkerOptions options;
  options.threads = 2;
  app.add_option("--coordinator", channel.address, "HOST:PORT (env STITCHLAB_COORDINATOR)");
  app.add_option("--token", channel.token, "worker bearer token (env STITCHLAB_TOKEN)");
  app.add_option("--threads", options.threads, "threads a job may use")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  int slots = 1;
  app.add_option("--slots", slots,
                 "jobs run at once, each a worker of its own with --threads threads (two "
                 "one-thread jobs use two cores better than one two-thread job)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--max-jobs", options.max_jobs, "exit after this many jobs per slot (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--idle-exit", options.idle_exit_s, "exit after this many idle seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--name", options.name, "name shown by `stitchlab workers`");
  app.add_option("--tls-ca", channel.tls_ca_path, "PEM CA of the coordinator's certificate");
  app.add_option("--tls-cert", channel.tls_cert_path, "PEM client certificate (mutual TLS)");
  app.add_option("--tls-key", channel.tls_key_path, "PEM client key (mutual TLS)");
  std::string log_format_name = "text";
  app.add_option("--log-format", log_format_name, "text or json (one object per line)")
      ->capture_default_str();
  std::string sweep_path;
  stitchlab::worker::LocalRunOptions local;
  app.fallthrough();  // --threads may follow `run`.
  CLI::App* run = app.add_subcommand(
      "run", "run one trial of a sweep file here, without a coordinator (results under --out)");
  run->add_option("sweep", sweep_path, "sweep file (docs/sweep-files.md)")->required();
  run->add_option("--out", local.out_dir, "output folder; a rerun reuses finished jobs")
      ->required();
  run->add_option("--trial", local.trial, "trial index of the expanded sweep")
      ->capture_default_str();
  run->add_option("--stage", local.only_stage, "run only this stage and the stages it needs");
  std::vector<std::string> overrides;
  run->add_option("--set", overrides,
                  "override a value of the file, as `stitchlab sweep submit --set` does")
      ->allow_extra_args(false);
  CLI11_PARSE(app, argc, argv);
  absl::StatusOr<stitchlab::LogFormat> log_format = stitchlab::ParseLogFormat(log_format_name);
  if (!log_format.ok()) {
    std::fprintf(stderr, "stitchlab-worker: %s\n",
                 std::string(log_format.status().message()).c_str());
    return 2;
  }
  stitchlab::ConfigureLogging(*log_format, "stitchlab-worker");
  if (*run) {
    local.threads = options.threads;
    return RunLocally(sweep_path, overrides, local);
  }
  if (channel.token.empty()) {
    std::fprintf(stderr, "stitchlab-worker: --token (or STITCHLAB_TOKEN) is required\n");
    return 2;
  }
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  options.host = host;
  if (options.name.empty()) options.name = std::string(host) + ":" + std::to_string(getpid());

  auto made = stitchlab::MakeChannel(channel);
  if (!made.ok()) {
    std::fprintf(stderr, "stitchlab-worker: %s\n", std::string(made.status().message()).c_str());
    return 2;
  }
  stitchlab::worker::WorkerClient client(*made, channel.token);
  auto registry = stitchlab::worker::DefaultRegistry();
  // One Worker per slot, sharing the channel and the runners; each registers on its own, so the
  // coordinator leases to and tracks each slot as a worker ("NAME/2").
  std::vector<std::unique_ptr<stitchlab::worker::Worker>> workers;
  for (int slot = 1; slot <= slots; ++slot) {
    stitchlab::worker::WorkerOptions slot_options = options;
    if (slots > 1) slot_options.name = absl::StrCat(options.name, "/", slot);
    workers.push_back(
        std::make_unique<stitchlab::worker::Worker>(&client, registry.get(), slot_options));
  }

  sem_init(&g_stop, 0, 0);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  std::thread watcher([&] {
    while (sem_wait(&g_stop) != 0) {
    }
    spdlog::info("signal: draining (no new leases; running jobs checkpoint and are released)");
    for (auto& worker : workers) worker->Drain();
  });
  watcher.detach();

  std::vector<absl::Status> statuses(workers.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < workers.size(); ++i) {
    threads.emplace_back([&, i] { statuses[i] = workers[i]->Run(); });
  }
  for (std::thread& thread : threads) thread.join();
  int jobs_done = 0;
  for (size_t i = 0; i < workers.size(); ++i) {
    jobs_done += workers[i]->jobs_done();
    if (!statuses[i].ok()) {
      std::fprintf(stderr, "stitchlab-worker: %s\n", statuses[i].ToString().c_str());
      return 1;
    }
  }
  spdlog::info("exiting after {} jobs", jobs_done);
  return 0;
}
