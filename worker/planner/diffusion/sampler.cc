#include "worker/planner/diffusion/sampler.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "worker/planner/precision.h"

namespace stitchlab::planner {
namespace {

std::vector<NoiseLevel> MakeLevels(const Diffusion& diffusion, int64_t steps) {
  std::vector<NoiseLevel> levels;
  levels.push_back(NoiseLevel{0.0, 1.0, 0.0});
  const double low = diffusion.MinNetworkTime();
  const double high = diffusion.MaxNetworkTime();
  const bool discrete = diffusion.options().form == TimeForm::kDiscrete;
  for (int64_t j = 1; j <= steps; ++j) {
    const double fraction =
        steps == 1 ? 1.0 : static_cast<double>(j - 1) / static_cast<double>(steps - 1);
    double time = low + (high - low) * fraction;
    if (discrete) time = std::round(time);
    levels.push_back(diffusion.Level(time));
  }
  return levels;
}

absl::Status CheckInpainting(const Inpainting& inpainting, int64_t batch, int64_t horizon,
                             int64_t state_dim) {
  if (!inpainting.mask.defined()) return absl::OkStatus();
  if (!inpainting.prior.defined()) {
    return absl::InvalidArgumentError("inpainting.prior is required when inpainting.mask is set");
  }
  if (inpainting.mask.scalar_type() != torch::kBool) {
    return absl::InvalidArgumentError("inpainting.mask must be a bool tensor");
  }
  const std::vector<int64_t> shape = {batch, horizon, state_dim};
  const std::pair<const char*, torch::Tensor> fields[] = {{"inpainting.mask", inpainting.mask},
                                                          {"inpainting.prior", inpainting.prior}};
  for (const auto& [name, tensor] : fields) {
    const std::vector<int64_t> sizes = tensor.sizes().vec();
    bool ok = sizes.size() <= shape.size();
    for (size_t i = 0; ok && i < sizes.size(); ++i) {
      const int64_t want = shape[shape.size() - sizes.size() + i];
      ok = sizes[i] == want || sizes[i] == 1;
    }
    if (!ok) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, " of shape [", absl::StrJoin(sizes, ", "), "] does not broadcast to [",
                       absl::StrJoin(shape, ", "), "]"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Sampler> Sampler::Create(const Diffusion& diffusion, const SamplerOptions& options) {
  if (options.steps < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("sampler.steps must be >= 1, got ", options.steps));
  }
  if (!std::isfinite(options.clip) || options.clip < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("sampler.clip must be finite and >= 0, got ", options.clip));
  }
  if (!std::isfinite(options.temperature) || options.temperature < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("sampler.temperature must be finite and >= 0, got ", options.temperature));
  }
  const DiffusionOptions& process = diffusion.options();
  if (process.form == TimeForm::kDiscrete && options.steps > process.train_steps) {
    return absl::InvalidArgumentError(absl::StrCat(
        "sampler.steps (", options.steps, ") exceeds diffusion.train_steps (", process.train_steps,
        ") of a discrete-form model; it has no levels in between (use the continuous form)"));
  }
  return Sampler(diffusion, options, MakeLevels(diffusion, options.steps));
}

torch::Tensor Sampler::InitialNoise(int64_t batch, int64_t horizon, int64_t state_dim,
                                    const Inpainting& inpainting,
                                    torch::Generator& generator) const {
  const torch::Tensor noise =
      torch::randn({batch, horizon, state_dim}, generator, torch::kFloat32) * options_.temperature;
  return ApplyMask(noise, inpainting.mask, inpainting.prior);
}

torch::Tensor Sampler::Step(DenoiserImpl& model, const torch::Tensor& x, int64_t level,
                            const Inpainting& inpainting, torch::Generator& generator) const {
  const NoiseLevel& from = levels_[level];
  const NoiseLevel& to = levels_[level - 1];
  const torch::Tensor time = torch::full({x.size(0)}, from.network_time, torch::kFloat32);
  const auto scalar = [](double value) { return torch::scalar_tensor(value, torch::kFloat64); };
  torch::Tensor prediction;
  {
    ScopedBf16Compute compute(options_.bf16);
    prediction = model.Predict(x, time, inpainting.observations);
  }
  auto [clean, noise] =
      diffusion_.CleanAndNoise(x, scalar(from.alpha), scalar(from.sigma), prediction);
  if (options_.clip > 0) {
    clean = clean.clamp(-options_.clip, options_.clip);
    noise = Diffusion::NoiseFromClean(x, scalar(from.alpha), scalar(from.sigma), clean);
  }
  torch::Tensor next;
  if (options_.kind == SamplerKind::kDdim) {
    next = to.alpha * clean + to.sigma * noise;
  } else {
    // DDPM posterior q(x_to | x_from, x_0): std² = σ_to²/σ_from² · (1 − α_from²/α_to²), the
    // rest of σ_to carried by the predicted noise.
    const double ratio = from.alpha / to.alpha;
    const double std_dev = to.sigma / from.sigma * std::sqrt(std::max(0.0, 1.0 - ratio * ratio));
    const double carried = std::sqrt(std::max(0.0, to.sigma * to.sigma - std_dev * std_dev));
    next = to.alpha * clean + carried * noise;
    if (level > 1) {
      next = next + std_dev * torch::randn(x.sizes(), generator, torch::kFloat32);
    }
  }
  return ApplyMask(next, inpainting.mask, inpainting.prior);
}

absl::StatusOr<torch::Tensor> Sampler::Sample(DenoiserImpl& model, int64_t batch, int64_t horizon,
                                              int64_t state_dim, const Inpainting& inpainting,
                                              const SampleHooks& hooks) const {
  torch::Generator generator = MakeGenerator(options_.seed);
  return Sample(model, batch, horizon, state_dim, inpainting, hooks, generator);
}

absl::StatusOr<torch::Tensor> Sampler::Sample(DenoiserImpl& model, int64_t batch, int64_t horizon,
                                              int64_t state_dim, const Inpainting& inpainting,
                                              const SampleHooks& hooks,
                                              torch::Generator& generator) const {
  if (batch < 1 || horizon < 1 || state_dim < 1) {
    return absl::InvalidArgumentError(absl::StrCat("sample shape [", batch, ", ", horizon, ", ",
                                                   state_dim, "] must be positive"));
  }
  if (absl::Status status = CheckInpainting(inpainting, batch, horizon, state_dim); !status.ok()) {
    return status;
  }
  const bool was_training = model.is_training();
  model.eval();
  std::optional<torch::NoGradGuard> no_grad;
  if (!hooks.gradients) no_grad.emplace();
  absl::Status status;
  torch::Tensor x;
  try {
    x = InitialNoise(batch, horizon, state_dim, inpainting, generator);
    for (int64_t level = options_.steps; level >= 1 && status.ok(); --level) {
      const torch::Tensor x_t = hooks.gradients ? x.detach().requires_grad_(true) : x;
      Inpainting step = inpainting;
      if (hooks.condition_of) step.observations = hooks.condition_of(x_t, level);
      const torch::Tensor x_next = Step(model, x_t, level, step, generator);
      if (hooks.on_step) {
        status = hooks.on_step(SamplerStep{options_.steps - level, level, levels_[level],
                                           levels_[level - 1], x_t, x_next, step.observations});
      }
      x = x_next.detach();
    }
  } catch (const c10::Error& error) {
    status = absl::InternalError(absl::StrCat("sampling failed: ", error.what_without_backtrace()));
  }
  model.train(was_training);
  if (!status.ok()) return status;
  return x;
}

}  // namespace stitchlab::planner
