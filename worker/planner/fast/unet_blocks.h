#pragma once

#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

#include "worker/planner/fast/time_major_conv.h"
#include "worker/planner/torch.h"

// The pieces the time-major U-Nets share (fast_unet.cc, Janner's; fast_chi_unet.cc, Chi's):
// conv blocks with their fused GroupNorm + Mish, the stride-2 downsampling and the
// transposed-convolution upsampling, and the weights derived from parameters.
namespace stitchlab::planner::fast {

// A weight made from parameters: remade on every call under grad mode, where autograd must see
// it, and without grad mode kept until a source parameter's storage or version changes.
class DerivedWeight {
 public:
  // `make` () → the weight, from `sources`.
  template <typename Make>
  torch::Tensor Get(const std::vector<torch::Tensor>& sources, const Make& make) {
    if (torch::GradMode::is_enabled()) return make();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!value_.defined() || !MadeFrom(sources)) {
      // Made as an ordinary tensor even in inference mode: the packed weights read its version.
      c10::InferenceMode ordinary(false);
      torch::NoGradGuard no_grad;
      value_ = make();
      key_.clear();
      for (const torch::Tensor& source : sources) {
        key_.emplace_back(source.data_ptr(), source._version());
      }
    }
    return value_;
  }

 private:
  bool MadeFrom(const std::vector<torch::Tensor>& sources) const;

  std::mutex mutex_;
  std::vector<std::pair<const void*, uint32_t>> key_;  // guarded by mutex_
  torch::Tensor value_;                                // guarded by mutex_
};

// GroupNorm → Mish (→ × scale[b, c]) (→ + add[b, c]) on y [B, L, C] float32 contiguous, one
// autograd node under grad mode. `scale` and `add` [B, C] may be undefined (no such term).
torch::Tensor GroupNormMish(const torch::Tensor& y, const torch::Tensor& gain,
                            const torch::Tensor& beta, const torch::Tensor& scale,
                            const torch::Tensor& add, int64_t groups);

// conv (zero padding k/2) → GroupNorm → Mish (→ × scale) (→ + add): CleanDiffuser's conv block.
struct ConvBlock {
  torch::Tensor weight, bias, gain, beta;
  int64_t groups = 1;
  TimeMajorConv conv;

  // weight [out, in, k] of the convolution; gain and beta of the GroupNorm.
  static ConvBlock Of(const torch::Tensor& weight, const torch::Tensor& bias,
                      const torch::Tensor& gain, const torch::Tensor& beta);

  torch::Tensor operator()(const torch::Tensor& x, const torch::Tensor& scale = {},
                           const torch::Tensor& add = {}) {
    return GroupNormMish(conv(x, weight, bias), gain, beta, scale, add, groups);
  }
};

// Conv1d(C, C, 3, stride 2, padding 1), as the U-Nets build it.
struct Downsample {
  torch::Tensor weight, bias;
  TimeMajorConv conv{ConvGeometry{3, 2, 1, 1}};

  torch::Tensor operator()(const torch::Tensor& x) { return conv(x, weight, bias); }
};

// ConvTranspose1d(kernel 4, stride 2, padding 1) with weight w [in, out, 4] as one stride-1
// kernel-3 convolution to 2·out channels, the even and the odd output positions:
// y[2m] = w₁·x[m] + w₃·x[m − 1] and y[2m + 1] = w₂·x[m] + w₀·x[m + 1]. Time-major, row m of
// its output is y[2m] then y[2m + 1]: the doubled horizon is a view.
struct Upsample {
  torch::Tensor weight, bias;
  TimeMajorConv conv{ConvGeometry{3, 1, 1, 1}};
  DerivedWeight phase_weight, phase_bias;

  torch::Tensor operator()(const torch::Tensor& x);
};

}  // namespace stitchlab::planner::fast
