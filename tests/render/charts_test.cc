#include "render/charts.h"

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "testing/temp_dir.h"

namespace stitchlab::render {
namespace {

using ::testing::HasSubstr;

struct Decoded {
  int width = 0, height = 0;
  int near_first = 0, near_second = 0;  // pixels within 8/255 per channel of series 0 and 1
};

bool Near(uint32_t pixel, Colour c) {
  const double tolerance = 8.0 / 255;
  return std::abs(((pixel >> 16) & 0xff) / 255.0 - c.r) <= tolerance &&
         std::abs(((pixel >> 8) & 0xff) / 255.0 - c.g) <= tolerance &&
         std::abs((pixel & 0xff) / 255.0 - c.b) <= tolerance;
}

Decoded Decode(const std::string& path) {
  Decoded d;
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  EXPECT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  if (cairo_surface_status(image) == CAIRO_STATUS_SUCCESS) {
    d.width = cairo_image_surface_get_width(image);
    d.height = cairo_image_surface_get_height(image);
    const unsigned char* data = cairo_image_surface_get_data(image);
    const int stride = cairo_image_surface_get_stride(image);
    for (int y = 0; y < d.height; ++y) {
      const auto* row = reinterpret_cast<const uint32_t*>(data + y * stride);
      for (int x = 0; x < d.width; ++x) {
        d.near_first += Near(row[x], SeriesColour(0));
        d.near_second += Near(row[x], SeriesColour(1));
      }
    }
  }
  cairo_surface_destroy(image);
  return d;
}

std::string Head(const std::string& path, size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string head(bytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(bytes));
  head.resize(static_cast<size_t>(in.gcount()));
  return head;
}

const std::string kPngSignature("\x89PNG\r\n\x1a\n", 8);

LineChart TwoLines() {
  LineChart chart;
  chart.title = "memorization";
  chart.x_label = "samples drawn";
  chart.y_label = "unique outcomes";
  chart.log_x = true;
  chart.width = 800;
  chart.height = 500;
  chart.series.push_back(
      {"mlp", {1, 10, 100, 1000}, {1, 4, 9, 12}, {0.5, 3, 7, 10}, {1.5, 5, 11, 14}});
  chart.series.push_back({"transformer", {2, 20, 200, 2000}, {2, 6, 8, 9}, {}, {}});
  return chart;
}

BarChart ThreeByFour() {
  BarChart chart;
  chart.title = "outcomes";
  chart.y_label = "fraction of rollouts";
  chart.series = {"mlp", "transformer", "unet"};
  for (const char* metric : {"completion", "novel", "collision", "timeout"}) {
    chart.groups.push_back({metric, {0.6, 0.4, 0.3}, {0.5, 0.3, 0.2}, {0.7, 0.5, 0.4}});
  }
  return chart;
}

TEST(ChartsTest, LineChartIsAPngShowingBothSeries) {
  testing::TempDir dir;
  const std::string path = dir.File("lines.png");
  ASSERT_TRUE(WriteLineChartPng(TwoLines(), path).ok());
  EXPECT_EQ(Head(path, 8), kPngSignature);
  const Decoded d = Decode(path);
  EXPECT_EQ(d.width, 800);
  EXPECT_EQ(d.height, 500);
  EXPECT_GT(d.near_first, 100);
  EXPECT_GT(d.near_second, 100);
}

TEST(ChartsTest, BarChartIsAPngShowingTheSeries) {
  testing::TempDir dir;
  const std::string path = dir.File("bars.png");
  ASSERT_TRUE(WriteBarChartPng(ThreeByFour(), path).ok());
  EXPECT_EQ(Head(path, 8), kPngSignature);
  const Decoded d = Decode(path);
  EXPECT_EQ(d.width, 900);
  EXPECT_EQ(d.height, 560);
  EXPECT_GT(d.near_first, 100);
  EXPECT_GT(d.near_second, 100);
}

TEST(ChartsTest, BarChartWithFixedRangeAndNegativeValues) {
  testing::TempDir dir;
  BarChart chart = ThreeByFour();
  chart.groups[0].values = {-0.2, 1.3, 0.1};  // outside [0, 1]: clipped
  chart.y_min = 0;
  chart.y_max = 1;
  EXPECT_TRUE(WriteBarChartPng(chart, dir.File("fixed.png")).ok());
  chart.y_max = 0;
  for (BarGroup& group : chart.groups) group.low = group.high = {};
  EXPECT_TRUE(WriteBarChartPng(chart, dir.File("auto.png")).ok());
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// low == high is an empty interval: that bar is drawn exactly as without intervals.
TEST(ChartsTest, AnEmptyIntervalDrawsNoWhisker) {
  testing::TempDir dir;
  BarChart bare = ThreeByFour();
  for (BarGroup& group : bare.groups) group.low = group.high = {};
  BarChart empty = ThreeByFour();
  for (BarGroup& group : empty.groups) group.low = group.high = group.values;
  BarChart whiskers = ThreeByFour();
  ASSERT_TRUE(WriteBarChartPng(bare, dir.File("bare.png")).ok());
  ASSERT_TRUE(WriteBarChartPng(empty, dir.File("empty.png")).ok());
  ASSERT_TRUE(WriteBarChartPng(whiskers, dir.File("whiskers.png")).ok());
  EXPECT_EQ(Bytes(dir.File("bare.png")), Bytes(dir.File("empty.png")));
  EXPECT_NE(Bytes(dir.File("bare.png")), Bytes(dir.File("whiskers.png")));
}

TEST(ChartsTest, LineChartErrorsNameTheField) {
  LineChart chart = TwoLines();
  chart.series[1].y.pop_back();
  absl::Status status = WriteLineChartPng(chart, "/dev/null");
  EXPECT_TRUE(absl::IsInvalidArgument(status));
  EXPECT_THAT(status.message(), HasSubstr("series[1].y: length 3 != x length 4"));

  chart = TwoLines();
  chart.series[0].x[0] = 0;
  status = WriteLineChartPng(chart, "/dev/null");
  EXPECT_TRUE(absl::IsInvalidArgument(status));
  EXPECT_THAT(status.message(), HasSubstr("series[0].x[0]: 0 is not positive"));

  chart = TwoLines();
  chart.series[0].y_high.pop_back();
  EXPECT_THAT(WriteLineChartPng(chart, "/dev/null").message(),
              HasSubstr("series[0].y_high: length 3 != y length 4"));

  chart = TwoLines();
  chart.series[1].y[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(WriteLineChartPng(chart, "/dev/null").message(), HasSubstr("series[1].y[2]"));

  chart.series.clear();
  EXPECT_THAT(WriteLineChartPng(chart, "/dev/null").message(), HasSubstr("series: empty"));
}

TEST(ChartsTest, BarChartErrorsNameTheField) {
  BarChart chart = ThreeByFour();
  chart.groups[2].values.pop_back();
  absl::Status status = WriteBarChartPng(chart, "/dev/null");
  EXPECT_TRUE(absl::IsInvalidArgument(status));
  EXPECT_THAT(status.message(), HasSubstr("groups[2].values: length 2 != series length 3"));

  chart = ThreeByFour();
  chart.groups[0].high.clear();
  EXPECT_THAT(WriteBarChartPng(chart, "/dev/null").message(),
              HasSubstr("groups[0].high: length 0 != values length 3"));

  chart = ThreeByFour();
  chart.groups[3].low[1] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(WriteBarChartPng(chart, "/dev/null").message(), HasSubstr("groups[3].low[1]"));

  chart = ThreeByFour();
  chart.width = 0;
  EXPECT_THAT(WriteBarChartPng(chart, "/dev/null").message(), HasSubstr("width"));
}

TEST(ChartsTest, WriteFailureIsUnavailableWithCairoStatus) {
  const absl::Status status = WriteBarChartPng(ThreeByFour(), "/nonexistent-dir/bars.png");
  EXPECT_TRUE(absl::IsUnavailable(status));
  EXPECT_THAT(status.message(), HasSubstr("/nonexistent-dir/bars.png"));
  EXPECT_THAT(status.message(), HasSubstr(cairo_status_to_string(CAIRO_STATUS_WRITE_ERROR)));
}

TEST(ChartsTest, PaletteCycles) {
  const Colour first = SeriesColour(0), again = SeriesColour(10), second = SeriesColour(1);
  EXPECT_EQ(first.r, again.r);
  EXPECT_EQ(first.g, again.g);
  EXPECT_EQ(first.b, again.b);
  EXPECT_NE(first.r, second.r);
  const Colour negative = SeriesColour(-1), last = SeriesColour(9);
  EXPECT_EQ(negative.r, last.r);
}

// A legend too wide for the plot, or one that would cover bars, goes under the plot on a
// taller canvas; one that fits keeps the chart's size.
TEST(ChartsTest, ABarChartsLegendThatWouldCoverBarsGoesBelowThePlot) {
  testing::TempDir dir;
  BarChart chart = ThreeByFour();
  chart.series = {std::string(140, 'm'), "transformer", "unet"};
  ASSERT_TRUE(WriteBarChartPng(chart, dir.File("wide.png")).ok());
  const Decoded wide = Decode(dir.File("wide.png"));
  EXPECT_GT(wide.height, 560 + 3 * 18);  // the legend's three rows below
  EXPECT_GE(wide.width, 900);
  EXPECT_GT(wide.near_first, 100);

  chart = ThreeByFour();
  for (BarGroup& group : chart.groups) group.values = group.high = group.low = {1, 1, 1};
  chart.y_max = 1;  // full-height bars everywhere: no corner is free
  ASSERT_TRUE(WriteBarChartPng(chart, dir.File("full.png")).ok());
  EXPECT_GT(Decode(dir.File("full.png")).height, 560);

  ASSERT_TRUE(WriteBarChartPng(ThreeByFour(), dir.File("fits.png")).ok());
  EXPECT_EQ(Decode(dir.File("fits.png")).height, 560);
}

}  // namespace
}  // namespace stitchlab::render
