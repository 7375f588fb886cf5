#include "sim/maze_render.h"

#include <cairo.h>

#include "render/canvas.h"

namespace stitchlab::sim {
namespace {

constexpr int kMargin = 40;  // around the maze, for the title.
constexpr int kLegendWidth = 220;

}  // namespace

absl::Status RenderMazePng(const Maze& maze, const MazeFigure& figure,
                           const render::PngTarget& target) {
  const int size = figure.pixels;
  const bool legend = !figure.legend.empty();
  const int width = size + 2 * kMargin + (legend ? kLegendWidth : 0);
  const int height = size + 2 * kMargin;
  render::Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  // World [-1, 1]² → pixels, y up.
  auto px = [&](double x) { return kMargin + (x + 1) / 2 * size; };
  auto py = [&](double y) { return kMargin + (1 - y) / 2 * size; };

  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  const double side = maze.block_side() / 2 * size;
  for (const auto& [x, y] : maze.blocks()) {
    cairo_rectangle(cr, px(x) - side / 2, py(y) - side / 2, side, side);
  }
  cairo_fill(cr);
  cairo_set_line_width(cr, 2);
  cairo_rectangle(cr, px(-1), py(1), size, size);
  cairo_stroke(cr);

  cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
  for (int r = 0; r <= maze.size(); ++r) {
    for (int c = 0; c <= maze.size(); ++c) {
      cairo_arc(cr, px(maze.IntersectionX(c)), py(maze.IntersectionY(r)), 3, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }

  cairo_set_line_width(cr, 2.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (size_t i = 0; i < figure.rollouts.size(); ++i) {
    const Trajectory& t = figure.rollouts[i].executed;
    if (t.length() == 0) continue;
    const Rgb colour = FigureColour(figure, i < figure.groups.size() ? figure.groups[i] : int(i));
    cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, 0.75);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, figure.rollouts[i].succeeded ? 0 : 2, 0);
    cairo_move_to(cr, px(t.state(0)[0]), py(t.state(0)[1]));
    for (int k = 1; k < t.length(); ++k) cairo_line_to(cr, px(t.state(k)[0]), py(t.state(k)[1]));
    cairo_stroke(cr);
    // Marked steps (replans, chunk overlaps): an open ring on the path.
    for (int32_t step : figure.rollouts[i].marked_steps) {
      if (step <= 0 || step >= t.length()) continue;
      cairo_new_sub_path(cr);
      cairo_arc(cr, px(t.state(step)[0]), py(t.state(step)[1]), 4, 0, 2 * M_PI);
    }
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);

  cairo_set_source_rgb(cr, 0.1, 0.7, 0.2);
  cairo_arc(cr, px(maze.IntersectionX(0)), py(maze.IntersectionY(0)), 8, 0, 2 * M_PI);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
  cairo_arc(cr, px(maze.IntersectionX(maze.size())), py(maze.IntersectionY(maze.size())), 8, 0,
            2 * M_PI);
  cairo_fill(cr);

  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 18);
  cairo_move_to(cr, kMargin, kMargin - 12);
  cairo_show_text(cr, figure.title.c_str());
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);
  for (size_t g = 0; g < figure.legend.size(); ++g) {
    const double x = size + 2 * kMargin, y = kMargin + 24 * static_cast<double>(g) + 12;
    const Rgb colour = FigureColour(figure, static_cast<int>(g));
    cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
    cairo_rectangle(cr, x, y - 10, 24, 10);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x + 32, y);
    cairo_show_text(cr, figure.legend[g].c_str());
  }

  return canvas.Write(target);
}

}  // namespace stitchlab::sim
