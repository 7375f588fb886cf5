#pragma once

#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "client/child_process.h"
#include "gtest/gtest.h"
#include "httplib.h"
#include "rpc/rpc_client.h"
#include "stitchlab/v1/service.grpc.pb.h"
#include "testing/coordinator_fixture.h"
#include "testing/temp_dir.h"

namespace stitchlab::testing {

// Real processes on loopback: one stitchlabd and any number of stitchlab-worker processes,
// and `stitchlab` CLI runs, built by this tree (paths from the STITCHLABD, STITCHLAB_WORKER and
// STITCHLAB_CLI compile definitions).
class Cluster {
 public:
  explicit Cluster(const TempDir& dir) : dir_(dir) {}

  // Starts stitchlabd on `listen` (default: a free port); after a crash, pass address() to
  // restart it where the workers expect it.
  void StartCoordinator(int lease_seconds, const std::string& listen = "127.0.0.1:0") {
    std::ofstream(dir_.File("tokens")) << TokensFileText();
    auto started = client::ChildProcess::Start(
        {STITCHLABD, "--db", dir_.File("cluster.db"), "--listen", listen, "--tokens",
         dir_.File("tokens"), "--lease-seconds", std::to_string(lease_seconds),
         "--reap-interval-ms", "200", "--metrics-listen", "127.0.0.1:0"},
        dir_.File("stitchlabd-" + std::to_string(++coordinator_starts_) + ".log"));
    ASSERT_TRUE(started.ok()) << started.status();
    coordinator_ = std::make_unique<client::ChildProcess>(*std::move(started));
    auto address = coordinator_->AwaitLogLine("listening on ", 20'000);
    ASSERT_TRUE(address.ok()) << address.status();
    address_ = std::string(absl::StripAsciiWhitespace(*address));
    auto metrics = coordinator_->AwaitLogLine("metrics on http://", 20'000);
    ASSERT_TRUE(metrics.ok()) << metrics.status();
    metrics_address_ =
        std::string(absl::StripSuffix(absl::StripAsciiWhitespace(*metrics), "/metrics"));
    ChannelOptions channel;
    channel.address = address_;
    user_ = v1::UserService::NewStub(*MakeChannel(channel));
  }

  // Runs the `stitchlab` CLI to completion; returns its exit code and fills `output` with its
  // stdout and stderr.
  int RunCli(std::vector<std::string> args, std::string* output,
             const std::string& token = kUserToken) {
    std::vector<std::string> argv = {STITCHLAB_CLI, "--coordinator", address_, "--token", token};
    argv.insert(argv.end(), args.begin(), args.end());
    const std::string log = dir_.File("cli-" + std::to_string(++cli_runs_) + ".log");
    auto started = client::ChildProcess::Start(argv, log);
    EXPECT_TRUE(started.ok()) << started.status();
    const int code = started->Wait(120'000).value_or(-1);
    std::ifstream in(log);
    output->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return code;
  }

  // Starts a worker named `name`; returns its index in workers().
  size_t StartWorker(const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv = {STITCHLAB_WORKER,
                                     "--coordinator",
                                     address_,
                                     "--token",
                                     kWorkerToken,
                                     "--threads",
                                     "1",
                                     "--name",
                                     name};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto started = client::ChildProcess::Start(argv, dir_.File(name + ".log"));
    EXPECT_TRUE(started.ok()) << started.status();
    workers_.push_back(std::make_unique<client::ChildProcess>(*std::move(started)));
    return workers_.size() - 1;
  }

  client::ChildProcess& worker(size_t i) { return *workers_[i]; }
  client::ChildProcess& coordinator() { return *coordinator_; }
  v1::UserService::Stub& user() { return *user_; }
  const std::string& address() const { return address_; }

  // GET /metrics from the coordinator's operator endpoint; empty on failure.
  std::string ScrapeMetrics() {
    const size_t colon = metrics_address_.rfind(':');
    httplib::Client http(metrics_address_.substr(0, colon),
                         std::stoi(metrics_address_.substr(colon + 1)));
    httplib::Result response = http.Get("/metrics");
    return response && response->status == 200 ? response->body : "";
  }

  static std::unique_ptr<grpc::ClientContext> UserContext() {
    auto context = std::make_unique<grpc::ClientContext>();
    PrepareContext(context.get(), kUserToken, 30'000);
    return context;
  }

 private:
  const TempDir& dir_;
  std::unique_ptr<client::ChildProcess> coordinator_;
  std::vector<std::unique_ptr<client::ChildProcess>> workers_;
  std::unique_ptr<v1::UserService::Stub> user_;
  std::string address_;
  std::string metrics_address_;
  int coordinator_starts_ = 0;
  int cli_runs_ = 0;
};

}  // namespace stitchlab::testing
