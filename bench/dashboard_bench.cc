#include "bench/dashboard_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "httplib.h"
#include "server/coordinator.h"
#include "spdlog/spdlog.h"

namespace stitchlab::bench {
namespace {

constexpr char kUser[] = "bench-user-token-0123456789";
constexpr char kWorker[] = "bench-worker-token-0123456789";

v1::SweepSpec ProbeSweep(const std::string& name, int jobs, int seed_base) {
  v1::SweepSpec spec;
  spec.set_name(name);
  for (int i = 0; i < jobs; ++i) {
    v1::TrialSpec* trial = spec.add_trials();
    trial->set_index(i);
    (*trial->mutable_params())["probe.seed"] = absl::StrCat(seed_base + i);
    (*trial->mutable_params())["probe.group"] = absl::StrCat(i % 4);
    v1::StageSpec* stage = trial->add_stages();
    stage->set_name("probe");
    stage->mutable_spec()->mutable_probe()->mutable_probe()->set_seed(
        static_cast<uint64_t>(seed_base + i));
  }
  return spec;
}

// Leases and completes every ready job, each with two result values.
absl::Status Drain(server::Scheduler& scheduler, const std::string& worker) {
  auto next = scheduler.Lease(worker, {v1::JOB_KIND_PROBE});
  if (!next.ok()) return next.status();
  int64_t i = 0;
  while (next->has_value()) {
    const v1::Job& job = (*next)->job();
    v1::JobResult result;
    (*result.mutable_values())["value"] = static_cast<double>(i % 1000) / 1000;
    (*result.mutable_values())["novelty_rate"] = static_cast<double>(i % 7) / 7;
    ++i;
    next = scheduler.CompleteAndLease(job.id(), job.lease().token(), {}, result, worker,
                                      {v1::JOB_KIND_PROBE});
    if (!next.ok()) return next.status();
  }
  return absl::OkStatus();
}

double Millis(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

int RunDashboardBench(const DashboardBenchOptions& options) {
  spdlog::set_level(spdlog::level::warn);
  const std::string dir = (std::filesystem::temp_directory_path() /
                           absl::StrCat("stitchlab-dashboard-bench-", ::getpid()))
                              .string();
  std::filesystem::create_directories(dir);
  server::CoordinatorOptions coordinator_options;
  coordinator_options.db_path = dir + "/bench.db";
  coordinator_options.http_listen = "127.0.0.1:0";
  coordinator_options.tokens = *server::TokenTable::Parse(
      absl::StrCat("user ", kUser, "\nworker ", kWorker, "\n"), "bench tokens");
  auto coordinator = server::Coordinator::Start(coordinator_options, SystemClock::Get());
  if (!coordinator.ok()) {
    std::fprintf(stderr, "dashboard bench: %s\n", coordinator.status().ToString().c_str());
    return 1;
  }
  server::Scheduler& scheduler = (*coordinator)->scheduler();
  auto fill_start = std::chrono::steady_clock::now();
  auto big = scheduler.Submit(ProbeSweep("bench-large", options.jobs, 0));
  auto small = scheduler.Submit(ProbeSweep("bench-small", 40, options.jobs));
  v1::RegisterRequest registration;
  registration.set_name("bench-worker");
  auto worker = scheduler.RegisterWorker(registration);
  if (!big.ok() || !small.ok() || !worker.ok()) {
    std::fprintf(stderr, "dashboard bench: cannot fill the database\n");
    return 1;
  }
  if (absl::Status s = Drain(scheduler, *worker); !s.ok()) {
    std::fprintf(stderr, "dashboard bench: %s\n", s.ToString().c_str());
    return 1;
  }
  std::printf("dashboard bench: %d + 40 finished probe jobs in %.1f s; dashboard on %s\n",
              options.jobs, Millis(fill_start) / 1000, (*coordinator)->http_address().c_str());

  httplib::Client http("http://" + (*coordinator)->http_address());
  http.set_read_timeout(600, 0);
  auto login =
      http.Post("/login", absl::StrCat("token=", kUser), "application/x-www-form-urlencoded");
  if (!login || login->status != 303) {
    std::fprintf(stderr, "dashboard bench: sign-in failed\n");
    return 1;
  }
  const std::string cookie = login->get_header_value("Set-Cookie");
  const httplib::Headers headers = {{"Cookie", cookie.substr(0, cookie.find(';'))}};

  auto jobs = scheduler.Lease(*worker, {v1::JOB_KIND_PROBE});  // none left: keeps the worker
  (void)jobs;
  const std::string large = absl::StrCat(big->sweep.id());
  std::string one_job;
  {
    // The first view of a state of the sweep reads its results and groups its trials.
    const auto cold = std::chrono::steady_clock::now();
    auto page = http.Get(absl::StrCat("/sweeps/", large, "?page=1"), headers);
    std::printf("first view of the large sweep (reads and groups its %d results): %.0f ms\n",
                options.jobs, Millis(cold));
    const std::string marker = "href=\"/jobs/";
    if (page) {
      const size_t at = page->body.find(marker);
      if (at != std::string::npos) {
        const size_t from = at + marker.size();
        one_job = page->body.substr(from, page->body.find('"', from) - from);
      }
    }
  }
  struct Page {
    const char* name;
    std::string path;
  };
  const std::vector<Page> pages = {
      {"sweeps", "/"},
      {"sweep_first_page", absl::StrCat("/sweeps/", large)},
      {"sweep_last_page", absl::StrCat("/sweeps/", large, "?page=", options.jobs / 50)},
      {"sweep_sorted", absl::StrCat("/sweeps/", large, "?sort=value&desc=1")},
      {"sweep_filtered", absl::StrCat("/sweeps/", large, "?filter=value%20%3E%200.99")},
      {"compare", absl::StrCat("/compare?sweep=", large, "&group=0&group=1")},
      {"job", absl::StrCat("/jobs/", one_job)},
      {"workers", "/workers"},
  };
  std::printf("%-22s %10s %10s %10s\n", "page", "median ms", "worst ms", "bytes");
  std::vector<std::pair<std::string, double>> targets;
  bool ok = true;
  for (const Page& page : pages) {
    std::vector<double> times;
    size_t bytes = 0;
    for (int r = 0; r < options.repetitions; ++r) {
      const auto start = std::chrono::steady_clock::now();
      auto response = http.Get(page.path, headers);
      times.push_back(Millis(start));
      if (!response || response->status != 200) {
        std::fprintf(stderr, "dashboard bench: %s answered %d\n", page.path.c_str(),
                     response ? response->status : -1);
        ok = false;
        break;
      }
      bytes = response->body.size();
    }
    if (times.empty()) continue;
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    std::printf("%-22s %10.1f %10.1f %10zu\n", page.name, sorted[sorted.size() / 2], sorted.back(),
                bytes);
    targets.emplace_back(page.name, sorted[sorted.size() / 2]);
  }
  std::printf("\n");
  for (const auto& [name, ms] : targets) {
    std::printf("target dashboard_%s_ms %.1f\n", name.c_str(), ms);
  }
  (*coordinator)->Shutdown(1000);
  std::filesystem::remove_all(dir);
  return ok ? 0 : 1;
}

}  // namespace stitchlab::bench
