#pragma once

// What the fast-path tests (fast_path_test.cc, fast_dit_test.cc) compare between a fast network
// and its reference: one forward and backward pass on fixed inputs, and relative errors.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "gtest/gtest.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/precision.h"
#include "worker/planner/torch.h"

namespace stitchlab::testing {

using planner::DenoiserImpl;
using planner::ScopedBf16Compute;

inline double MaxAbs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

// max |a − b| / max(max |b|, floor): a relative error against the reference's scale.
inline double RelativeError(const torch::Tensor& a, const torch::Tensor& b, double floor = 1e-3) {
  return MaxAbs(a - b) / std::max(MaxAbs(b), floor);
}

struct Pass {
  torch::Tensor output, x_grad;
  std::vector<torch::Tensor> grads;
};

// Forward on fixed inputs (three samples at t = 3, 250, 999), then backward of Σ output·r: the
// output, dL/dx and every dL/dθ.
inline Pass ForwardBackward(DenoiserImpl& model, bool bf16, int64_t horizon, int64_t state_dim) {
  torch::manual_seed(11);
  torch::Tensor x = torch::randn({3, horizon, state_dim}).requires_grad_(true);
  const torch::Tensor t = torch::tensor({3.0f, 250.0f, 999.0f});
  const torch::Tensor r = torch::randn({3, horizon, state_dim});
  model.zero_grad();
  Pass pass;
  {
    ScopedBf16Compute compute(bf16);
    pass.output = model.forward(x, t);
  }
  (pass.output * r).sum().backward();
  pass.x_grad = x.grad().clone();
  for (const torch::Tensor& p : model.parameters()) pass.grads.push_back(p.grad().clone());
  pass.output = pass.output.detach();
  return pass;
}

// One pass on one thread and one on two: the same output and parameter gradients, to the
// summation order of the threads' shares. Leaves one thread set.
inline void ExpectTwoThreadsComputeWhatOneComputes(DenoiserImpl& model, int64_t horizon,
                                                   int64_t state_dim) {
  torch::set_num_threads(1);
  const Pass one = ForwardBackward(model, false, horizon, state_dim);
  torch::set_num_threads(2);
  const Pass two = ForwardBackward(model, false, horizon, state_dim);
  torch::set_num_threads(1);
  EXPECT_LT(RelativeError(two.output, one.output), 2e-5);
  for (size_t i = 0; i < one.grads.size(); ++i) {
    EXPECT_LT(RelativeError(two.grads[i], one.grads[i]), 5e-5) << "parameter " << i;
  }
}

// Four training steps one after the other on both networks: `pass(model)` (a forward and
// backward on fixed inputs, a Pass-like result with output and x_grad) must agree each time,
// so that each step's forward reads the weights the last step left; the steps update the
// parameters in place, bumping their versions as the trainer's fused update does.
template <typename PassOf>
void ExpectStepsAfterStepsMatch(DenoiserImpl& fast, DenoiserImpl& reference, const PassOf& pass) {
  for (int step = 0; step < 4; ++step) {
    const auto f = pass(fast), r = pass(reference);
    EXPECT_LT(RelativeError(f.output, r.output), 1e-4) << "step " << step;
    EXPECT_LT(RelativeError(f.x_grad, r.x_grad), 1e-4) << "step " << step;
    torch::NoGradGuard no_grad;
    for (DenoiserImpl* model : {&fast, &reference}) {
      for (torch::Tensor& p : model->parameters()) p.sub_(0.05 * p.grad());
    }
  }
}

// Without grad mode a fast network keeps the weights it derives from its parameters and its
// packed convolution weights: after each of three in-place changes of the parameters (as
// sampling with EMA weights loaded in place makes), `predict(model)` on fixed inputs under
// no-grad and under inference mode must follow the reference's.
template <typename PredictOf>
void ExpectInferenceFollowsParametersChangedInPlace(DenoiserImpl& fast, DenoiserImpl& reference,
                                                    const PredictOf& predict) {
  for (int change = 0; change < 3; ++change) {
    if (change > 0) {
      torch::NoGradGuard no_grad;
      const auto a = fast.parameters(), b = reference.parameters();
      for (size_t i = 0; i < a.size(); ++i) {
        const torch::Tensor delta = 0.1 * torch::randn_like(a[i]);
        a[i].add_(delta);
        b[i].add_(delta);
      }
    }
    torch::Tensor expected, no_grad, inference;
    {
      torch::NoGradGuard guard;
      expected = predict(reference);
      no_grad = predict(fast);
    }
    {
      torch::InferenceMode guard;
      inference = predict(fast);
    }
    EXPECT_LT(RelativeError(no_grad, expected), 2e-5) << "after change " << change;
    EXPECT_LT(RelativeError(inference, expected), 2e-5) << "after change " << change;
  }
}

}  // namespace stitchlab::testing
