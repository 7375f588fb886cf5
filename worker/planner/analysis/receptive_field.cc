#include "worker/planner/analysis/receptive_field.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "worker/planner/diffusion/chunked.h"

namespace stitchlab::planner {

int64_t CentredMassWindow(const torch::Tensor& profile, int64_t centre, double mass) {
  const torch::Tensor p = profile.to(torch::kFloat64).contiguous();
  const double* v = p.data_ptr<double>();
  const int64_t n = p.numel();
  double total = 0;
  for (int64_t i = 0; i < n; ++i) total += v[i];
  if (total <= 0) return 1;
  double held = v[centre];
  for (int64_t radius = 0;; ++radius) {
    if (held >= mass * total - 1e-12 * total) return std::min<int64_t>(2 * radius + 1, n);
    if (centre - radius - 1 < 0 && centre + radius + 1 >= n) return n;
    if (centre - radius - 1 >= 0) held += v[centre - radius - 1];
    if (centre + radius + 1 < n) held += v[centre + radius + 1];
  }
}

absl::StatusOr<ReceptiveFieldMap> MeasureReceptiveField(DenoiserImpl& model, const Sampler& sampler,
                                                        const ReceptiveFieldOptions& options) {
  if (options.samples < 1 || options.horizon < 1 || options.state_dim < 1) {
    return absl::InvalidArgumentError("receptive_field: samples, horizon, state_dim must be > 0");
  }
  if (!(options.mass > 0 && options.mass <= 1)) {
    return absl::InvalidArgumentError("receptive_field: mass must be in (0, 1]");
  }
  const int64_t chunks = options.chunks, overlap = model.neighbour_overlap();
  const int64_t h = options.horizon;
  if (chunks != 0 && (chunks < 2 || overlap < 1 || overlap >= h)) {
    return absl::InvalidArgumentError(absl::StrCat("receptive_field: chunks ", chunks,
                                                   overlap < 1
                                                       ? " needs a chunk network (model."
                                                         "neighbour_overlap is 0)"
                                                       : " must be >= 2 with overlap < horizon"));
  }
  const int64_t stride = h - overlap;  // where chunk c starts in the stitched plan: c · stride
  const int64_t length = chunks > 0 ? chunks * h - (chunks - 1) * overlap : h;
  ReceptiveFieldMap map;
  map.centre = length / 2;
  std::vector<torch::Tensor> rows;
  SampleHooks hooks;
  hooks.gradients = true;
  hooks.on_step = [&](const SamplerStep& step) -> absl::Status {
    try {
      torch::Tensor y = step.x_next;
      if (options.of == GradientOf::kCleanEstimate) {
        const torch::Tensor time =
            torch::full({step.x_t.size(0)}, step.from.network_time, torch::kFloat32);
        y = sampler.diffusion()
                .CleanAndNoise(step.x_t, torch::scalar_tensor(step.from.alpha, torch::kFloat64),
                               torch::scalar_tensor(step.from.sigma, torch::kFloat64),
                               model.Predict(step.x_t, time, step.condition))
                .first;
      }
      if (chunks > 0) y = BlendChunks(y.view({-1, chunks, h, options.state_dim}), overlap);
      torch::Tensor target = y.select(1, map.centre).sum();
      torch::Tensor grad = torch::autograd::grad({target}, {step.x_t})[0];
      torch::Tensor profile = grad.abs().sum(2);  // [samples (· chunks), h]
      if (chunks > 0) {
        const torch::Tensor per_chunk = profile.view({-1, chunks, h});
        torch::Tensor plan = torch::zeros({per_chunk.size(0), length}, profile.options());
        for (int64_t c = 0; c < chunks; ++c) {
          plan.slice(1, c * stride, c * stride + h) += per_chunk.select(1, c);
        }
        profile = plan;
      }
      rows.push_back(profile.mean(0).detach());  // [length]
    } catch (const c10::Error& e) {
      return absl::InternalError(absl::StrCat("receptive field: ", e.what_without_backtrace()));
    }
    return absl::OkStatus();
  };
  absl::StatusOr<torch::Tensor> plans;
  if (chunks > 0) {
    torch::Generator generator = MakeGenerator(sampler.options().seed);
    const ChunkedPlan plan{chunks, torch::zeros({options.samples, options.state_dim}), {}};
    plans =
        SampleChunks(sampler, model, options.samples, h, options.state_dim, plan, generator, hooks);
  } else {
    Inpainting conditioned;
    if (options.condition.defined()) {
      conditioned.observations = options.condition.expand(
          {options.samples, options.condition.size(1), options.condition.size(2)});
    }
    plans = sampler.Sample(model, options.samples, h, options.state_dim, conditioned, hooks);
  }
  if (!plans.ok()) return plans.status();
  map.gradient = torch::stack(rows);
  for (int64_t s = 0; s < map.gradient.size(0); ++s) {
    const int64_t w = CentredMassWindow(map.gradient[s], map.centre, options.mass);
    map.window.push_back(w);
    map.locality_integral += static_cast<double>(w) / static_cast<double>(length);
  }
  map.locality_fraction = map.locality_integral / static_cast<double>(map.window.size());
  return map;
}

absl::StatusOr<double> ShiftEquivarianceError(DenoiserImpl& model,
                                              const ShiftProbeOptions& options) {
  // The patch and its shifted copy are centred on the horizon together.
  const int64_t start = (options.horizon - options.patch_width - options.shift) / 2;
  if (options.patch_width < 1 || options.shift < 0 || start < 0 ||
      start + options.patch_width + options.shift > options.horizon) {
    return absl::InvalidArgumentError(absl::StrCat("shift probe: a patch of ", options.patch_width,
                                                   " states shifted by ", options.shift,
                                                   " does not fit in horizon ", options.horizon));
  }
  try {
    torch::NoGradGuard no_grad;
    const bool was_training = model.is_training();
    model.eval();
    torch::Tensor positions = torch::arange(options.patch_width, torch::kFloat32) -
                              static_cast<double>(options.patch_width - 1) / 2;
    torch::Tensor patch = torch::exp(-positions.pow(2) / (2 * options.patch_variance));
    torch::Tensor x = torch::zeros({2, options.horizon, options.state_dim});
    x[0].narrow(0, start, options.patch_width) = patch.unsqueeze(1);
    x[1].narrow(0, start + options.shift, options.patch_width) = patch.unsqueeze(1);
    torch::Tensor t = torch::full({2}, options.network_time);
    const torch::Tensor condition =
        options.condition.defined()
            ? options.condition.expand({2, options.condition.size(1), options.condition.size(2)})
            : torch::Tensor();
    torch::Tensor out = model.Predict(x, t, condition);
    model.train(was_training);
    torch::Tensor reference = out[0].narrow(0, start, options.patch_width);
    torch::Tensor shifted = out[1].narrow(0, start + options.shift, options.patch_width);
    const double norm = reference.norm().item<double>();
    if (norm == 0) return (shifted - reference).norm().item<double>() == 0 ? 0.0 : INFINITY;
    return (shifted - reference).norm().item<double>() / norm;
  } catch (const c10::Error& e) {
    return absl::InternalError(absl::StrCat("shift probe: ", e.what_without_backtrace()));
  }
}

}  // namespace stitchlab::planner
