#include "worker/planner/models/unet.h"

#include <algorithm>
#include <string>

#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"
#include "worker/planner/models/unet_levels.h"

namespace stitchlab::planner {
namespace {

namespace nn = torch::nn;

// Conv1d, GroupNorm, Mish under the names "0", "1", "2" (CleanDiffuser's, and the checkpoints'),
// with the convolution's output back in float32 for the normalisation (planner/precision.h).
nn::Sequential ConvBlock(int64_t in, int64_t out, int64_t kernel) {
  nn::Sequential block;
  block->push_back("0", nn::Conv1d(nn::Conv1dOptions(in, out, kernel).padding(kernel / 2)));
  block->push_back("float32", nn::Functional(Float32));
  block->push_back("1", nn::GroupNorm(nn::GroupNormOptions(UNetGroups(out), out)));
  block->push_back("2", nn::Mish());
  return block;
}

}  // namespace

int64_t UNetGroups(int64_t channels) {
  return std::max<int64_t>(1, std::min<int64_t>(8, channels / 4));
}

UNetResidualBlockImpl::UNetResidualBlockImpl(int64_t in, int64_t out, int64_t emb_dim,
                                             int64_t kernel) {
  block1_ = register_module("block1", ConvBlock(in, out, kernel));
  block2_ = register_module("block2", ConvBlock(out, out, kernel));
  emb_linear_ = register_module("emb_linear", nn::Linear(emb_dim, out));
  if (in != out) residual_ = register_module("residual", nn::Conv1d(in, out, 1));
}

torch::Tensor UNetResidualBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& emb) {
  torch::Tensor out = block1_->forward(x) + Float32(emb_linear_(Mish(emb))).unsqueeze(-1);
  out = block2_->forward(out);
  return out + (residual_ ? residual_(x) : x);
}

UNetImpl::UNetImpl(const UNetOptions& options, int64_t state_dim) : options_(options) {
  const int64_t md = options.model_dim, k = options.kernel_size;
  time_first_ = register_module("time_first", nn::Linear(options.time_embedding_dim, 4 * md));
  time_second_ = register_module("time_second", nn::Linear(4 * md, md));
  std::vector<int64_t> dims = {state_dim * (1 + 2 * options.fourier_features)};
  for (int64_t m : options.dim_mults) dims.push_back(md * m);
  UNetLevels::Build(
      *this, dims, [&](int64_t in, int64_t out) { return UNetResidualBlock(in, out, md, k); },
      down_blocks_, mid_blocks_, up_blocks_, downsamples_, upsamples_);
  final_ = register_module("final", ConvBlock(md, md, 5));
  final_->push_back("3", nn::Conv1d(md, state_dim, 1));
}

torch::Tensor UNetImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  torch::Tensor emb =
      SinusoidalEmbedding(t, options_.time_embedding_dim, options_.integer_time_embedding);
  emb = Float32(time_second_(Mish(time_first_(emb))));
  const torch::Tensor h =
      UNetLevels::Run(StateFourierFeatures(x, options_.fourier_features).permute({0, 2, 1}), emb,
                      down_blocks_, mid_blocks_, up_blocks_, downsamples_, upsamples_);
  return Float32(final_->forward(h)).permute({0, 2, 1});
}

}  // namespace stitchlab::planner
