#include "worker/planner/models/time_embedding.h"

#include "worker/planner/models/layers.h"

namespace stitchlab::planner {

torch::Tensor SinusoidalEmbedding(const torch::Tensor& t, int64_t dim, bool integer_frequencies) {
  const int64_t half = dim / 2;
  const double scale = std::log(10000.0) / static_cast<double>(std::max<int64_t>(1, half - 1));
  torch::Tensor frequencies =
      torch::exp(torch::arange(half, t.options().dtype(torch::kFloat32)) * -scale);
  if (integer_frequencies) frequencies = frequencies.trunc();
  torch::Tensor angles = t.to(torch::kFloat32).unsqueeze(1) * frequencies.unsqueeze(0);
  return torch::cat({angles.sin(), angles.cos()}, 1);
}

torch::Tensor PositionalEmbedding(const torch::Tensor& t, int64_t dim) {
  const int64_t half = dim / 2;
  const torch::Tensor frequencies =
      torch::pow(1.0 / 10000.0, torch::arange(half, t.options().dtype(torch::kFloat32)) /
                                    static_cast<double>(half));
  const torch::Tensor angles = t.to(torch::kFloat32).unsqueeze(1) * frequencies.unsqueeze(0);
  return torch::cat({angles.cos(), angles.sin()}, 1);
}

TimeMlpImpl::TimeMlpImpl(int64_t dim, bool integer_frequencies)
    : dim_(dim), integer_frequencies_(integer_frequencies) {
  first_ = register_module("first", torch::nn::Linear(dim, 4 * dim));
  second_ = register_module("second", torch::nn::Linear(4 * dim, dim));
}

torch::Tensor TimeMlpImpl::forward(const torch::Tensor& t) {
  torch::Tensor e = SinusoidalEmbedding(t, dim_, integer_frequencies_);
  return Float32(second_(Mish(first_(e))));
}

}  // namespace stitchlab::planner
