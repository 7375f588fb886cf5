#include "report/figures.h"

#include <cairo.h>

#include <cstring>

#include "gtest/gtest.h"

namespace stitchlab::report {
namespace {

constexpr char kEqNet[] = "{architecture: eqnet, eqnet: {channels: 64}}";
constexpr char kUNet[] = "{architecture: unet, unet: {model_dim: 16}}";

// A group of one architecture at one data size whose seeds sampled `novelty` and analysed
// `locality` (one value per seed).
TrialGroup Group(const std::string& model, const std::string& count,
                 const std::vector<double>& novelty, const std::vector<double>& locality) {
  TrialGroup group;
  group.params = {{"train.model", model}, {"collect.count", count}};
  group.label = GroupLabel(group.params);
  for (size_t seed = 0; seed < novelty.size(); ++seed) {
    TrialRun trial;
    trial.params = group.params;
    trial.params["train.train.seed"] = std::to_string(seed);
    trial.stages[v1::JOB_KIND_SAMPLE] =
        StageRun{"sample", "s", v1::JOB_STATE_SUCCEEDED, {{"novelty_rate", novelty[seed]}}, {}};
    trial.stages[v1::JOB_KIND_ANALYZE] = StageRun{
        "analyze", "a", v1::JOB_STATE_SUCCEEDED, {{"locality_integral", locality[seed]}}, {}};
    group.trials.push_back(std::move(trial));
  }
  return group;
}

// Trial order is the sweep file's, here not the order of sizes: each line still runs from the
// smallest dataset to the largest, one point per size, averaged over seeds.
TEST(ReportFiguresTest, DataScalingLinesRunInIncreasingDataSizePerArchitecture) {
  SweepRun run;
  run.groups = {
      Group(kEqNet, "300", {0.5, 0.7}, {0.2, 0.2}), Group(kEqNet, "10", {0.1, 0.3}, {0.5, 0.7}),
      Group(kUNet, "300", {0.0, 0.0}, {0.4, 0.4}), Group(kEqNet, "30", {0.2, 0.2}, {0.3, 0.3}),
      Group(kUNet, "1000", {0.2, 0.4}, {0.3, 0.3}),
      // One size only: no line to draw.
      Group("{architecture: dit, dit: {d_model: 64}}", "100", {0.1}, {0.5})};
  const std::vector<render::Series> novelty =
      SeriesVsData(run, v1::JOB_KIND_SAMPLE, "novelty_rate");
  ASSERT_EQ(novelty.size(), 2u);
  EXPECT_EQ(novelty[0].label, "eqnet");
  EXPECT_EQ(novelty[0].x, (std::vector<double>{10, 30, 300}));
  ASSERT_EQ(novelty[0].y.size(), 3u);
  EXPECT_NEAR(novelty[0].y[0], 0.2, 1e-12);
  EXPECT_NEAR(novelty[0].y[1], 0.2, 1e-12);
  EXPECT_NEAR(novelty[0].y[2], 0.6, 1e-12);
  // Two seeds 0.2 apart: the 95 % Student-t half-width is t(1) · 0.1414 / √2 = 12.706 · 0.1.
  EXPECT_NEAR(novelty[0].y_high[2] - novelty[0].y[2], 1.2706, 1e-3);
  EXPECT_NEAR(novelty[0].y_low[1], 0.2, 1e-12);  // equal seeds: no width
  EXPECT_EQ(novelty[1].label, "unet");
  EXPECT_EQ(novelty[1].x, (std::vector<double>{300, 1000}));
  EXPECT_NEAR(novelty[1].y[1], 0.3, 1e-12);

  const std::vector<render::Series> locality =
      SeriesVsData(run, v1::JOB_KIND_ANALYZE, "locality_integral");
  ASSERT_EQ(locality.size(), 2u);
  EXPECT_NEAR(locality[0].y[0], 0.6, 1e-12);
  EXPECT_NEAR(locality[0].y[2], 0.2, 1e-12);
  // A value no job reported has no line.
  EXPECT_TRUE(SeriesVsData(run, v1::JOB_KIND_SAMPLE, "success_rate").empty());
}

// Reads PNG bytes back through Cairo's stream reader.
struct PngReader {
  const std::string* bytes;
  size_t offset = 0;
  static cairo_status_t Read(void* closure, unsigned char* data, unsigned int length) {
    auto* self = static_cast<PngReader*>(closure);
    if (self->offset + length > self->bytes->size()) return CAIRO_STATUS_READ_ERROR;
    std::memcpy(data, self->bytes->data() + self->offset, length);
    self->offset += length;
    return CAIRO_STATUS_SUCCESS;
  }
};

TEST(ReportFiguresTest, DataScalingFiguresAreDrawnOnlyWhenDataSizeVaries) {
  SweepRun scaling;
  scaling.groups = {Group(kEqNet, "10", {0.1, 0.3}, {0.5, 0.7}),
                    Group(kEqNet, "100", {0.5, 0.7}, {0.2, 0.2})};
  absl::StatusOr<std::vector<Figure>> figures = DataScaling(scaling);
  ASSERT_TRUE(figures.ok()) << figures.status();
  // Sample jobs here report novelty only; the analyze jobs locality.
  ASSERT_EQ(figures->size(), 2u);
  EXPECT_EQ((*figures)[0].name, "novelty-vs-data.png");
  EXPECT_EQ((*figures)[1].name, "locality-vs-data.png");
  for (const Figure& figure : *figures) {
    PngReader reader{&figure.png};
    cairo_surface_t* png = cairo_image_surface_create_from_png_stream(PngReader::Read, &reader);
    EXPECT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS) << figure.name;
    EXPECT_EQ(cairo_image_surface_get_width(png), 900) << figure.name;
    cairo_surface_destroy(png);
  }

