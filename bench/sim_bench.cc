#include "bench/sim_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "absl/strings/str_cat.h"
#include "sim/maze.h"

namespace stitchlab::bench {
namespace {

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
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
  return 0;
}

}  // namespace stitchlab::bench
