#pragma once

#include <memory>
#include <string>

#include "gtest/gtest.h"
#include "rpc/rpc_client.h"
#include "server/coordinator.h"
#include "stitchlab/v1/service.grpc.pb.h"
#include "testing/temp_dir.h"

namespace stitchlab::testing {

inline constexpr char kUserToken[] = "user-token-0123456789";
inline constexpr char kWorkerToken[] = "worker-token-0123456789";
inline constexpr char kAdminToken[] = "admin-token-0123456789";

inline std::string TokensFileText() {
  return std::string("user ") + kUserToken + "\nworker " + kWorkerToken + "\nadmin " + kAdminToken +
         "\n";
}

// A real coordinator on a loopback port over a fresh SQLite file, with stubs for both services.
class CoordinatorFixture : public ::testing::Test {
 protected:
  void SetUp() override { StartCoordinator(); }
  virtual void Customize(server::CoordinatorOptions& options) {}

  // Starts the coordinator on dir_'s database file, first stopping one that runs (a restart
  // on the same file, with whatever Customize sets now).
  void StartCoordinator() {
    user_.reset();
    worker_.reset();
    channel_.reset();
    coordinator_.reset();
    server::CoordinatorOptions options;
    options.db_path = dir_.File("coordinator.db");
    options.tokens = *server::TokenTable::Parse(TokensFileText(), "tokens");
    options.scheduler.lease_ms = 2000;
    options.scheduler.heartbeat_ms = 200;
    options.max_blob_bytes = 64 << 20;
    Customize(options);
    auto started = server::Coordinator::Start(std::move(options), SystemClock::Get());
    ASSERT_TRUE(started.ok()) << started.status();
    coordinator_ = *std::move(started);
    ChannelOptions channel;
    channel.address = coordinator_->address();
    auto made = MakeChannel(channel);
    ASSERT_TRUE(made.ok());
    channel_ = *made;
    user_ = v1::UserService::NewStub(channel_);
    worker_ = v1::WorkerService::NewStub(channel_);
  }

  // A call context carrying `token` (empty: none).
  static std::unique_ptr<grpc::ClientContext> Context(const std::string& token) {
    auto context = std::make_unique<grpc::ClientContext>();
    if (!token.empty()) PrepareContext(context.get(), token, 30'000);
    return context;
  }

  // Registers a worker with the worker token; its id.
  std::string RegisterWorker(const std::string& name = "test") {
    v1::RegisterRequest request;
    request.set_name(name);
    v1::RegisterResponse response;
    EXPECT_TRUE(worker_->Register(Context(kWorkerToken).get(), request, &response).ok());
    return response.worker_id();
  }
  // One Lease call for `worker` (expected to succeed; the reply may hold no job).
  v1::LeaseResponse Lease(const std::string& worker) {
    v1::LeaseRequest request;
    request.set_worker_id(worker);
    v1::LeaseResponse response;
    EXPECT_TRUE(worker_->Lease(Context(kWorkerToken).get(), request, &response).ok());
    return response;
  }

  TempDir dir_;
  std::unique_ptr<server::Coordinator> coordinator_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::UserService::Stub> user_;
  std::unique_ptr<v1::WorkerService::Stub> worker_;
};

}  // namespace stitchlab::testing
