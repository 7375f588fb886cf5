#pragma once

#include "worker/runner.h"

namespace stitchlab::worker {

// The `analyze` job on the parent train job's "checkpoint" (paper §4.4 and appendix):
// - receptive_field: samples `samples` plans with `steps` DDPM steps while taking
//   |∂y[centre]/∂x_t[j]| per step, y the clean estimate x̂_0 (default) or the step x_next
//   (gradient_of); outputs "receptive_field" (a
//   stitchlab.v1.ReceptiveFieldRecord) and "receptive_field_png" (the heat map, x = denoising
//   step, y = position, the 50 % window outlined); metric series "rf_window" (window per step);
// - shift_equivariance: the Gaussian-patch probe at the model's horizon. The appendix's patch
//   (width 50, σ² 10, shift 40, at horizon 128) is scaled to the trained horizon unless the config
//   sets its fields.
// Result values: locality_integral, locality_fraction, rf_first_window, rf_last_window,
// equivariance_error; with executed_states (a closed-loop planner's executed episode, in planned
// states) also executed_states, executed_field_states (the states one executed state is
// generated from) and executed_locality_integral / _fraction (each step's window over the
// executed plan).
class AnalyzeRunner final : public Runner {
 public:
  absl::StatusOr<JobOutcome> Run(JobContext& context) override;
};

}  // namespace stitchlab::worker
