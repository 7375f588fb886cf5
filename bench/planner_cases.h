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
};

// The three reference-size models (state_dim 2, horizon 128: the Python peer's), then the
// study-scale models of the committed sweep files under `sweeps_dir` (docs/sweeps), built from
// their train stages exactly as a train job builds them: the demo's Eq-Net and U-Net, the
// Fourier Eq-Net of fourier-features.yaml, the DiT of arch-compare-maze.yaml, and that file's
// Eq-Net and U-Net at its documented Maze 11×11 override (horizon 128, Eq-Net KER 2).
absl::StatusOr<std::vector<PlannerCase>> PlannerCases(const std::string& sweeps_dir);

}  // namespace stitchlab::bench
