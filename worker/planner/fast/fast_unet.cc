#include "worker/planner/fast/fast_unet.h"

#include <string>
#include <utility>
#include <vector>

#include "worker/planner/fast/unet_blocks.h"
#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"

namespace stitchlab::planner {
namespace {

using fast::ConvBlock;
using fast::NamedParameters;
using fast::ResidualParts;

// The Sequential{Conv1d, GroupNorm, Mish} whose parameter names begin with `prefix`.
ConvBlock BlockOf(NamedParameters& named, const std::string& prefix) {
  return ConvBlock::Of(named[prefix + "0.weight"], named[prefix + "0.bias"],
                       named[prefix + "1.weight"], named[prefix + "1.bias"]);
}

// Janner's residual block: block2(block1(x) + e) + x (or its 1×1 convolution), the time bias
// e added in block1's fused pass.
torch::Tensor Residual(ResidualParts& p, const torch::Tensor& x, const torch::Tensor& projections) {
  return p.block2(p.block1(x, {}, p.ProjectionOf(projections))) + p.Skip(x);
}

}  // namespace

FastUNetImpl::FastUNetImpl(const UNetOptions& options, int64_t state_dim)
    : UNetImpl(options, state_dim),
      levels_(std::make_unique<fast::TimeMajorLevels>(down_blocks_, mid_blocks_, up_blocks_,
                                                      downsamples_, upsamples_, final_,
                                                      "emb_linear", "3", BlockOf)) {}

FastUNetImpl::~FastUNetImpl() = default;

torch::Tensor FastUNetImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  torch::Tensor emb =
      SinusoidalEmbedding(t, options_.time_embedding_dim, options_.integer_time_embedding);
  emb = Float32(time_second_(Mish(time_first_(emb))));
  const torch::Tensor projections = levels_->Projections(Mish(emb));
  const torch::Tensor h = Float32(StateFourierFeatures(x, options_.fourier_features));  // [B, H, D]
  return levels_->Run(h, projections, Residual);
}

}  // namespace stitchlab::planner
