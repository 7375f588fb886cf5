#include "bench/queue_bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "rpc/blob_stream.h"
#include "rpc/rpc_client.h"
#include "server/coordinator.h"
#include "spdlog/spdlog.h"

namespace stitchlab::bench {
namespace {

constexpr char kUser[] = "bench-user-token-0123456789";
constexpr char kWorker[] = "bench-worker-token-0123456789";
constexpr char kAdmin[] = "bench-admin-token-0123456789";  // reads uploads no job claimed

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

v1::SweepSpec ProbeSweep(int run, int jobs) {
  v1::SweepSpec spec;
  spec.set_name(absl::StrCat("bench-", run));
  for (int i = 0; i < jobs; ++i) {
    v1::TrialSpec* trial = spec.add_trials();
    trial->set_index(i);
    v1::StageSpec* stage = trial->add_stages();
    stage->set_name("probe");
    stage->mutable_spec()->mutable_probe()->mutable_probe()->set_seed(
        static_cast<uint64_t>(run) * 1'000'000 + i);
  }
  return spec;
}

// Each worker thread: its own channel, Lease once, then Complete-and-lease-next until empty.
int64_t DrainQueue(const std::string& address, int workers) {
  std::atomic<int64_t> cycles{0};
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) {
    threads.emplace_back([&, w] {
      grpc::ChannelArguments args;
      args.SetInt("stitchlab.bench.channel", w);  // distinct connections, as separate processes.
      auto channel = grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
      auto stub = v1::WorkerService::NewStub(channel);
      auto call = [&](auto&& fn) {
        grpc::ClientContext context;
        PrepareContext(&context, kWorker, 30'000);
        return fn(&context);
      };
      v1::RegisterRequest reg;
      reg.set_name(absl::StrCat("bench-", w));
      v1::RegisterResponse registered;
      if (!call([&](auto* c) { return stub->Register(c, reg, &registered); }).ok()) return;
      v1::LeaseRequest lease;
      lease.set_worker_id(registered.worker_id());
      v1::LeaseResponse leased;
      if (!call([&](auto* c) { return stub->Lease(c, lease, &leased); }).ok()) return;
      v1::LeasedJob job = leased.leased();
      bool has = leased.has_leased();
      while (has) {
        v1::CompleteRequest complete;
        complete.set_job_id(job.job().id());
        complete.set_token(job.job().lease().token());
        (*complete.mutable_result()->mutable_values())["value"] = 1;
        *complete.mutable_lease_next() = lease;
        v1::CompleteResponse completed;
        if (!call([&](auto* c) { return stub->Complete(c, complete, &completed); }).ok()) return;
        ++cycles;
        has = completed.has_next();
        if (has) job = completed.next();
      }
    });
  }
  for (auto& t : threads) t.join();
  return cycles.load();
}

}  // namespace

int RunQueueBench(const QueueBenchOptions& options) {
  spdlog::set_level(spdlog::level::warn);
  const std::string dir = std::filesystem::temp_directory_path() /
                          absl::StrCat("stitchlab-bench-", std::random_device()());
  std::filesystem::create_directories(dir);
  server::CoordinatorOptions coordinator_options;
  coordinator_options.db_path = dir + "/bench.db";
  coordinator_options.tokens = *server::TokenTable::Parse(
      absl::StrCat("user ", kUser, "\nworker ", kWorker, "\nadmin ", kAdmin, "\n"), "bench");
  auto coordinator = server::Coordinator::Start(coordinator_options, SystemClock::Get());
  if (!coordinator.ok()) {
    std::fprintf(stderr, "bench: %s\n", coordinator.status().ToString().c_str());
    return 1;
  }
  const std::string address = (*coordinator)->address();
  auto channel = grpc::CreateChannel(address, grpc::InsecureChannelCredentials());
  auto user = v1::UserService::NewStub(channel);
  auto worker = v1::WorkerService::NewStub(channel);

  std::printf("queue benchmark: coordinator in-process on %s, SQLite WAL at %s, %u cores\n",
              address.c_str(), coordinator_options.db_path.c_str(),
              std::thread::hardware_concurrency());
  std::printf("%-34s %12s %12s\n", "measure", "median", "runs");
  int run = 0;
  std::vector<double> submit_rates;
  for (int workers : {1, 8}) {
    std::vector<double> rates;
    for (int r = 0; r < options.repetitions; ++r) {
      v1::SubmitSweepRequest request;
      *request.mutable_spec() = ProbeSweep(++run, options.jobs_per_run);
      v1::SubmitSweepResponse response;
      grpc::ClientContext context;
      PrepareContext(&context, kUser, 120'000);
      const auto submit_start = std::chrono::steady_clock::now();
      grpc::Status s = user->SubmitSweep(&context, request, &response);
      if (!s.ok()) {
        std::fprintf(stderr, "bench: submit: %s\n", s.error_message().c_str());
        return 1;
      }
      submit_rates.push_back(options.jobs_per_run / Seconds(submit_start));
      const auto start = std::chrono::steady_clock::now();
      const int64_t cycles = DrainQueue(address, workers);
      rates.push_back(static_cast<double>(cycles) / Seconds(start));
      if (cycles != options.jobs_per_run) {
        std::fprintf(stderr, "bench: drained %lld of %d jobs\n", static_cast<long long>(cycles),
                     options.jobs_per_run);
        return 1;
      }
    }
    std::printf(
        "%-34s %12.0f %12zu\n",
        absl::StrCat("lease+complete cycles/s, ", workers, workers == 1 ? " worker" : " workers")
            .c_str(),
        Median(rates), rates.size());
  }
  std::printf("%-34s %12.0f %12zu\n", "jobs submitted/s (one sweep)", Median(submit_rates),
              submit_rates.size());

  // The same cycle without RPC: how much of a cycle is the scheduler and SQLite.
  {
    std::vector<double> rates;
    server::Scheduler& scheduler = (*coordinator)->scheduler();
    v1::RegisterRequest reg;
    reg.set_name("direct");
    const std::string worker_id = *scheduler.RegisterWorker(reg);
    for (int r = 0; r < options.repetitions; ++r) {
      if (!scheduler.Submit(ProbeSweep(++run, options.jobs_per_run)).ok()) return 1;
      v1::JobResult result;
      (*result.mutable_values())["value"] = 1;
      const auto start = std::chrono::steady_clock::now();
      auto leased = scheduler.Lease(worker_id, {});
      int64_t cycles = 0;
      while (leased.ok() && leased->has_value()) {
        const v1::Job& job = (*leased)->job();
        leased =
            scheduler.CompleteAndLease(job.id(), job.lease().token(), {}, result, worker_id, {});
        ++cycles;
      }
      rates.push_back(static_cast<double>(cycles) / Seconds(start));
    }
    std::printf("%-34s %12.0f %12zu\n", "  of which scheduler alone (no RPC)", Median(rates),
                rates.size());
  }

  std::vector<double> up, down;
  std::mt19937_64 rng(7);
  for (int r = 0; r < options.repetitions; ++r) {
    std::string data(static_cast<size_t>(options.blob_mib) << 20, '\0');
    for (size_t i = 0; i < data.size(); i += 8) {
      const uint64_t word = rng();
      std::memcpy(&data[i], &word, std::min<size_t>(8, data.size() - i));
    }
    const double mb = static_cast<double>(data.size()) / 1e6;
    {
      grpc::ClientContext context;
      PrepareContext(&context, kWorker, 0);
      v1::PutBlobResponse put;
      const auto start = std::chrono::steady_clock::now();
      auto writer = worker->PutBlob(&context, &put);
      const std::string digest = WriteBlobStream(writer.get(), data);
      if (!writer->Finish().ok()) return 1;
      up.push_back(mb / Seconds(start));
      grpc::ClientContext get_context;
      PrepareContext(&get_context, kAdmin, 0);
      v1::GetBlobRequest get;
      get.set_digest(digest);
      const auto get_start = std::chrono::steady_clock::now();
      auto reader = user->GetBlob(&get_context, get);
      auto back = ReadBlobStream(reader.get(), digest);
      if (!back.ok() || back->size() != data.size()) return 1;
      down.push_back(mb / Seconds(get_start));
    }
  }
  std::printf("%-34s %12.0f %12zu\n",
              absl::StrCat("blob upload MB/s (", options.blob_mib, " MiB, verified)").c_str(),
              Median(up), up.size());
  std::printf("%-34s %12.0f %12zu\n",
              absl::StrCat("blob download MB/s (", options.blob_mib, " MiB, verified)").c_str(),
              Median(down), down.size());
  (*coordinator)->Shutdown();
  coordinator->reset();
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace stitchlab::bench
