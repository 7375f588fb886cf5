#include <cairo.h>

#include "gtest/gtest.h"
#include "testing/temp_dir.h"
#include "worker/planner/analysis/heatmap_png.h"
#include "worker/planner/analysis/receptive_field.h"
#include "worker/planner/models/model_factory.h"

namespace stitchlab::planner {
namespace {

std::shared_ptr<DenoiserImpl> Model(Architecture architecture, Padding padding, int64_t horizon) {
  ModelOptions options;
  options.architecture = architecture;
  options.eqnet.channels = 16;
  options.eqnet.depth = 3;
  options.eqnet.kernel_expansion_rate = 2;
  options.eqnet.padding = padding;
  options.unet.model_dim = 8;
  options.unet.dim_mults = {1, 2};
  auto model = MakeDenoiser(options, /*state_dim=*/2, horizon);
  EXPECT_TRUE(model.ok()) << model.status();
  return *model;
}

Sampler FewStepSampler() {
  SamplerOptions options;
  options.steps = 4;
  options.temperature = 1;
  return *Sampler::Create(*Diffusion::Create({}), options);
}

TEST(CentredMassWindowTest, GrowsSymmetricallyUntilItHoldsTheMass) {
  // Mass 1 at the centre and 1 at distance 2 on one side: half the mass needs only the centre.
  EXPECT_EQ(CentredMassWindow(torch::tensor({0., 0., 1., 0., 1.}), 2, 0.5), 1);
  EXPECT_EQ(CentredMassWindow(torch::tensor({0., 0., 1., 0., 1.}), 2, 0.75), 5);
  EXPECT_EQ(CentredMassWindow(torch::tensor({1., 1., 1., 1., 1., 1., 1.}), 3, 0.5), 5);
  EXPECT_EQ(CentredMassWindow(torch::zeros({5}), 2, 0.5), 1);
}

TEST(ReceptiveFieldTest, EqNetGradientVanishesBeyondItsFieldAndUNetsDoesNot) {
  torch::manual_seed(0);
  torch::set_num_threads(1);
  const int64_t horizon = 64;
  auto eqnet = Model(Architecture::kEqNet, Padding::kReplicate, horizon);
  const int64_t radius = (eqnet->receptive_field() - 1) / 2;
  ASSERT_LT(2 * radius + 1, horizon);
  ReceptiveFieldOptions options;
  options.samples = 4;
  options.horizon = horizon;
  auto map = MeasureReceptiveField(*eqnet, FewStepSampler(), options);
  ASSERT_TRUE(map.ok()) << map.status();
  ASSERT_EQ(map->gradient.sizes(), (std::vector<int64_t>{4, horizon}));
  ASSERT_EQ(map->window.size(), 4u);
  for (int64_t s = 0; s < 4; ++s) {
    for (int64_t j = 0; j < horizon; ++j) {
      const double g = map->gradient[s][j].item<double>();
      if (std::abs(j - map->centre) > radius) {
        EXPECT_EQ(g, 0.0) << "step " << s << " pos " << j;
      }
    }
    EXPECT_GT(map->gradient[s][map->centre].item<double>(), 0);
    EXPECT_LE(map->window[s], 2 * radius + 1);
  }
  EXPECT_GT(map->locality_integral, 0);
  EXPECT_NEAR(map->locality_fraction, map->locality_integral / 4, 1e-12);

  auto unet = Model(Architecture::kUNet, Padding::kZeros, horizon);
  auto unet_map = MeasureReceptiveField(*unet, FewStepSampler(), options);
  ASSERT_TRUE(unet_map.ok()) << unet_map.status();
  const double far =
      unet_map->gradient.narrow(1, 0, map->centre - radius).abs().sum().item<double>();
  EXPECT_GT(far, 0);  // the U-Net sees beyond the Eq-Net's field.
}

TEST(ReceptiveFieldTest, TheStepJacobianIsDominatedByTheIdentityTheCleanEstimateIsNot) {
  torch::manual_seed(2);
  torch::set_num_threads(1);
  const int64_t horizon = 64;
  auto eqnet = Model(Architecture::kEqNet, Padding::kReplicate, horizon);
  SamplerOptions sampler_options;
  sampler_options.steps = 20;
  DiffusionOptions clean;
  clean.prediction = Prediction::kClean;  // x̂_0 is the network itself, untrained here
  const Sampler sampler = *Sampler::Create(*Diffusion::Create(clean), sampler_options);
  ReceptiveFieldOptions options;
  options.samples = 2;
  options.horizon = horizon;
  options.of = GradientOf::kStep;
  auto step = MeasureReceptiveField(*eqnet, sampler, options);
  options.of = GradientOf::kCleanEstimate;
  auto output = MeasureReceptiveField(*eqnet, sampler, options);
  ASSERT_TRUE(step.ok() && output.ok());
  int step_ones = 0, output_ones = 0;
  for (int64_t w : step->window) step_ones += w == 1;
  for (int64_t w : output->window) output_ones += w == 1;
  EXPECT_GE(step_ones, 15);   // of 20 steps
  EXPECT_LE(output_ones, 2);  // x̂_0 spreads over the network's field
  EXPECT_GT(output->locality_fraction, step->locality_fraction);
}

// A chunk network whose every output state is the mean of its neighbours' overlap states, so that
// the stitched plan's centre depends on x_t only through the neighbour conditioning: 3 chunks of
// 8 states overlapping by 2 make a plan of 20; its centre (10) is the middle chunk's state 4,
// whose neighbours are chunk 0's last two states (plan 6, 7) and chunk 2's first two (plan 12,
// 13). Each of those four states carries 1/4 of the centre's sum over 2 dimensions per
// dimension: Σ_d |∂y/∂x| = 0.5; every other position 0.
TEST(ReceptiveFieldTest, AStitchedPlansFieldRunsThroughTheNeighbourConditioning) {
  struct NeighbourMean : DenoiserImpl {
    torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override {
      return ConditionedForward(x, t, torch::cat({x.slice(1, 0, 2), x.slice(1, 6)}, 1));
    }
    torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor&,
                                     const torch::Tensor& neighbours) override {
      return 0 * x + neighbours.mean(1, /*keepdim=*/true);
    }
    int64_t neighbour_overlap() const override { return 2; }
  };
  NeighbourMean model;
  SamplerOptions sampler_options;
  sampler_options.steps = 3;
  const Sampler sampler =
      *Sampler::Create(*Diffusion::Create({.prediction = Prediction::kClean}), sampler_options);
  ReceptiveFieldOptions options;
  options.samples = 4;
  options.horizon = 8;
  options.chunks = 3;
  absl::StatusOr<ReceptiveFieldMap> map = MeasureReceptiveField(model, sampler, options);
  ASSERT_TRUE(map.ok()) << map.status();
  ASSERT_EQ(map->gradient.sizes(), (std::vector<int64_t>{3, 20}));
  EXPECT_EQ(map->centre, 10);
  for (int64_t step = 0; step < 3; ++step) {
    for (int64_t j = 0; j < 20; ++j) {
      const bool neighbour = j == 6 || j == 7 || j == 12 || j == 13;
      EXPECT_NEAR(map->gradient[step][j].item<double>(), neighbour ? 0.5 : 0.0, 1e-6)
          << "step " << step << ", position " << j;
    }
    EXPECT_EQ(map->window[step], 7);  // 10 ± 3 holds half: plan 7 and 13
  }
  // Standing alone (no chunks), the chunk's own ends stand in for its neighbours.
  options.chunks = 0;
  map = MeasureReceptiveField(model, sampler, options);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(map->gradient.size(1), 8);
  options.chunks = 3;
  const std::shared_ptr<DenoiserImpl> whole = Model(Architecture::kEqNet, Padding::kReplicate, 8);
  absl::StatusOr<ReceptiveFieldMap> refused = MeasureReceptiveField(*whole, sampler, options);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("neighbour_overlap"), std::string::npos);
}

