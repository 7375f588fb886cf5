#include "sim/maze_render.h"

#include <cairo.h>

#include <cmath>

#include "gtest/gtest.h"
#include "testing/temp_dir.h"

namespace stitchlab::sim {
namespace {

// The RGB of pixel (x, y) of an RGB24 PNG.
Rgb PixelAt(cairo_surface_t* image, int x, int y) {
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  const uint32_t pixel = *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
  return {((pixel >> 16) & 0xff) / 255.0, ((pixel >> 8) & 0xff) / 255.0, (pixel & 0xff) / 255.0};
}

TEST(MazeRenderTest, DrawsBlocksCorridorsAndRolloutsWhereTheyAre) {
  testing::TempDir dir;
  Maze maze = *Maze::Create(MazeOptions{});
  MazeFigure figure;
  figure.title = "Maze 5x5: 2 demonstrations";
  figure.rollouts = maze.Demonstrate(2, 1);
  figure.groups = {0, 0};
  figure.legend = {"demonstrations"};
  const std::string path = dir.File("maze.png");
  ASSERT_TRUE(RenderMazePng(maze, figure, render::PngTarget::File(path)).ok());

  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(image), 800 + 80 + 220);
  EXPECT_EQ(cairo_image_surface_get_height(image), 880);
  auto px = [](double x) { return static_cast<int>(40 + (x + 1) / 2 * 800); };
  auto py = [](double y) { return static_cast<int>(40 + (1 - y) / 2 * 800); };
  // A block's centre is grey; the middle of an unvisited stretch of corridor is white.
  const auto [bx, by] = maze.blocks()[12];
  const Rgb block = PixelAt(image, px(bx), py(by));
  EXPECT_NEAR(block.r, 0.35, 0.01);
  // A corridor point between two intersections that neither demonstration came near is white.
  const double cx = maze.IntersectionX(5), cy = 0.0;
  bool visited = false;
  for (const Rollout& r : figure.rollouts) {
    for (int k = 0; k < r.executed.length(); ++k) {
      visited |= std::hypot(r.executed.state(k)[0] - cx, r.executed.state(k)[1] - cy) < 0.05;
    }
  }
  ASSERT_FALSE(visited) << "pick another corridor point for this seed";
  const Rgb corridor = PixelAt(image, px(cx), py(cy));
  EXPECT_GT(corridor.r + corridor.g + corridor.b, 2.9);
  // The start marker is green.
  const Rgb start = PixelAt(image, px(maze.IntersectionX(0)), py(maze.IntersectionY(0)));
  EXPECT_GT(start.g, 0.6);
  EXPECT_LT(start.r, 0.3);
  // A point on the first demonstration, halfway, has the group's blue.
  const Trajectory& t = figure.rollouts[0].executed;
  const float* mid = t.state(t.length() / 4);
  const Rgb on_path = PixelAt(image, px(mid[0]), py(mid[1]));
  EXPECT_GT(on_path.b, on_path.r);
  EXPECT_LT(on_path.r, 0.6);
  cairo_surface_destroy(image);

  EXPECT_FALSE(RenderMazePng(maze, figure, render::PngTarget::File("/nonexistent/dir/x.png")).ok());
}

}  // namespace
}  // namespace stitchlab::sim
