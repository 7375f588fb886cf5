#include "bench/sim_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "absl/strings/str_cat.h"
#include "metrics/metrics.h"
#include "sim/block_stack.h"
#include "sim/didactic.h"
#include "sim/lights.h"
#include "sim/maze.h"
#include "sim/well_plate.h"

namespace stitchlab::bench {
namespace {

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Replays a task's demonstrations through its controller; prints steps per second. Returns
// false if a replay did not do what its demonstration did.
bool BenchManipulation(const sim::ManipulationTask& task, int rollouts, int repetitions) {
  const std::vector<sim::Demonstration> demos = task.Demonstrate(rollouts, 1);
  std::vector<double> rates;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    int64_t steps = 0;
    for (const sim::Demonstration& demo : demos) {
      const sim::Rollout rollout = task.Execute(demo.rollout.executed);
      steps += rollout.executed.length() - 1;
      if (rollout.primitives != demo.rollout.primitives ||
          rollout.succeeded != demo.rollout.succeeded) {
        std::fprintf(stderr, "bench: a %s replay differs from its demonstration\n",
                     task.name().c_str());
        return false;
      }
    }
    rates.push_back(steps / SecondsSince(start));
  }
  std::printf("%-44s %14.0f\n", absl::StrCat(task.name(), " plan execution, steps/s").c_str(),
              Median(rates));
  return true;
}

// Scores 10,000 random monotone Maze 11×11 outcomes against 1,000 training sets.
void BenchScoring(int repetitions) {
  auto maze = sim::Maze::Create({.size = 11});
  std::mt19937_64 rng(5);
  auto random_path = [&] {
    std::vector<bool> moves(22, false);
    std::fill(moves.begin(), moves.begin() + 11, true);
    std::shuffle(moves.begin(), moves.end(), rng);
    return maze->PathPrimitives(moves);
  };
  std::vector<std::vector<int32_t>> training(1000), outcomes(10000);
  for (auto& t : training) t = random_path();
  for (auto& o : outcomes) o = random_path();
  const std::vector<bool> succeeded(outcomes.size(), true);
  std::vector<double> seconds;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    auto scorer = metrics::NoveltyScorer::Create(training, maze->primitive_universe());
    auto summary = scorer->Summarize(outcomes, succeeded, metrics::LogSpacedCounts(10000));
    seconds.push_back(SecondsSince(start));
    if (!summary.ok() || summary->num_rollouts != 10000)
      std::fprintf(stderr, "bench: scoring failed\n");
  }
  std::printf("%-44s %14.4f\n", "score 10,000 rollouts vs 1,000 sets, s", Median(seconds));
}

}  // namespace

int RunSimBench(const SimBenchOptions& options) {
  std::printf("simulation benchmark: one thread, medians of %d runs\n", options.repetitions);
  std::printf("%-44s %14s\n", "measure", "median");
  for (int size : {5, 11}) {
    sim::MazeOptions maze_options;
    maze_options.size = size;
    auto maze = sim::Maze::Create(maze_options);
    if (!maze.ok()) return 1;
    const std::vector<sim::Rollout> demos = maze->Demonstrate(options.rollouts, 1);
    std::vector<double> execute_rates, demo_rates;
    for (int r = 0; r < options.repetitions; ++r) {
      auto start = std::chrono::steady_clock::now();
      int64_t steps = 0, succeeded = 0;
      for (const sim::Rollout& demo : demos) {
        const sim::Rollout rollout = maze->Execute(demo.executed);
        steps += rollout.executed.length() - 1;
        succeeded += rollout.succeeded;
      }
      execute_rates.push_back(
          steps / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      if (succeeded != static_cast<int64_t>(demos.size())) {
        std::fprintf(stderr, "bench: %lld of %zu replays failed\n",
                     static_cast<long long>(demos.size() - succeeded), demos.size());
        return 1;
      }
      start = std::chrono::steady_clock::now();
      const std::vector<sim::Rollout> fresh = maze->Demonstrate(options.rollouts, 2 + r);
      demo_rates.push_back(
          static_cast<double>(fresh.size()) * maze->episode_steps() /
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::printf("%-44s %14.0f\n",
                absl::StrCat("maze ", size, "x", size, " plan execution, steps/s").c_str(),
                Median(execute_rates));
    std::printf("%-44s %14.0f\n",
                absl::StrCat("maze ", size, "x", size, " demonstrator, steps/s").c_str(),
                Median(demo_rates));
  }
  const int manipulation_rollouts = std::max(1, options.rollouts / 10);
  if (!BenchManipulation(*sim::BlockStack::Create({}), manipulation_rollouts,
                         options.repetitions) ||
      !BenchManipulation(*sim::WellPlate::Create({}), manipulation_rollouts, options.repetitions) ||
      !BenchManipulation(*sim::Lights::Create({}), manipulation_rollouts, options.repetitions) ||
      !BenchManipulation(*sim::Didactic::Create({}), 3, options.repetitions)) {
    return 1;
  }
  BenchScoring(options.repetitions);
  return 0;
}

}  // namespace stitchlab::bench
