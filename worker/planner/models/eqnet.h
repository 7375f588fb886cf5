#pragma once

#include <cstdint>
#include <vector>

#include "worker/planner/models/denoiser.h"
#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// Which fixed tensor P [channels, horizon] Eq-Net adds after its first block (docs/spec.md §3).
enum class PositionalEncoding {
  kNone,      // the paper's Eq-Net: shift-equivariant.
  kReleased,  // as released: P[0,·] = 0; P[c,h] = sin|cos(c / 1000^(2h/H)) (roles swapped).
  kStandard,  // Vaswani: P[c,h] = sin|cos(h / 10000^(2⌊c/2⌋/C)), sin on even c, cos on odd c.
};

// The released positional encoding, [channels, horizon]: row 0 is zero; for c ≥ 1 entry (c, h)
// is sin(c / 1000^(2h/H)) for even h and cos(c / 1000^(2h/H)) for odd h.
torch::Tensor ReleasedPositionalEncoding(int64_t channels, int64_t horizon);
// The standard sinusoidal encoding over time positions, [channels, horizon]: channel pair
// (2i, 2i + 1) holds sin, cos of h / 10000^(2i/C).
torch::Tensor StandardPositionalEncoding(int64_t channels, int64_t horizon);

struct EqNetOptions {
  int64_t channels = 256;              // C, constant through the network.
  int64_t depth = 15;                  // hidden blocks L.
  int64_t kernel_expansion_rate = 10;  // KER: the kernel grows by 2 every KER hidden blocks.
  int64_t base_kernel = 3;             // odd; the first block's kernel.
  Padding padding = Padding::kReplicate;
  PositionalEncoding positional_encoding = PositionalEncoding::kNone;
  // K > 0: the first block also sees sin(πkx), cos(πkx), k = 1..K, of each state coordinate
  // (StateFourierFeatures); 0 is the paper's network.
  int64_t fourier_features = 0;
  int64_t time_embedding_dim = 64;      // E, even.
  bool integer_time_embedding = false;  // the reference's defect (docs/spec.md §4).
};

// Kernel sizes of Eq-Net's blocks in order: first, L hidden (base + 2·⌊i/KER⌋, i = 1..L), final
// (the last hidden kernel). Preconditions as checked by MakeDenoiser.
std::vector<int64_t> EqNetKernels(const EqNetOptions& options);

// One Eq-Net block on [batch, in, horizon] with an embedding [batch, E] (the released
// ResidualBlock): conv(k) → channel LayerNorm → Mish → + Linear(Mish(emb)) over time → conv(k)
// → channel LayerNorm → Mish → + input when in == out. A `final_block` has neither norm nor
// activation and ends in a learnable scalar scale and bias (both drawn from N(0, 1), as
// released). Output [batch, out, horizon].
class EqNetBlockImpl : public torch::nn::Module {
 public:
  EqNetBlockImpl(int64_t in, int64_t out, int64_t kernel, int64_t emb_dim, Padding padding,
                 bool final_block);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& emb);

 private:
  bool skip_, final_block_;
  torch::nn::Conv1d conv1_{nullptr}, conv2_{nullptr};
  ChannelLayerNorm norm1_{nullptr}, norm2_{nullptr};
  torch::nn::Linear emb_linear_{nullptr};
  torch::Tensor scale_, bias_;  // final block only.
};
TORCH_MODULE(EqNetBlock);

// Eq-Net (the paper's network, released as EqNet1d): a first block state_dim → C, L hidden
// blocks C → C with growing kernels, a final block C → state_dim, and no pooling or stride, so
// with PositionalEncoding::kNone it commutes with time shifts (exactly under circular padding,
// away from the ends under replicate or zero padding). Time embedding: TimeMlp(E).
// Shapes: x [batch, horizon, state_dim], t [batch] → [batch, horizon, state_dim]; any horizon.
// forward keeps no state between calls; one thread at a time, as any torch module.
class EqNetImpl : public DenoiserImpl {
 public:
  EqNetImpl(const EqNetOptions& options, int64_t state_dim);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;
  // 1 + Σ 2(k − 1) over all blocks: 97 for 256/15/10, 349 for 128/25/5.
  int64_t receptive_field() const override { return receptive_field_; }
  const EqNetOptions& options() const { return options_; }

 protected:  // read by FastEqNetImpl (fast/fast_eqnet.h), which computes the same network.
  EqNetOptions options_;
  int64_t receptive_field_;
  TimeMlp time_mlp_{nullptr};
  std::vector<EqNetBlock> blocks_;
};
TORCH_MODULE(EqNet);

}  // namespace stitchlab::planner
