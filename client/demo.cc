#include "client/demo.h"

#include <signal.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/strip.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "client/child_process.h"
#include "client/commands.h"
#include "client/report.h"
#include "report/verdict.h"
#include "sweep/sweep_file.h"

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

// "training ran at 15.4 steps/s (eqnet), 10.9 (unet), one thread each": the rates the train
// jobs measured, which say how this machine's day compares with docs/demo.md's.
std::string TrainingRates(const report::SweepRun& run, int threads) {
  std::vector<std::string> rates;
  for (const report::TrialGroup& group : run.groups) {
    const metrics::MeanInterval rate = group.Value(v1::JOB_KIND_TRAIN, "steps_per_second");
    if (rate.n == 0) continue;
    rates.push_back(
        absl::StrFormat(rates.empty() ? "%.1f steps/s (%s)" : "%.1f (%s)", rate.mean, group.label));
  }
  if (rates.empty()) return "no train job reported its rate";
  return absl::StrCat("training ran at ", absl::StrJoin(rates, ", "), ", ",
                      threads == 1 ? "one thread" : absl::StrCat(threads, " threads"), " each");
}

}  // namespace

int RunDemo(const DemoOptions& options) {
  mkdir(options.dir.c_str(), 0755);
  const std::string stamp = absl::FormatTime("%Y%m%d-%H%M%S", absl::Now(), absl::LocalTimeZone());
  const std::string base = absl::StrCat(options.dir, "/demo-", stamp);
  const std::string db = base + ".db", tokens = base + ".tokens";
  const std::string sweep = options.sweep_file.empty() ? base + ".sweep.yaml" : options.sweep_file;
  const std::string user_token = RandomToken(), worker_token = RandomToken();
  if (!WriteFile(
          tokens,
          absl::StrCat("user ", user_token, " demo-user\nworker ", worker_token, " demo-worker\n"),
          0600) ||
      (options.sweep_file.empty() && !WriteFile(sweep, kDemoSweep, 0644))) {
    return ReportError(absl::UnavailableError("cannot write into " + options.dir));
  }
  auto stitchlabd = FindExecutable("stitchlabd", {".", "../server"});
  auto worker_bin = FindExecutable("stitchlab-worker", {".", "../worker"});
  if (!stitchlabd.ok()) return ReportError(stitchlabd.status());
  if (!worker_bin.ok()) return ReportError(worker_bin.status());

  absl::StatusOr<std::vector<SweepOverride>> overrides = ParseOverrides(options.overrides);
  if (!overrides.ok()) return ReportError(overrides.status());
  absl::StatusOr<v1::SweepSpec> parsed = ParseSweepFile(sweep, *overrides);
  if (!parsed.ok()) return ReportError(parsed.status());
  const absl::Time start = absl::Now();
  std::printf(
      "stitchlab demo: coordinator + 1 worker (%d job%s at once, %d thread%s each) on a fresh "
      "database %s\n",
      options.slots, options.slots == 1 ? "" : "s", options.threads,
      options.threads == 1 ? "" : "s", db.c_str());
  if (options.sweep_file.empty()) {
    std::printf(
        "The demo study: Maze 5x5, Eq-Net vs U-Net: collect 50 demonstrations, train each\n"
        "planner, sample and execute plans, measure novelty and completion, analyse receptive\n"
        "fields. It is a CPU-minutes miniature of the paper's runs; docs/demo.md gives its scale,\n"
        "how its settings were chosen, and three runs of it.\n\n");
  }
  std::vector<std::string> argv = {*stitchlabd,   "--db",     db,    "--listen",
                                   "127.0.0.1:0", "--tokens", tokens};
  if (!options.ui_listen.empty()) {
    argv.insert(argv.end(), {"--http-listen", options.ui_listen});
  }
  auto coordinator = ChildProcess::Start(argv, base + ".stitchlabd.log");
  if (!coordinator.ok()) return ReportError(coordinator.status());
  auto address = coordinator->AwaitLogLine("listening on ", 30'000);
  if (!address.ok()) return ReportError(address.status());
  const std::string coordinator_address(absl::StripAsciiWhitespace(*address));
  std::string dashboard;
  if (!options.ui_listen.empty()) {
    auto url = coordinator->AwaitLogLine("dashboard on ", 30'000);
    if (!url.ok()) return ReportError(url.status());
    dashboard = std::string(absl::StripAsciiWhitespace(*url));
    std::printf("dashboard: %s (sign in with the user token %s)\n\n", dashboard.c_str(),
                user_token.c_str());
    std::fflush(stdout);
  }

  auto worker =
      ChildProcess::Start({*worker_bin, "--coordinator", coordinator_address, "--token",
                           worker_token, "--threads", absl::StrCat(options.threads), "--slots",
                           absl::StrCat(options.slots), "--name", "demo-worker"},
                          base + ".worker.log");
  if (!worker.ok()) return ReportError(worker.status());

  CliContext cli;
  cli.channel.address = coordinator_address;
  cli.channel.token = user_token;
  cli.progress = options.progress;
  const int watched = SweepSubmit(cli, sweep, /*watch=*/true, options.overrides,
                                  options.sweep_file.empty() ? "docs/sweeps/demo.yaml" : "");
  int listed = 0;
  ReportOptions report;
  report.sweep = parsed->name();
  report.out_dir = base + ".report";
  absl::StatusOr<report::SweepRun> run = WriteReport(cli, report);
  if (run.ok()) {
    std::printf("\nper configuration (mean over seeds):\n%s\nreport: %s/report.md\n",
                SummaryTable(*run, "table").c_str(), report.out_dir.c_str());
    std::printf("\nwhat this run measured:\n%s",
                report::VerdictText(report::Verdicts(*run)).c_str());
    std::printf("\nwall time %s; %s\n",
                absl::FormatDuration(absl::Trunc(absl::Now() - start, absl::Seconds(1))).c_str(),
                TrainingRates(*run, options.threads).c_str());
  } else {
    listed = ReportError(run.status());
  }
  worker->Stop(10'000);
  if (!dashboard.empty()) {
    std::printf("\ndashboard: %s (user token %s); Ctrl-C stops it\n", dashboard.c_str(),
                user_token.c_str());
    std::fflush(stdout);
    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop, nullptr);
    int signal_number = 0;
    sigwait(&stop, &signal_number);
  }
  coordinator->Stop(10'000);
  // A coordinator on a port the kernel picks (a fixed one may be taken), found again from its
  // "listening on HOST:PORT" line.
  const std::string query_log = base + ".query.log";
  std::printf(
      "\ndatabase: %s (logs: %s.*.log)\n"
      "query it again (a coordinator on a free port, then the results):\n"
      "  %s --db %s --tokens %s --listen 127.0.0.1:0 > %s 2>&1 &\n"
      "  until addr=$(sed -n 's/.*listening on //p' %s) && [ -n \"$addr\" ]; do sleep 0.2; done\n"
      "  %s/stitchlab --coordinator \"$addr\" --token %s results %s\n",
      db.c_str(), base.c_str(), stitchlabd->c_str(), db.c_str(), tokens.c_str(), query_log.c_str(),
      query_log.c_str(), SelfDirectory().c_str(), user_token.c_str(), parsed->name().c_str());
  return watched != 0 ? watched : listed;
}

}  // namespace stitchlab::client