TEST(ShiftProbeTest, EqNetWithCircularPaddingIsEquivariantUNetIsNot) {
  torch::manual_seed(1);
  torch::set_num_threads(1);
  ShiftProbeOptions options;  // the appendix's probe: σ² 10, 50 states, shift 40, horizon 128.
  auto eqnet = Model(Architecture::kEqNet, Padding::kCircular, options.horizon);
  auto error = ShiftEquivarianceError(*eqnet, options);
  ASSERT_TRUE(error.ok()) << error.status();
  EXPECT_LT(*error, 1e-5);
  auto unet = Model(Architecture::kUNet, Padding::kZeros, options.horizon);
  auto unet_error = ShiftEquivarianceError(*unet, options);
  ASSERT_TRUE(unet_error.ok());
  EXPECT_GT(*unet_error, 1e-2);
  options.horizon = 64;
  EXPECT_FALSE(ShiftEquivarianceError(*eqnet, options).ok());
}

// A network read behind an encoder (Diffusion Policy) is measured with the condition it is
// given, never through forward's empty condition.
TEST(ShiftProbeTest, AConditionedNetworkIsMeasuredWithItsCondition) {
  struct HistoryReader : DenoiserImpl {
    torch::Tensor forward(const torch::Tensor& x, const torch::Tensor&) override {
      ADD_FAILURE() << "measured without its condition";
      return x;
    }
    torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor&,
                                     const torch::Tensor& condition) override {
      seen.push_back(condition.detach().clone());
      return 0.5 * x + condition.mean(1, /*keepdim=*/true);
    }
    int64_t condition_states() const override { return 2; }
    std::vector<torch::Tensor> seen;
  };
  HistoryReader model;
  const torch::Tensor condition = torch::tensor({0.25f, -0.5f, 0.25f, -0.5f}).view({1, 2, 2});
  ReceptiveFieldOptions field;
  field.samples = 3;
  field.horizon = 8;
  field.condition = condition;
  absl::StatusOr<ReceptiveFieldMap> map = MeasureReceptiveField(model, FewStepSampler(), field);
  ASSERT_TRUE(map.ok()) << map.status();
  ASSERT_FALSE(model.seen.empty());
  for (const torch::Tensor& c : model.seen) {
    EXPECT_TRUE(torch::equal(c, condition.expand({3, 2, 2}))) << c;
  }
  model.seen.clear();
  ShiftProbeOptions probe;
  probe.condition = condition;
  ASSERT_TRUE(ShiftEquivarianceError(model, probe).ok());
  ASSERT_EQ(model.seen.size(), 1u);
  EXPECT_TRUE(torch::equal(model.seen[0], condition.expand({2, 2, 2})));
}

