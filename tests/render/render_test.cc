#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "render/axes.h"
#include "render/canvas.h"
#include "render/png.h"

namespace stitchlab::render {
namespace {

using ::testing::DoubleNear;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pointwise;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream data;
  data << in.rdbuf();
  return data.str();
}

void DrawSomething(Canvas& canvas) {
  canvas.Line({0.8, 0.1, 0.1}, 3, {10, 10}, {190, 90});
  canvas.Font(14, true);
  canvas.Rgb({0, 0, 0});
  canvas.Text("stitchlab", 100, 50, 0.5, 0.5);
}

TEST(PngTargetTest, BytesInMemoryEqualTheFileCairoWrites) {
  const std::string path = std::filesystem::temp_directory_path() / "stitchlab-render-test.png";
  Canvas to_file(200, 100), to_bytes(200, 100);
  DrawSomething(to_file);
  DrawSomething(to_bytes);
  ASSERT_TRUE(to_file.Write(PngTarget::File(path)).ok());
  std::string bytes = "stale content";
  ASSERT_TRUE(to_bytes.Write(PngTarget::Bytes(&bytes)).ok());
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes, ReadFile(path));
  std::filesystem::remove(path);
}

TEST(PngTargetTest, AnUnwritableFileIsUnavailableNamingIt) {
  Canvas canvas(50, 50);
  const absl::Status status = canvas.Write(PngTarget::File("/nonexistent-dir/x.png"));
  EXPECT_TRUE(absl::IsUnavailable(status)) << status;
  EXPECT_THAT(status.message(), HasSubstr("/nonexistent-dir/x.png"));
}

TEST(CanvasTest, StartsWhiteAndDrawsInTheColourAsked) {
  Canvas canvas(20, 20);
  canvas.Line({1, 0, 0}, 4, {0, 10}, {20, 10});
  cairo_surface_t* surface = cairo_get_target(canvas.cr());
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  auto pixel = [&](int x, int y) {
    return *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x) & 0xffffff;
  };
  EXPECT_EQ(pixel(5, 2), 0xffffffu);   // background
  EXPECT_EQ(pixel(5, 10), 0xff0000u);  // the line, RGB24 as 0x00RRGGBB
}

TEST(AxesTest, LinearTicksAreWholeStepsOfOneTwoOrFive) {
  const Axis axis = LinearAxis(0.03, 0.97, true);
  EXPECT_EQ(axis.lo, 0);
  EXPECT_EQ(axis.hi, 1);
  EXPECT_THAT(axis.ticks, Pointwise(DoubleNear(1e-12), {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  Axis placed = axis;
  placed.from = 100;
  placed.to = 300;
  EXPECT_DOUBLE_EQ(placed.Map(0.5), 200);
}

TEST(AxesTest, LogAxesSpanWholeDecades) {
  const Axis axis = LogAxis(12, 3000);
  EXPECT_TRUE(axis.log);
  EXPECT_THAT(axis.ticks, ElementsAre(10, 100, 1000, 10000));
  EXPECT_EQ(axis.minor.size(), 3u * 8u);
  EXPECT_EQ(TickLabel(-0.0), "0");
  EXPECT_EQ(TickLabel(1e4), "10000");
}

}  // namespace
}  // namespace stitchlab::render
