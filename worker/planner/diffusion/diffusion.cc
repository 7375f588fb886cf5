#include "worker/planner/diffusion/diffusion.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace stitchlab::planner {

absl::StatusOr<Diffusion> Diffusion::Create(const DiffusionOptions& options) {
  if (options.form == TimeForm::kDiscrete && options.train_steps < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "diffusion.train_steps must be >= 1 in the discrete form, got ", options.train_steps));
  }
  if (!(options.time_scale > 0) || !std::isfinite(options.time_scale)) {
    return absl::InvalidArgumentError(
        absl::StrCat("diffusion.time_scale must be a positive number, got ", options.time_scale));
  }
  Diffusion diffusion(options);
  if (options.form == TimeForm::kDiscrete) {
    std::vector<double> alpha, sigma;
    for (int64_t k = 0; k < options.train_steps; ++k) {
      const double t = DiscreteTime(k, options.train_steps);
      alpha.push_back(Alpha(options.schedule, t));
      sigma.push_back(Sigma(options.schedule, t));
    }
    diffusion.grid_alpha_ = torch::tensor(alpha, torch::kFloat64).to(torch::kFloat32);
    diffusion.grid_sigma_ = torch::tensor(sigma, torch::kFloat64).to(torch::kFloat32);
  }
  return diffusion;
}

NoiseLevel Diffusion::Level(double network_time) const {
  const double t =
      options_.form == TimeForm::kDiscrete
          ? DiscreteTime(static_cast<int64_t>(std::llround(network_time)), options_.train_steps)
          : network_time / options_.time_scale;
  return NoiseLevel{network_time, Alpha(options_.schedule, t), Sigma(options_.schedule, t)};
}

double Diffusion::MinNetworkTime() const {
  return options_.form == TimeForm::kDiscrete ? 0.0 : kMinTime * options_.time_scale;
}

double Diffusion::MaxNetworkTime() const {
  return options_.form == TimeForm::kDiscrete ? static_cast<double>(options_.train_steps - 1)
                                              : MaxTime(options_.schedule) * options_.time_scale;
}

NoisedBatch Diffusion::AddNoise(const torch::Tensor& x0, const torch::Tensor& mask,
                                torch::Generator& generator) const {
  const int64_t batch = x0.size(0);
  const auto float_options = x0.options().dtype(torch::kFloat32);
  torch::Tensor network_time, alpha, sigma;
  if (options_.form == TimeForm::kDiscrete) {
    const torch::Tensor k =
        torch::randint(options_.train_steps, {batch}, generator, x0.options().dtype(torch::kLong));
    network_time = k.to(torch::kFloat32);
    alpha = grid_alpha_.index_select(0, k);
    sigma = grid_sigma_.index_select(0, k);
  } else {
    const double t_max = MaxTime(options_.schedule);
    const torch::Tensor t =
        torch::rand({batch}, generator, float_options) * (t_max - kMinTime) + kMinTime;
    network_time = t * options_.time_scale;
    // α and σ in double: 1 − α² loses most of its digits in float32 near t = 0.
    const torch::Tensor alpha64 = Alpha(options_.schedule, t.to(torch::kFloat64));
    alpha = alpha64.to(torch::kFloat32);
    sigma = torch::sqrt(torch::clamp_min(1.0 - alpha64 * alpha64, 0.0)).to(torch::kFloat32);
  }
  const torch::Tensor noise = torch::randn(x0.sizes(), generator, float_options);
  alpha = alpha.view({batch, 1, 1});
  sigma = sigma.view({batch, 1, 1});
  torch::Tensor x_t = ApplyMask(alpha * x0 + sigma * noise, mask, x0);
  return NoisedBatch{x_t, network_time, options_.prediction == Prediction::kNoise ? noise : x0,
                     alpha, sigma};
}

torch::Tensor Diffusion::Loss(DenoiserImpl& model, const torch::Tensor& x0,
                              const torch::Tensor& mask, torch::Generator& generator,
                              const torch::Tensor& observations,
                              const EndpointConditions& endpoints) const {
  return LossOf(model, DrawLossTerms(x0, mask, generator, observations, endpoints,
                                     model.neighbour_overlap()));
}

LossTerms Diffusion::DrawLossTerms(const torch::Tensor& x0, const torch::Tensor& mask,
                                   torch::Generator& generator, const torch::Tensor& observations,
                                   const EndpointConditions& endpoints,
                                   int64_t neighbour_overlap) const {
  const int64_t b = x0.size(0), h = x0.size(1), d = x0.size(2);
  const bool neighbours = neighbour_overlap > 0 && !observations.defined();
  // Inpainted sides are drawn before the noise, which they mask; otherwise after it, the order
  // of the runs before inpainting existed.
  const bool inpaint = neighbours && endpoints.inpaint && endpoints.probability > 0;
  EndpointSides sides;
  torch::Tensor loss_mask = mask;
  if (inpaint) {
    sides = DrawEndpointSides(b, endpoints.probability, generator);
    loss_mask = EndpointMask(mask, sides, h, d);
  }
  LossTerms terms{AddNoise(x0, loss_mask, generator), observations, loss_mask};
  if (neighbours) {
    // The neighbours' overlaps are drawn at x_t's level with noise of their own, as the chunks
    // beside a chunk are when a plan is sampled (SampleChunks).
    if (!inpaint) sides = DrawEndpointSides(b, endpoints.probability, generator);
    const torch::Tensor clean = NeighbourConditions(x0, neighbour_overlap, sides);
    terms.conditions = terms.noised.alpha * clean +
                       terms.noised.sigma * torch::randn(clean.sizes(), generator, clean.options());
  }
  // A mask broadcasts over the batch (the trainer's) or has one row per sample (inpainted
  // sides): count the kept entries of its own rows only.
  terms.kept_per_sample = static_cast<double>(h * d);
  if (loss_mask.defined()) {
    const int64_t rows = loss_mask.dim() == 3 ? loss_mask.size(0) : 1;
    terms.kept_per_sample =
        torch::logical_not(loss_mask).expand({b, h, d}).slice(0, 0, rows).sum().item<double>() /
        rows;
  }
  return terms;
}

