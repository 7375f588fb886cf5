#pragma once

// What the planner's model tests share: a fixture on one thread from a fixed seed, and building
// a network that must build.
#include <cstdint>
#include <memory>

#include "gtest/gtest.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/torch.h"

namespace stitchlab::testing {

// One intra-op thread and LibTorch's global generator at 0 before each test.
class PlannerModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    torch::manual_seed(0);
  }
};

// A DiT small enough for a test: width 32, 2 blocks of 4 heads, a 16-wide time embedding.
inline planner::ModelOptions SmallDiTOptions(
    planner::Kernels kernels = planner::ModelOptions().kernels) {
  planner::ModelOptions options;
  options.architecture = planner::Architecture::kDiT;
  options.dit.d_model = 32;
  options.dit.depth = 2;
  options.dit.heads = 4;
  options.time_embedding_dim = 16;
  options.kernels = kernels;
  return options;
}

// MakeDenoiser that records a failure (and returns null) when the options do not build.
inline std::shared_ptr<planner::DenoiserImpl> Make(const planner::ModelOptions& options,
                                                   int64_t state_dim, int64_t horizon) {
  absl::StatusOr<std::shared_ptr<planner::DenoiserImpl>> model =
      planner::MakeDenoiser(options, state_dim, horizon);
  EXPECT_TRUE(model.ok()) << model.status();
  return model.ok() ? *model : nullptr;
}

}  // namespace stitchlab::testing