TEST(HeatmapPngTest, WritesAnImageOfTheExpectedSize) {
  testing::TempDir dir;
  Heatmap h;
  h.title = "receptive field";
  h.x_label = "denoising step";
  h.y_label = "position";
  h.columns = 4;
  h.rows = 8;
  h.values.assign(32, 0.f);
  for (int c = 0; c < 4; ++c) h.values[c * 8 + 4] = 1.f;
  h.window = {1, 3, 3, 5};
  const std::string path = dir.File("rf.png");
  ASSERT_TRUE(WriteHeatmapPng(h, render::PngTarget::File(path)).ok());
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image), 70 + 640 + 90);
  EXPECT_EQ(cairo_image_surface_get_height(image), 50 + 420 + 60);
  // The y label stands rotated in the left margin, beside the plot (x < 30, within its height).
  cairo_surface_flush(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  int dark = 0;
  for (int y = 50; y < 50 + 420; ++y) {
    for (int x = 0; x < 30; ++x) {
      const uint32_t pixel = *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
      dark += ((pixel >> 16 & 0xff) + (pixel >> 8 & 0xff) + (pixel & 0xff)) < 300;
    }
  }
  EXPECT_GT(dark, 20);
  cairo_surface_destroy(image);
  h.values.pop_back();
  EXPECT_FALSE(WriteHeatmapPng(h, render::PngTarget::File(path)).ok());
}

}  // namespace
}  // namespace stitchlab::planner
