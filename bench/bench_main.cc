// stitchlab-bench: performance figures printed as medians. `stitchlab-bench queue`.
#include "CLI/CLI.hpp"
#include "bench/dashboard_bench.h"
#include "bench/planner_bench.h"
#include "bench/queue_bench.h"
#include "bench/sim_bench.h"
#include "worker/planner/allocator.h"

int main(int argc, char** argv) {
  stitchlab::planner::UseTrainingAllocatorSettings();
  CLI::App app{"stitchlab-bench: benchmarks"};
  app.require_subcommand(1);
  stitchlab::bench::QueueBenchOptions queue;
  int code = 0;
  auto* q = app.add_subcommand("queue", "coordinator lease+complete cycles/s and blob MB/s");
  q->add_option("--jobs", queue.jobs_per_run, "jobs per run")->check(CLI::PositiveNumber);
  q->add_option("--repetitions", queue.repetitions, "runs per figure")->check(CLI::PositiveNumber);
  q->add_option("--blob-mib", queue.blob_mib, "blob size")->check(CLI::Range(1, 1024));
  q->callback([&] { code = stitchlab::bench::RunQueueBench(queue); });
  stitchlab::bench::SimBenchOptions sim;
  auto* s = app.add_subcommand("sim", "simulation steps per second (one core)");
  s->add_option("--rollouts", sim.rollouts, "rollouts per run")->check(CLI::PositiveNumber);
  s->add_option("--repetitions", sim.repetitions, "runs per figure")->check(CLI::PositiveNumber);
  s->callback([&] { code = stitchlab::bench::RunSimBench(sim); });
  stitchlab::bench::PlannerBenchOptions planner;
  planner.source_dir = STITCHLAB_SOURCE_DIR;
  planner.sweeps = std::string(STITCHLAB_SOURCE_DIR) + "/docs/sweeps";
  auto* p = app.add_subcommand("planner", "model train steps/s and denoiser calls/s");
  p->add_option("--repetitions", planner.repetitions, "runs per figure")
      ->check(CLI::PositiveNumber);
  p->add_option("--only", planner.only, "only the model whose name starts with this");
  p->add_flag("--bf16", planner.bf16, "also time BF16 compute (CPU autocast)");
  p->add_flag("--profile", planner.profile, "per-op time profile of one-thread train steps");
  p->add_flag("--python", planner.python,
              "run the Python peer (bench/python_reference, Debian's python3-torch) in this run");
  p->add_option("--sweeps", planner.sweeps, "the sweep files of the study-scale models");
  p->add_option("--data-parallel", planner.data_parallel,
                "the fast path's data-parallel steps: auto (where they pay), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  p->add_option("--reference", planner.reference,
                "JSON lines of bench/python_reference/reference_bench.py run on this machine");
  p->callback([&] { code = stitchlab::bench::RunPlannerBench(planner); });
  stitchlab::bench::DashboardBenchOptions dashboard;
  auto* d = app.add_subcommand("dashboard", "web dashboard page answer times at many jobs");
  d->add_option("--jobs", dashboard.jobs, "finished jobs in the large sweep")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  d->add_option("--repetitions", dashboard.repetitions, "requests per page")
      ->check(CLI::PositiveNumber);
  d->callback([&] { code = stitchlab::bench::RunDashboardBench(dashboard); });
  CLI11_PARSE(app, argc, argv);
  return code;
}