  SweepRun fixed;
  fixed.groups = {Group(kEqNet, "50", {0.1, 0.3}, {0.5, 0.7}),
                  Group(kUNet, "50", {0.0, 0.0}, {0.4, 0.4})};
  figures = DataScaling(fixed);
  ASSERT_TRUE(figures.ok()) << figures.status();
  EXPECT_TRUE(figures->empty());
}

// The early-stopping figures: one line per architecture against the sampled snapshot's step;
// the final-weights trials (checkpoint_step 0) are not points of it.
TEST(ReportFiguresTest, TrainingCurvesRunAlongTheSnapshotStepsOfEachArchitecture) {
  auto at_step = [](const std::string& model, const std::string& step, double novelty) {
    TrialGroup group = Group(model, "50", {novelty, novelty}, {0.5, 0.5});
    group.params["sample.checkpoint_step"] = step;
    group.label = GroupLabel(group.params);
    return group;
  };
  SweepRun run;
  run.groups = {at_step(kEqNet, "4000", 0.5), at_step(kEqNet, "1000", 0.7),
                at_step(kUNet, "1000", 0.3), at_step(kUNet, "4000", 0.0),
                at_step(kEqNet, "0", 0.1)};
  const std::vector<render::Series> novelty =
      SeriesVsParameter(run, "sample.checkpoint_step", v1::JOB_KIND_SAMPLE, "novelty_rate");
  ASSERT_EQ(novelty.size(), 2u);
  EXPECT_EQ(novelty[0].label, "count=50, eqnet");
  EXPECT_EQ(novelty[0].x, (std::vector<double>{1000, 4000}));
  EXPECT_NEAR(novelty[0].y[0], 0.7, 1e-12);
  EXPECT_NEAR(novelty[1].y[1], 0.0, 1e-12);

  // Two widths of one architecture are two lines, each told by its width, not one line that
  // zigzags between them.
  SweepRun widths;
  widths.groups = {at_step(kEqNet, "1000", 0.1), at_step(kEqNet, "2000", 0.2),
                   at_step("{architecture: eqnet, eqnet: {channels: 128}}", "1000", 0.5),
                   at_step("{architecture: eqnet, eqnet: {channels: 128}}", "2000", 0.6)};
  const std::vector<render::Series> by_width =
      SeriesVsParameter(widths, "sample.checkpoint_step", v1::JOB_KIND_SAMPLE, "novelty_rate");
  ASSERT_EQ(by_width.size(), 2u);
  EXPECT_EQ(by_width[0].label, "count=50, eqnet, channels=128");
  EXPECT_EQ(by_width[0].x, (std::vector<double>{1000, 2000}));
  EXPECT_NEAR(by_width[0].y[1], 0.6, 1e-12);
  EXPECT_EQ(by_width[1].label, "count=50, eqnet, channels=64");
  EXPECT_NEAR(by_width[1].y[0], 0.1, 1e-12);

  absl::StatusOr<std::vector<Figure>> figures = TrainingCurves(run);
  ASSERT_TRUE(figures.ok()) << figures.status();
  ASSERT_EQ(figures->size(), 1u);  // the groups report novelty only
  EXPECT_EQ((*figures)[0].name, "novelty-vs-steps.png");
  EXPECT_EQ((*figures)[0].png.substr(1, 3), "PNG");
  EXPECT_TRUE(TrainingCurves(SweepRun{})->empty());
}

// Outcome bars: a whisker is the 95 % Student-t interval over a group's seeds; a group of one
// seed has no interval to draw, and the figure says "1 seed" rather than "CI over seeds".
TEST(ReportFiguresTest, OneSeedOutcomeBarsHaveNoWhiskerAndSaySo) {
  SweepRun one;
  one.name = "demo";
  one.groups = {Group(kEqNet, "50", {0.4}, {6.8}), Group(kUNet, "50", {0.1}, {12.1})};
  render::BarChart chart = OutcomeBarChart(one);
  EXPECT_EQ(chart.title, "demo: outcomes of executed plans (1 seed)");
  EXPECT_EQ(chart.series, (std::vector<std::string>{"count=50, eqnet", "count=50, unet"}));
  ASSERT_EQ(chart.groups.size(), 4u);
  for (const render::BarGroup& bars : chart.groups) {
    EXPECT_TRUE(bars.low.empty()) << bars.label;
    EXPECT_TRUE(bars.high.empty()) << bars.label;
  }
  EXPECT_EQ(chart.groups[1].label, "novelty");
  EXPECT_EQ(chart.groups[1].values, (std::vector<double>{0.4, 0.1}));

  SweepRun three;
  three.name = "study";
  three.groups = {Group(kEqNet, "50", {0.4, 0.5, 0.6}, {7, 7, 7}),
                  Group(kUNet, "50", {0.1, 0.1, 0.1}, {12, 12, 12})};
  chart = OutcomeBarChart(three);
  EXPECT_EQ(chart.title, "study: outcomes of executed plans (mean, 95 % CI over 3 seeds)");
  // Seeds 0.4, 0.5, 0.6: half-width t(2) · 0.1 / √3 = 4.3027 · 0.05774.
  EXPECT_NEAR(chart.groups[1].high[0] - chart.groups[1].values[0], 0.24841, 1e-4);
  EXPECT_NEAR(chart.groups[1].low[0], 0.5 - 0.24841, 1e-4);

  SweepRun mixed;
  mixed.name = "mixed";
  mixed.groups = {Group(kEqNet, "50", {0.4, 0.6}, {7, 7}), Group(kUNet, "50", {0.3}, {12})};
  chart = OutcomeBarChart(mixed);
  EXPECT_EQ(chart.series, (std::vector<std::string>{"count=50, eqnet", "count=50, unet (1 seed)"}));
  EXPECT_LT(chart.groups[1].low[0], chart.groups[1].high[0]);
  EXPECT_EQ(chart.groups[1].low[1], 0.3);  // an empty interval: no whisker
  EXPECT_EQ(chart.groups[1].high[1], 0.3);
}

TEST(ReportFiguresTest, ReceptiveFieldCaptionNamesTheGradientTheAnalyzeJobTook) {
  TrialGroup group = Group(kEqNet, "50", {0.4}, {6.8});
  StageRun& analyze = group.trials[0].stages[v1::JOB_KIND_ANALYZE];
  analyze.job_id = "0123456789abcdef";
  EXPECT_EQ(ReceptiveFieldCaption(group),
            "Brightness: |∂x̂0[centre]/∂x_t[j]|, the denoiser's clean estimate at the plan's "
            "centre against the noisy plan (analyze job `01234567`, gradient_of: "
            "clean_estimate).");
  analyze.spec.mutable_analyze()->mutable_analysis()->set_gradient_of(
      v1::GRADIENT_TARGET_SAMPLER_STEP);
  EXPECT_EQ(ReceptiveFieldCaption(group),
            "Brightness: |∂x_next[centre]/∂x_t[j]|, the sampler step's output at the plan's "
            "centre against the noisy plan (analyze job `01234567`, gradient_of: "
            "sampler_step).");
  analyze.state = v1::JOB_STATE_FAILED;
  EXPECT_EQ(ReceptiveFieldCaption(group), "");
}

}  // namespace
}  // namespace stitchlab::report
