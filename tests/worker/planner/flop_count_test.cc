// The FLOP counter against a hand count of a small Eq-Net's convolution multiply-adds.
#include "worker/planner/analysis/flop_count.h"

#include "gtest/gtest.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {
namespace {

double ConvFlops(const std::vector<CountedOp>& ops, CountedOp::Kind kind) {
  double total = 0;
  for (const CountedOp& op : ops) total += op.kind == kind ? op.flops : 0;
  return total;
}

TEST(FlopCountTest, MatchesAHandCountOfASmallEqNet) {
  torch::set_num_threads(1);
  torch::manual_seed(0);
  // Channels 8, one hidden block, every kernel 3, state_dim 2, horizon 16, batch 4.
  ModelOptions options;
  options.eqnet.channels = 8;
  options.eqnet.depth = 1;
  options.eqnet.kernel_expansion_rate = 100;
  options.time_embedding_dim = 8;
  options.kernels = Kernels::kReference;  // the counter sees LibTorch's ops
  auto model = MakeDenoiser(options, 2, 16);
  ASSERT_TRUE(model.ok()) << model.status();
  // Multiply-adds per time step (a block's second convolution keeps its first's output width):
  // first block 2·8·3 + 8·8·3, hidden 2·(8·8·3), final 8·2·3 + 2·2·3 = 240 + 384 + 60 = 684;
  // × 4 sequences × 16 steps × 2 FLOPs.
  const double forward = 2.0 * 684 * 4 * 16;
  const torch::Tensor x = torch::randn({4, 16, 2});
  const torch::Tensor t = torch::full({4}, 10.0);
  const std::vector<CountedOp> inference = CountOps([&] {
    torch::NoGradGuard no_grad;
    (*model)->forward(x, t);
  });
  EXPECT_EQ(ConvFlops(inference, CountedOp::Kind::kConv), forward);
  EXPECT_EQ(ConvFlops(inference, CountedOp::Kind::kConvBackward), 0);
  // Six convolutions, each at length 16 on an input already padded to 18.
  int convs = 0;
  for (const CountedOp& op : inference) {
    if (op.kind != CountedOp::Kind::kConv) continue;
    ++convs;
    EXPECT_EQ(op.in_length, 18);
    EXPECT_EQ(op.out_length, 16);
  }
  EXPECT_EQ(convs, 6);
  // The time MLP (8 → 32 → 8) and the embedding projections (8 → 8, 8 → 8, 8 → 2) are matrix
  // products.
  const double linear = 2.0 * 4 * (8 * 32 + 32 * 8 + 8 * 8 + 8 * 8 + 8 * 2);
  EXPECT_EQ(ConvFlops(inference, CountedOp::Kind::kMatmul), linear);

  // Training: every weight gradient, and every input gradient but the first convolution's
  // (the data needs none): backward = 2 × forward − the first convolution's 2·48·64.
  const std::vector<CountedOp> train = CountOps([&] {
    torch::Tensor out = (*model)->forward(x, t);
    out.square().sum().backward();
  });
  EXPECT_EQ(ConvFlops(train, CountedOp::Kind::kConv), forward);
  EXPECT_EQ(ConvFlops(train, CountedOp::Kind::kConvBackward), 2 * forward - 2.0 * 48 * 64);
  EXPECT_GT(TotalFlops(train), 3 * forward - 2.0 * 48 * 64);
}

}  // namespace
}  // namespace stitchlab::planner
