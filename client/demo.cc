#include "client/demo.h"

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "client/child_process.h"
#include "client/commands.h"

namespace stitchlab::client {
namespace {

// docs/sweeps/demo.yaml, embedded at build time.
constexpr char kDemoSweep[] =
#include "demo_sweep.inc"
    ;

std::string RandomToken() {
  std::random_device device;
  std::string token;
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  for (int i = 0; i < 32; ++i) token += kAlphabet[device() % 36];
  return token;
}

bool WriteFile(const std::string& path, const std::string& text, mode_t mode) {
  std::ofstream out(path);
  out << text;
  out.close();
  chmod(path.c_str(), mode);
  return static_cast<bool>(out);
}

}  // namespace

int RunDemo(const DemoOptions& options) {
  mkdir(options.dir.c_str(), 0755);
  const std::string stamp = absl::FormatTime("%Y%m%d-%H%M%S", absl::Now(), absl::LocalTimeZone());
  const std::string base = absl::StrCat(options.dir, "/demo-", stamp);
  const std::string db = base + ".db", tokens = base + ".tokens", sweep = base + ".sweep.yaml";
  const std::string user_token = RandomToken(), worker_token = RandomToken();
  if (!WriteFile(
          tokens,
          absl::StrCat("user ", user_token, " demo-user\nworker ", worker_token, " demo-worker\n"),
          0600) ||
      !WriteFile(sweep, kDemoSweep, 0644)) {
    return ReportError(absl::UnavailableError("cannot write into " + options.dir));
  }
  auto stitchlabd = FindExecutable("stitchlabd", {".", "../server"});
  auto worker_bin = FindExecutable("stitchlab-worker", {".", "../worker"});
  if (!stitchlabd.ok()) return ReportError(stitchlabd.status());
  if (!worker_bin.ok()) return ReportError(worker_bin.status());

  std::printf("stitchlab demo: coordinator + 1 worker on a fresh database %s\n", db.c_str());
  std::printf(
      "NOTE: this build's demo sweep runs synthetic `probe` jobs, which exercise the service\n"
      "(queue, leases, heartbeats, checkpoints, blobs, metrics, results) but do no science:\n"
      "the collect/train/sample/analyze runners are not part of this build yet.\n\n");
  auto coordinator =
      ChildProcess::Start({*stitchlabd, "--db", db, "--listen", "127.0.0.1:0", "--tokens", tokens},
                          base + ".stitchlabd.log");
  if (!coordinator.ok()) return ReportError(coordinator.status());
  auto address = coordinator->AwaitLogLine("listening on ", 30'000);
  if (!address.ok()) return ReportError(address.status());
  const std::string coordinator_address(absl::StripAsciiWhitespace(*address));

  auto worker = ChildProcess::Start(
      {*worker_bin, "--coordinator", coordinator_address, "--token", worker_token, "--threads",
       absl::StrCat(options.threads), "--name", "demo-worker"},
      base + ".worker.log");
  if (!worker.ok()) return ReportError(worker.status());

  CliContext cli;
  cli.channel.address = coordinator_address;
  cli.channel.token = user_token;
  const int watched = SweepSubmit(cli, sweep, /*watch=*/true);
  std::printf("\nresults:\n");
  const int listed = Results(cli, "demo-probe", "", "trial");
  worker->Stop(10'000);
  coordinator->Stop(10'000);
  std::printf(
      "\ndatabase: %s (logs: %s.*.log)\n"
      "query it again:\n"
      "  %s --db %s --tokens %s --listen 127.0.0.1:7070 &\n"
      "  %s/stitchlab --coordinator 127.0.0.1:7070 --token %s results demo-probe\n",
      db.c_str(), base.c_str(), stitchlabd->c_str(), db.c_str(), tokens.c_str(),
      SelfDirectory().c_str(), user_token.c_str());
  return watched != 0 ? watched : listed;
}

}  // namespace stitchlab::client