torch::Tensor Diffusion::LossOf(DenoiserImpl& model, const LossTerms& terms) {
  const NoisedBatch& batch = terms.noised;
  const torch::Tensor prediction = model.Predict(batch.x_t, batch.network_time, terms.conditions);
  const torch::Tensor error = (prediction - batch.target).square();
  if (!terms.mask.defined()) return error.mean();
  const torch::Tensor keep =
      torch::logical_not(terms.mask).expand_as(error).to(error.scalar_type());
  const double kept = std::max(1.0, terms.kept_per_sample * static_cast<double>(terms.batch()));
  return (error * keep).sum() / kept;
}

LossTerms LossTerms::Slice(int64_t begin, int64_t end) const {
  const auto rows = [&](const torch::Tensor& t) {
    return t.defined() ? t.slice(0, begin, end) : t;
  };
  // The mask broadcasts over the batch unless it has one row per sample.
  const torch::Tensor sliced_mask = mask.defined() && mask.size(0) > 1 ? rows(mask) : mask;
  return LossTerms{{rows(noised.x_t), rows(noised.network_time), rows(noised.target),
                    rows(noised.alpha), rows(noised.sigma)},
                   rows(conditions),
                   sliced_mask,
                   kept_per_sample};
}

torch::Tensor Diffusion::CleanFromNoise(const torch::Tensor& x_t, const torch::Tensor& alpha,
                                        const torch::Tensor& sigma, const torch::Tensor& noise) {
  return (x_t - sigma * noise) / alpha;
}

torch::Tensor Diffusion::NoiseFromClean(const torch::Tensor& x_t, const torch::Tensor& alpha,
                                        const torch::Tensor& sigma, const torch::Tensor& clean) {
  return (x_t - alpha * clean) / sigma;
}

std::pair<torch::Tensor, torch::Tensor> Diffusion::CleanAndNoise(
    const torch::Tensor& x_t, const torch::Tensor& alpha, const torch::Tensor& sigma,
    const torch::Tensor& prediction) const {
  if (options_.prediction == Prediction::kNoise) {
    return {CleanFromNoise(x_t, alpha, sigma, prediction), prediction};
  }
  return {prediction, NoiseFromClean(x_t, alpha, sigma, prediction)};
}

torch::Generator MakeGenerator(uint64_t seed) {
  return at::make_generator<at::CPUGeneratorImpl>(seed);
}

EndpointSides DrawEndpointSides(int64_t batch, double p, torch::Generator& generator) {
  if (!(p > 0)) return {};
  const auto options = torch::TensorOptions().dtype(torch::kFloat32);
  EndpointSides sides;
  sides.first = torch::rand({batch, 1, 1}, generator, options) < p;
  sides.last = torch::rand({batch, 1, 1}, generator, options) < p;
  return sides;
}

torch::Tensor NeighbourConditions(const torch::Tensor& x0, int64_t n, const EndpointSides& sides) {
  const int64_t b = x0.size(0), h = x0.size(1), d = x0.size(2);
  torch::Tensor previous = x0.slice(1, 0, n), next = x0.slice(1, h - n);
  if (sides.first.defined()) {
    previous = torch::where(sides.first, x0.slice(1, 0, 1).expand({b, n, d}), previous);
    next = torch::where(sides.last, x0.slice(1, h - 1).expand({b, n, d}), next);
  }
  return torch::cat({previous, next}, 1);
}

torch::Tensor EndpointMask(const torch::Tensor& mask, const EndpointSides& sides, int64_t horizon,
                           int64_t state_dim) {
  const int64_t b = sides.first.size(0);
  torch::Tensor out = torch::zeros({b, horizon, state_dim}, torch::kBool);
  out.slice(1, 0, 1).copy_(sides.first.expand({b, 1, state_dim}));
  out.slice(1, horizon - 1).copy_(sides.last.expand({b, 1, state_dim}));
  return mask.defined() ? torch::logical_or(out, mask) : out;
}

torch::Tensor ApplyMask(const torch::Tensor& x, const torch::Tensor& mask,
                        const torch::Tensor& prior) {
  if (!mask.defined()) return x;
  return torch::where(mask, prior, x);
}

}  // namespace stitchlab::planner
