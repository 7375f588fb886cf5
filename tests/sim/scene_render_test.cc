#include "sim/scene_render.h"

#include <cairo.h>

#include "gtest/gtest.h"
#include "sim/block_stack.h"
#include "sim/lights.h"
#include "testing/temp_dir.h"

namespace stitchlab::sim {
namespace {

Rgb PixelAt(cairo_surface_t* image, double x, double y) {
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  const uint32_t pixel = *reinterpret_cast<const uint32_t*>(data + static_cast<int>(y) * stride +
                                                            4 * static_cast<int>(x));
  return {((pixel >> 16) & 0xff) / 255.0, ((pixel >> 8) & 0xff) / 255.0, (pixel & 0xff) / 255.0};
}

void ExpectColour(const Rgb& got, const Rgb& want) {
  EXPECT_NEAR(got.r, want.r, 0.12);
  EXPECT_NEAR(got.g, want.g, 0.12);
  EXPECT_NEAR(got.b, want.b, 0.12);
}

// Pixel positions of the renderer's two views at its default 480-pixel width.
constexpr double kScale = 480 / 0.7;
double AboveX(double x) { return 40 + (x + 0.35) * kScale; }
double AboveY(double y) { return 50 + (0.35 - y) * kScale; }
double SideX(double x) { return 40 + 480 + 30 + (x + 0.35) * kScale; }
double SideY(double z) { return 50 + (0.7 - 0.31) / 2 * kScale + (0.3 - z) * kScale; }

TEST(SceneRenderTest, DrawsTheStackInItsColourOrderFromAboveAndFromTheSide) {
  testing::TempDir dir;
  const BlockStack task = BlockStack::Create({}).value();
  const std::vector<int> order = {4, 1, 0};
  SceneFigure figure;
  figure.title = "Block-Stack";
  figure.rollouts = {task.FollowKeypoints(task.StackKeypoints(order), task.scene().home)};
  figure.legend = {"scripted"};
  ASSERT_EQ(figure.rollouts[0].primitives, BlockStack::StackPrimitives(order));
  const std::string path = dir.File("stack.png");
  ASSERT_TRUE(RenderScenePng(task, figure, render::PngTarget::File(path)).ok());
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const auto [sx, sy] = task.stack_spot();
  // From above the top cube shows; from the side each level has its cube's colour.
  ExpectColour(PixelAt(image, AboveX(sx + 0.01), AboveY(sy + 0.01)), CubeColour(order.back()));
  for (size_t level = 0; level < order.size(); ++level) {
    ExpectColour(PixelAt(image, SideX(sx + 0.01), SideY((level + 0.5) * task.cube_side())),
                 CubeColour(order[level]));
  }
  // Cube 2 was never moved: it is still where it started.
  const CubeSpec& unmoved = task.scene().cubes[2];
  ExpectColour(PixelAt(image, AboveX(unmoved.x), AboveY(unmoved.y)), CubeColour(2));
  cairo_surface_destroy(image);
  EXPECT_FALSE(
      RenderScenePng(task, figure, render::PngTarget::File("/nonexistent/dir/x.png")).ok());
}

TEST(SceneRenderTest, PressedButtonsAreLit) {
  testing::TempDir dir;
  const Lights task = Lights::Create({}, 1).value();
  SceneFigure figure;
  figure.rollouts = {task.FollowKeypoints(task.PressKeypoints({6}), task.scene().home)};
  const std::string path = dir.File("lights.png");
  ASSERT_TRUE(RenderScenePng(task, figure, render::PngTarget::File(path)).ok());
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  const ButtonSpec& lit = task.scene().buttons[6];
  const ButtonSpec& dark = task.scene().buttons[9];
  // Off the gripper's path (which crosses the lit button's centre).
  ExpectColour(PixelAt(image, AboveX(lit.x + 0.011), AboveY(lit.y + 0.011)), {1.0, 0.85, 0.1});
  ExpectColour(PixelAt(image, AboveX(dark.x + 0.011), AboveY(dark.y + 0.011)), {0.45, 0.45, 0.5});
  cairo_surface_destroy(image);
}

}  // namespace
}  // namespace stitchlab::sim
