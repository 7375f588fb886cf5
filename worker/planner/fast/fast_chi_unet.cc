#include "worker/planner/fast/fast_chi_unet.h"

#include <string>
#include <utility>
#include <vector>

#include "worker/planner/fast/unet_blocks.h"
#include "worker/planner/models/layers.h"

namespace stitchlab::planner {
namespace {

using fast::ConvBlock;
using fast::NamedParameters;
using fast::ResidualParts;

// The Sequential{conv, float32, norm, mish} whose parameter names begin with `prefix`.
ConvBlock BlockOf(NamedParameters& named, const std::string& prefix) {
  return ConvBlock::Of(named[prefix + "conv.weight"], named[prefix + "conv.bias"],
                       named[prefix + "norm.weight"], named[prefix + "norm.bias"]);
}

// Chi's residual block: block2(scale · block1(x) + bias) + x (or its 1×1 convolution), the
// FiLM applied in block1's fused pass; its projection's columns are the scale, then the bias.
torch::Tensor Residual(ResidualParts& p, const torch::Tensor& x, const torch::Tensor& films) {
  const torch::Tensor film = p.ProjectionOf(films);
  const int64_t out = film.size(1) / 2;
  return p.block2(p.block1(x, film.narrow(1, 0, out), film.narrow(1, out, out))) + p.Skip(x);
}

}  // namespace

FastChiUNetImpl::FastChiUNetImpl(const ChiUNetOptions& options, int64_t state_dim)
    : ChiUNetImpl(options, state_dim),
      levels_(std::make_unique<fast::TimeMajorLevels>(down_blocks_, mid_blocks_, up_blocks_,
                                                      downsamples_, upsamples_, final_, "film",
                                                      "out", BlockOf)) {}

FastChiUNetImpl::~FastChiUNetImpl() = default;

torch::Tensor FastChiUNetImpl::Run(const torch::Tensor& x, const torch::Tensor& emb) {
  const torch::Tensor films = levels_->Projections(Mish(emb));
  const torch::Tensor h = Float32(StateFourierFeatures(x, options_.fourier_features));  // [B, H, D]
  return levels_->Run(h, films, Residual);
}

}  // namespace stitchlab::planner
