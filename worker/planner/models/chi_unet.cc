#include "worker/planner/models/chi_unet.h"

#include <string>

#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"
#include "worker/planner/models/unet.h"
#include "worker/planner/models/unet_levels.h"

namespace stitchlab::planner {
namespace {

namespace nn = torch::nn;

// Conv1d (same length), GroupNorm (CleanDiffuser's GroupNorm1d(dim, 8, 4)), Mish; the
// convolution's output back in float32 for the normalisation (planner/precision.h).
nn::Sequential ConvBlock(int64_t in, int64_t out, int64_t kernel) {
  nn::Sequential block;
  block->push_back("conv", nn::Conv1d(nn::Conv1dOptions(in, out, kernel).padding(kernel / 2)));
  block->push_back("float32", nn::Functional(Float32));
  block->push_back("norm", nn::GroupNorm(nn::GroupNormOptions(UNetGroups(out), out)));
  block->push_back("mish", nn::Mish());
  return block;
}

}  // namespace

ChiResidualBlockImpl::ChiResidualBlockImpl(int64_t in, int64_t out, int64_t emb_dim, int64_t kernel)
    : out_(out) {
  block1_ = register_module("block1", ConvBlock(in, out, kernel));
  block2_ = register_module("block2", ConvBlock(out, out, kernel));
  film_ = register_module("film", nn::Linear(emb_dim, 2 * out));
  if (in != out) residual_ = register_module("residual", nn::Conv1d(in, out, 1));
}

torch::Tensor ChiResidualBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& emb) {
  const torch::Tensor film = Float32(film_(Mish(emb))).view({emb.size(0), 2, out_, 1});
  torch::Tensor h = film.select(1, 0) * block1_->forward(x) + film.select(1, 1);
  h = block2_->forward(h);
  return h + (residual_ ? Float32(residual_(x)) : x);
}

ChiUNetImpl::ChiUNetImpl(const ChiUNetOptions& options, int64_t state_dim)
    : options_(options), state_dim_(state_dim) {
  const int64_t md = options.model_dim, k = options.kernel_size, e = options.time_embedding_dim;
  time_first_ = register_module("time_first", nn::Linear(e, 4 * e));
  time_second_ = register_module("time_second", nn::Linear(4 * e, e));
  int64_t emb_dim = e;
  const int64_t condition_rows = options.observation_states + (options.goal_condition ? 1 : 0);
  if (condition_rows > 0) {
    observation_encoder_ =
        register_module("observation_encoder", nn::Linear(condition_rows * state_dim, e));
    emb_dim = 2 * e;
  }
  std::vector<int64_t> dims = {state_dim * (1 + 2 * options.fourier_features)};
  for (int64_t m : options.dim_mults) dims.push_back(md * m);
  UNetLevels::Build(
      *this, dims, [&](int64_t in, int64_t out) { return ChiResidualBlock(in, out, emb_dim, k); },
      down_blocks_, mid_blocks_, up_blocks_, downsamples_, upsamples_);
  final_ = register_module("final", ConvBlock(md, md, k));
  final_->push_back("out", nn::Conv1d(md, state_dim, 1));
}

torch::Tensor ChiUNetImpl::TimeEmbedding(const torch::Tensor& t) {
  return Float32(
      time_second_(Mish(time_first_(PositionalEmbedding(t, options_.time_embedding_dim)))));
}

torch::Tensor ChiUNetImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  torch::Tensor emb = TimeEmbedding(t);
  // CleanDiffuser's ChiUNet1d without a condition: zeros in the condition's half.
  if (observation_encoder_) emb = torch::cat({emb, torch::zeros_like(emb)}, 1);
  return Run(x, emb);
}

torch::Tensor ChiUNetImpl::ConditionedForward(const torch::Tensor& x, const torch::Tensor& t,
                                              const torch::Tensor& observations) {
  if (!observation_encoder_) return forward(x, t);
  TORCH_CHECK(
      observations.dim() == 3 &&
          observations.size(1) == options_.observation_states + (options_.goal_condition ? 1 : 0),
      "ChiUNet: the condition must be [batch, observation_states + goal, state_dim]");
  return Run(
      x, torch::cat({TimeEmbedding(t), Float32(observation_encoder_(observations.flatten(1)))}, 1));
}

torch::Tensor ChiUNetImpl::Run(const torch::Tensor& x, const torch::Tensor& emb) {
  const torch::Tensor h =
      UNetLevels::Run(StateFourierFeatures(x, options_.fourier_features).permute({0, 2, 1}), emb,
                      down_blocks_, mid_blocks_, up_blocks_, downsamples_, upsamples_);
  return Float32(final_->forward(h)).permute({0, 2, 1});
}

}  // namespace stitchlab::planner
