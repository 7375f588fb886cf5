#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "worker/planner/models/layers.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// The level structure Janner's temporal U-Net (unet.h) and Chi's conditional U-Net (chi_unet.h)
// share: for widths dims[0] (the input) … dims[L], each level has two residual blocks, then a
// stride-2 convolution (k3) except the last; two middle blocks; the up path takes
// channel-concatenated skips of all but the first level (CleanDiffuser's in_out[1:] reversed)
// with transposed-convolution (k4, stride 2) upsampling. Blocks are TORCH_MODULE holders made by
// make(in, out), whose forward takes (h, emb). The modules are registered on `owner` under the
// names the checkpoints use: down0 …, mid0, mid1, up0 …, downsample0 …, upsample0 ….
struct UNetLevels {
  template <typename Block, typename MakeBlock>
  static void Build(torch::nn::Module& owner, const std::vector<int64_t>& dims,
                    const MakeBlock& make, std::vector<Block>& down, std::vector<Block>& mid,
                    std::vector<Block>& up, std::vector<torch::nn::Conv1d>& downsamples,
                    std::vector<torch::nn::ConvTranspose1d>& upsamples) {
    namespace nn = torch::nn;
    const size_t levels = dims.size() - 1;
    const auto add = [&](std::vector<Block>& to, const std::string& name, int64_t in, int64_t out) {
      to.push_back(owner.register_module(name + std::to_string(to.size()), make(in, out)));
    };
    for (size_t level = 0; level < levels; ++level) {
      add(down, "down", dims[level], dims[level + 1]);
      add(down, "down", dims[level + 1], dims[level + 1]);
      if (level + 1 < levels) {
        downsamples.push_back(owner.register_module(
            "downsample" + std::to_string(level),
            nn::Conv1d(
                nn::Conv1dOptions(dims[level + 1], dims[level + 1], 3).stride(2).padding(1))));
      }
    }
    add(mid, "mid", dims[levels], dims[levels]);
    add(mid, "mid", dims[levels], dims[levels]);
    for (size_t level = levels - 1; level >= 1; --level) {
      add(up, "up", 2 * dims[level + 1], dims[level]);
      add(up, "up", dims[level], dims[level]);
      upsamples.push_back(owner.register_module(
          "upsample" + std::to_string(upsamples.size()),
          nn::ConvTranspose1d(
              nn::ConvTranspose1dOptions(dims[level], dims[level], 4).stride(2).padding(1))));
    }
  }

  // h [batch, dims[0], horizon] → [batch, dims[1], horizon]. Resampling outputs are taken back
  // to float32 (BF16 compute, planner/precision.h); the next convolution casts them again, so
  // the values are those of bfloat16 throughout.
  template <typename Block>
  static torch::Tensor Run(torch::Tensor h, const torch::Tensor& emb, std::vector<Block>& down,
                           std::vector<Block>& mid, std::vector<Block>& up,
                           std::vector<torch::nn::Conv1d>& downsamples,
                           std::vector<torch::nn::ConvTranspose1d>& upsamples) {
    std::vector<torch::Tensor> skips;
    for (size_t level = 0; 2 * level < down.size(); ++level) {
      h = down[2 * level](h, emb);
      h = down[2 * level + 1](h, emb);
      skips.push_back(h);
      if (level < downsamples.size()) h = Float32(downsamples[level](h));
    }
    h = mid[1](mid[0](h, emb), emb);
    for (size_t i = 0; i < upsamples.size(); ++i) {
      h = torch::cat({h, skips.back()}, 1);
      skips.pop_back();
      h = up[2 * i](h, emb);
      h = up[2 * i + 1](h, emb);
      h = Float32(upsamples[i](h));
    }
    return h;
  }
};

}  // namespace stitchlab::planner
