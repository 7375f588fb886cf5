#pragma once

namespace stitchlab::bench {

struct SimBenchOptions {
  int rollouts = 200;
  int repetitions = 3;
};

// Prints simulation steps per second on one core for Maze 5×5 and 11×11 plan execution
// (Bullet collision world, plan-following controller) and for the scripted demonstrator, each
// the median of `repetitions` runs. Returns the exit code.
int RunSimBench(const SimBenchOptions& options);

}  // namespace stitchlab::bench
