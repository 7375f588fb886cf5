#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/planner/diffusion/sampler.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// What the receptive field is the gradient of, at each denoising step x_t → x_next.
enum class GradientOf {
  // The denoiser's clean estimate x̂_0(x_t) (Niedoba et al.'s denoiser gradient), the default.
  // Early in generation x̂_0 hardly depends on x_t at the centre and the map shows what the
  // network integrates; late, x̂_0 ≈ x_t and the field shrinks to a few states.
  kCleanEstimate,
  // The sampler's step x_next(x_t), the paper's formula read literally. Its Jacobian is
  // a·I + b·∂x̂_0/∂x_t with a ≈ 1 and b of order 1/steps, so the identity holds most of the mass
  // and the 50 % window is 1 state at almost every step, whatever the model (measured: 48 of 50
  // steps for Eq-Net and U-Net alike).
  kStep,
};

struct ReceptiveFieldOptions {
  int64_t samples = 50;  // plans generated (one batch); the map is their mean.
  int64_t horizon = 64;
  int64_t state_dim = 2;
  double mass = 0.5;  // the window holds this fraction of the gradient mass.
  GradientOf of = GradientOf::kCleanEstimate;
  // K >= 2, for a chunk network (DenoiserImpl::neighbour_overlap() = N > 0, CompDiffuser): plans
  // of K chunks of `horizon` states sampled as SampleChunks does (from the origin of the
  // normalised space, no goal), y stitched by BlendChunks, and the map over the stitched plan's
  // K·horizon − (K − 1)·N positions, each x_t state's gradient counted where it lies in the plan.
  // The gradient reaches other chunks through the neighbours' overlaps: the field through
  // neighbour conditioning. 0: a chunk network's chunk stands alone (its own ends as neighbours).
  int64_t chunks = 0;
  // A conditioned network's condition (DenoiserImpl::condition_states, reads_goal), normalised,
  // [1, rows, state_dim], given to every sample at every step; undefined: none.
  torch::Tensor condition;
};

// The receptive field of a denoiser during generation (paper §4.4).
struct ReceptiveFieldMap {
  // [steps, horizon] (the stitched plan's length with chunks): for denoising step s (0 = the
  // first, from noise), the mean over samples of
  // Σ_d |∂(Σ_d' y[centre, d']) / ∂x_t[j, d]| for every position j, with y = x̂_0(x_t) or x_next, by
  // ReceptiveFieldOptions::of.
  torch::Tensor gradient;
  // Per step: the width of the window centred on the centre that holds `mass` of the step's
  // gradient mass (odd, 1 … horizon).
  std::vector<int64_t> window;
  // The locality measure, locality_integral: Σ over steps of window / horizon, in [steps/horizon,
  // steps] (lower is more local); and locality_fraction, the same as a mean over steps, in
  // [0, 1]. Two names for two quantities: the result values, tables and figures use these.
  double locality_integral = 0;
  double locality_fraction = 0;
  int64_t centre = 0;
};

// Samples with `sampler` while taking one backward pass per denoising step (autodiff through that
// step only). The model is left in the mode it had.
absl::StatusOr<ReceptiveFieldMap> MeasureReceptiveField(DenoiserImpl& model, const Sampler& sampler,
                                                        const ReceptiveFieldOptions& options);

// The centred window width holding `mass` of `profile`'s total (a 1-D, non-negative tensor).
int64_t CentredMassWindow(const torch::Tensor& profile, int64_t centre, double mass);

struct ShiftProbeOptions {
  double patch_variance = 10;  // σ² of the Gaussian patch, in states².
  int64_t patch_width = 50;    // states the patch covers.
  int64_t shift = 40;
  int64_t horizon = 128;
  int64_t state_dim = 2;
  double network_time = 0.5;  // the time the denoiser is given (Diffusion::Level units).
  torch::Tensor condition;    // as ReceptiveFieldOptions::condition.
};

// The appendix's shift-equivariance probe: a zero trajectory with a Gaussian patch, and the same
// with the patch shifted by `shift` (the two placements centred on the horizon together); the
// denoiser runs once on each. Returns
// ‖out_shifted[patch + shift] − out[patch]‖ / ‖out[patch]‖ over the patch's positions (0 for an
// exactly equivariant network). INVALID_ARGUMENT if the patches do not fit in the horizon.
absl::StatusOr<double> ShiftEquivarianceError(DenoiserImpl& model,
                                              const ShiftProbeOptions& options);

}  // namespace stitchlab::planner
