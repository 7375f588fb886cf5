#pragma once

#include <string>

namespace stitchlab::bench {

struct PlannerBenchOptions {
  int repetitions = 5;     // timed runs per figure (after one warm-up).
  int train_steps = 3;     // optimiser steps per timed run.
  int forward_calls = 5;   // denoiser calls per timed run.
  std::string only;        // only the models whose name or key starts with this.
  bool bf16 = false;       // also time each model under BF16 compute (planner/precision.h).
  std::string reference;   // JSON lines of bench/python_reference/reference_bench.py, if any.
  bool profile = false;    // also print a per-op profile of one-thread train steps.
  bool python = false;     // run that script first, in this process's run (/usr/bin/python3).
  std::string sweeps;      // the committed sweep files (docs/sweeps) the study-scale models use.
  std::string source_dir;  // the checkout, for the Python peer's script.
  // The fast path's data-parallel steps: "auto" where they pay (planner::DataParallelPays, as a
  // train job chooses), "on" or "off" on every fast row, to measure that choice.
  std::string data_parallel = "auto";
};

// For each model of bench/planner_cases.h, on 1 and 2 threads, in float32 (and with bf16 under
// BF16 compute), on the reference path and, where the model has one, the fast path:
// - FLOPs per train step (forward, ε-loss, backward; batch the sweep's) and per forward call
//   (batch 50, inference mode), counted from the convolutions and matrix products the
//   reference model dispatches (planner/analysis/flop_count.h);
// - train steps/s (with AdamW) and forward calls/s, medians of `repetitions` runs; GFLOP/s;
// - the same run's roofline (bench/roofline.h): the rate of those ops at each shape's fastest
//   kernel, and the percentage of it reached;
// - ratios: fast path against the reference path, and reference sizes against the Python peer
//   (when `reference` or `python` gives its figures).
// Ends with one `target KEY VALUE` line per figure the speed goals name (docs/performance.md).
// Returns the exit code.
int RunPlannerBench(const PlannerBenchOptions& options);

}  // namespace stitchlab::bench
