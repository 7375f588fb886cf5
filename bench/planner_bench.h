#pragma once

#include <string>

namespace stitchlab::bench {

struct PlannerBenchOptions {
  int repetitions = 5;    // timed runs per figure (after one warm-up).
  int train_steps = 3;    // optimiser steps per timed run.
  int forward_calls = 5;  // denoiser calls per timed run.
  std::string only;       // only the model whose name starts with this (e.g. "Eq-Net").
  bool bf16 = false;      // also time each model under BF16 compute (planner/precision.h).
  std::string reference;  // JSON lines of bench/python_reference/reference_bench.py, if any.
};

// Prints, for U-Net (64, ×1,2,4,8), DiT (256×8, 4 heads, E 128) and Eq-Net (256/15/10) at
// state_dim 2 and horizon 128: train steps/s (forward + backward + AdamW, ε-prediction, batch
// 64) and denoiser forward calls/s at batch 50 under InferenceMode, with 1 and 2 threads; each
// the median of `repetitions` runs, with ratios to the Python reference beside them: the
// `reference` file's figures for the same thread count when given (the same machine, the same
// session), else the recorded 2-thread figures. With bf16,
// a second row per thread count times the same work under BF16 compute. Returns the exit code.
int RunPlannerBench(const PlannerBenchOptions& options);

}  // namespace stitchlab::bench
