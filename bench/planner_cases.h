#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/planner/models/model_factory.h"

namespace stitchlab::bench {

// One model the planner bench times.
struct PlannerCase {
  std::string name;    // as printed, and as the Python peer names the reference sizes
  std::string key;     // short, for `target KEY ...` lines: eqnet_study, unet_ref, ...
  std::string source;  // where its configuration comes from
  planner::ModelOptions model;
  int64_t state_dim = 2, horizon = 128, train_batch = 64, forward_batch = 50;
  // What executing one plan of a sample job costs in denoiser calls: sampler steps per window,
  // and windows per executed rollout (closed loop: one plan per execution horizon; chunked:
  // the chunks, denoised side by side; else 1).
  int64_t sample_steps = 500, plans_per_rollout = 1;
};

// The three reference-size models (state_dim 2, horizon 128: the Python peer's), then the
// study-scale models of the committed sweep files under `sweeps_dir` (docs/sweeps), built from
// their train stages exactly as a train job builds them: the demo's Eq-Net and U-Net, the
// Fourier Eq-Net of fourier-features.yaml, the DiT of arch-compare-maze.yaml, and that file's
// Eq-Net and U-Net at its documented Maze 11×11 override (horizon 128, Eq-Net KER 2); then
// Diffusion Policy's Chi U-Net at CleanDiffuser's size (horizon 16) and at replanning.yaml's,
// with that file's closed-loop sampling cost, and its CompDiffuser chunk network.
absl::StatusOr<std::vector<PlannerCase>> PlannerCases(const std::string& sweeps_dir);

}  // namespace stitchlab::bench
