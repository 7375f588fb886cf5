#include "bench/dashboard_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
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

v1::JobResult ProbeResult(int64_t i) {
  v1::JobResult result;
  (*result.mutable_values())["value"] = static_cast<double>(i % 1000) / 1000;
  (*result.mutable_values())["novelty_rate"] = static_cast<double>(i % 7) / 7;
  return result;
}

// Leases and completes every ready job, each with two result values, but for the one whose
// probe seed is `hold_seed`: that one stays leased, in `held`.
absl::Status Drain(server::Scheduler& scheduler, const std::string& worker, uint64_t hold_seed,
                   v1::Job& held) {
  auto next = scheduler.Lease(worker, {v1::JOB_KIND_PROBE});
  if (!next.ok()) return next.status();
  int64_t i = 0;
  while (next->has_value()) {
    const v1::Job& job = (*next)->job();
    if (job.spec().probe().probe().seed() == hold_seed) {
      held = job;
      next = scheduler.Lease(worker, {v1::JOB_KIND_PROBE});
    } else {
      next = scheduler.CompleteAndLease(job.id(), job.lease().token(), {}, ProbeResult(i++), worker,
                                        {v1::JOB_KIND_PROBE});
    }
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
  coordinator_options.scheduler.lease_ms = 3'600'000;  // the held job's lease outlasts the bench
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
  v1::Job held;  // the large sweep's last job, finished after its first view
  if (absl::Status s = Drain(scheduler, *worker, options.jobs - 1, held); !s.ok()) {
    std::fprintf(stderr, "dashboard bench: %s\n", s.ToString().c_str());
    return 1;
  }
  // A running coordinator checkpoints its write-ahead log every checkpoint_interval_ms; until
  // then every page read searches the log's index, which after a 100,000-job fill is what a
  // view spends most of its time on. Pages are measured on the checkpointed database.
  if (absl::Status s = (*coordinator)->database().Checkpoint(); !s.ok()) {
    std::fprintf(stderr, "dashboard bench: checkpoint: %s\n", s.ToString().c_str());
    return 1;
  }
  std::printf(
      "dashboard bench: %d + 40 probe jobs, all but one finished, in %.1f s; dashboard "
      "on %s\n",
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

  const std::string large = absl::StrCat(big->sweep.id());
  const std::string large_path = absl::StrCat("/sweeps/", large);
  // Requests `large_path` until its body lacks `marker`; the milliseconds since `since`.
  const auto until_without = [&](const std::string& marker,
                                 std::chrono::steady_clock::time_point since) {
    for (;;) {
      auto page = http.Get(large_path, headers);
      if ((page && !absl::StrContains(page->body, marker)) || Millis(since) > 600'000) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return Millis(since);
  };
  std::vector<std::pair<std::string, double>> targets;
  std::string one_job;
  {
    // The first view answers with the sweep's counts and starts reading its results and jobs
    // and grouping its trials off the request; the page reloads until they are shown.
    const auto cold = std::chrono::steady_clock::now();
    auto page = http.Get(large_path + "?page=1", headers);
    const double first_ms = Millis(cold);
    const bool marked = page && absl::StrContains(page->body, "id=\"computing\"");
    const double shown_ms = until_without("id=\"computing\"", cold);
    std::printf("first view of the large sweep: %.0f ms (%s); its %d results shown after %.0f ms\n",
                first_ms, marked ? "counts, results being read" : "NOT marked as computing",
                options.jobs - 1, shown_ms);
    targets.emplace_back("sweep_first_view", first_ms);
    page = http.Get(large_path + "?page=1", headers);
    const std::string marker = "href=\"/jobs/";
    if (page) {
      const size_t at = page->body.find(marker);
      if (at != std::string::npos) {
        const size_t from = at + marker.size();
        one_job = page->body.substr(from, page->body.find('"', from) - from);
      }
    }
  }
  {
    // A job finishes: the next view answers with the results it has, marked stale, while they
    // are recomputed off the request; then the view shows the new ones.
    auto completed = scheduler.Complete(held.id(), held.lease().token(), {}, ProbeResult(0));
    if (!completed.ok()) {
      std::fprintf(stderr, "dashboard bench: %s\n", completed.ToString().c_str());
      return 1;
    }
    const auto finished = std::chrono::steady_clock::now();
    auto stale = http.Get(large_path, headers);
    const double stale_ms = Millis(finished);
    const bool marked = stale && absl::StrContains(stale->body, "id=\"stale\"");
    const double fresh_ms = until_without("id=\"stale\"", finished);
    std::printf("after a job of it finishes: view %.0f ms (%s), new results shown after %.0f ms\n",
                stale_ms, marked ? "marked stale" : "NOT marked stale", fresh_ms);
    targets.emplace_back("sweep_after_a_job_finishes", stale_ms);
  }
  struct Page {
    const char* name;
    std::string path;
  };
  const std::vector<Page> pages = {
      {"sweeps", "/"},
      {"sweep_first_page", large_path},
      {"sweep_last_page", absl::StrCat("/sweeps/", large, "?page=", options.jobs / 50)},
      {"sweep_sorted", absl::StrCat("/sweeps/", large, "?sort=value&desc=1")},
      {"sweep_filtered", absl::StrCat("/sweeps/", large, "?filter=value%20%3E%200.99")},
      {"compare", absl::StrCat("/compare?sweep=", large, "&group=0&group=1")},
      {"job", absl::StrCat("/jobs/", one_job)},
      {"workers", "/workers"},
  };
  std::printf("%-22s %10s %10s %10s\n", "page", "median ms", "worst ms", "bytes");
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
