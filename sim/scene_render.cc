#include "sim/scene_render.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "render/canvas.h"

namespace stitchlab::sim {
namespace {

constexpr int kMargin = 40;
constexpr int kGap = 30;
constexpr int kLegendWidth = 200;

// Maps world metres to pixels for one view: horizontal world axis to x, vertical to y (up).
struct View {
  double left, top;           // pixel origin of the view's box.
  double world_x0, world_y0;  // world coordinates at the box's bottom-left.
  double scale;               // pixels per metre.
  double height;              // pixels.
  double X(double wx) const { return left + (wx - world_x0) * scale; }
  double Y(double wy) const { return top + height - (wy - world_y0) * scale; }
};

void Rect(cairo_t* cr, const View& v, double cx, double cy, double half_w, double half_h) {
  cairo_rectangle(cr, v.X(cx - half_w), v.Y(cy + half_h), 2 * half_w * v.scale,
                  2 * half_h * v.scale);
}

void Text(cairo_t* cr, double x, double y, const std::string& text, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, text.c_str());
}

}  // namespace

Rgb CubeColour(int colour) {
  constexpr Rgb kColours[] = {{0.85, 0.15, 0.15}, {0.15, 0.65, 0.2}, {0.15, 0.35, 0.85},
                              {0.95, 0.8, 0.1},   {0.75, 0.2, 0.75}, {0.1, 0.75, 0.8},
                              {1.0, 0.55, 0.1},   {0.55, 0.35, 0.2}, {0.98, 0.6, 0.75}};
  if (colour >= 0 && colour < static_cast<int>(std::size(kColours))) return kColours[colour];
  return {0.5, 0.5, 0.5};
}

absl::Status RenderScenePng(const ManipulationTask& task, const SceneFigure& figure,
                            const render::PngTarget& target) {
  const ManipulationScene& scene = task.scene();
  const GripperLimits& limits = scene.gripper;
  const double span_x = limits.max_x - limits.min_x;
  const double scale = figure.pixels / span_x;
  const double top_h = (limits.max_y - limits.min_y) * scale;
  // The side view shows z in [−0.01, 0.3], so the table line sits inside it.
  const double side_bottom_z = -0.01, side_top_z = 0.3;
  const double side_h = (side_top_z - side_bottom_z) * scale;
  const bool legend = !figure.legend.empty();
  const int width =
      static_cast<int>(2 * figure.pixels + kGap + 2 * kMargin) + (legend ? kLegendWidth : 0);
  const int height = static_cast<int>(std::max(top_h, side_h)) + 2 * kMargin + 20;
  render::Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();

  const View above{kMargin, kMargin + 10, limits.min_x, limits.min_y, scale, top_h};
  const View side{static_cast<double>(kMargin + figure.pixels + kGap),
                  kMargin + 10 + (top_h - side_h) / 2,
                  limits.min_x,
                  side_bottom_z,
                  scale,
                  side_h};
  cairo_set_source_rgb(cr, 0.96, 0.95, 0.92);  // the table.
  cairo_rectangle(cr, above.left, above.top, figure.pixels, top_h);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, side.X(limits.min_x), side.Y(0));
  cairo_line_to(cr, side.X(limits.max_x), side.Y(0));
  cairo_stroke(cr);

  cairo_set_source_rgb(cr, 0.85, 0.9, 0.97);
  for (const AreaSpec& a : scene.areas) Rect(cr, above, a.x, a.y, a.half_x, a.half_y);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.78, 0.78, 0.78);
  for (const SlabSpec& s : scene.slabs) {
    Rect(cr, above, s.x, s.y, s.half_x, s.half_y);
    Rect(cr, side, s.x, s.height / 2, s.half_x, s.height / 2);
  }
  cairo_fill(cr);

  const Rollout* first = figure.rollouts.empty() ? nullptr : &figure.rollouts.front();
  const double cap_half = scene.button_side / 2;
  for (size_t b = 0; b < scene.buttons.size(); ++b) {
    const ButtonSpec& button = scene.buttons[b];
    const bool lit = first && b < first->final_lights.size() && first->final_lights[b];
    lit ? cairo_set_source_rgb(cr, 1.0, 0.85, 0.1) : cairo_set_source_rgb(cr, 0.45, 0.45, 0.5);
    Rect(cr, above, button.x, button.y, cap_half, cap_half);
    cairo_fill(cr);
    Rect(cr, side, button.x, scene.panel_top + scene.button_travel + scene.button_height / 2,
         cap_half, scene.button_height / 2);
    cairo_fill(cr);
  }

  // Cubes: where they start, faintly; where the first rollout left them, in colour.
  cairo_set_line_width(cr, 1);
  for (const CubeSpec& cube : scene.cubes) {
    const Rgb c = CubeColour(cube.colour);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.2);
    Rect(cr, above, cube.x, cube.y, cube.side / 2, cube.side / 2);
    cairo_fill(cr);
  }
  if (first) {
    // From above, higher cubes hide lower ones: draw in order of height.
    std::vector<size_t> order;
    for (size_t i = 0; i < scene.cubes.size() && 4 * i + 3 < first->final_cubes.size(); ++i) {
      order.push_back(i);
    }
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return first->final_cubes[4 * a + 2] < first->final_cubes[4 * b + 2];
    });
    for (size_t i : order) {
      const float* pose = first->final_cubes.data() + 4 * i;
      const double h = scene.cubes[i].side / 2;
      const Rgb c = CubeColour(scene.cubes[i].colour);
      for (const auto& [view, vertical] : {std::pair{&above, pose[1]}, std::pair{&side, pose[2]}}) {
        cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.9);
        Rect(cr, *view, pose[0], vertical, h, h);
        cairo_fill_preserve(cr);
        pose[3] < 0.9 ? cairo_set_source_rgb(cr, 0, 0, 0) : cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_stroke(cr);
      }
    }
  }

  cairo_set_line_width(cr, 1.5);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (size_t r = 0; r < figure.rollouts.size(); ++r) {
    const Trajectory& t = figure.rollouts[r].executed;
    if (t.length() == 0 || t.state_dim != 4) continue;
    const Rgb c =
        FigureColour(figure, r < figure.groups.size() ? figure.groups[r] : static_cast<int>(r));
    const double dash[] = {5, 3};
    cairo_set_dash(cr, dash, figure.rollouts[r].succeeded ? 0 : 2, 0);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.8);
    for (const auto& [view, axis] : {std::pair{&above, 1}, std::pair{&side, 2}}) {
      cairo_move_to(cr, view->X(t.state(0)[0]), view->Y(t.state(0)[axis]));
      for (int k = 1; k < t.length(); ++k) {
        cairo_line_to(cr, view->X(t.state(k)[0]), view->Y(t.state(k)[axis]));
      }
      cairo_stroke(cr);
    }
    // Marked steps (replans, chunk overlaps): an open ring on the path, in both views.
    cairo_set_dash(cr, nullptr, 0, 0);
    for (int32_t step : figure.rollouts[r].marked_steps) {
      if (step <= 0 || step >= t.length()) continue;
      for (const auto& [view, axis] : {std::pair{&above, 1}, std::pair{&side, 2}}) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, view->X(t.state(step)[0]), view->Y(t.state(step)[axis]), 3.5, 0, 2 * M_PI);
      }
    }
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  if (first && first->executed.length() > 0) {
    const Trajectory& t = first->executed;
    for (const auto& [k, green] : {std::pair{0, true}, std::pair{t.length() - 1, false}}) {
      green ? cairo_set_source_rgb(cr, 0.1, 0.7, 0.2) : cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
      cairo_arc(cr, above.X(t.state(k)[0]), above.Y(t.state(k)[1]), 5, 0, 2 * M_PI);
      cairo_fill(cr);
      cairo_arc(cr, side.X(t.state(k)[0]), side.Y(t.state(k)[2]), 5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }

  // Whatever left the views (a cube knocked off the table, a path beyond the workspace) is
  // cut at their edges.
  cairo_rectangle(cr, 0, 0, width, height);
  cairo_rectangle(cr, above.left, above.top, figure.pixels, top_h);
  cairo_rectangle(cr, side.left, side.top, figure.pixels, side_h);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);

  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, kMargin, kMargin - 14, figure.title, 18, true);
  Text(cr, above.left, height - 12, "from above (x, y)", 13, false);
  Text(cr, side.left, height - 12, "from the side (x, z)", 13, false);
  for (size_t g = 0; g < figure.legend.size(); ++g) {
    const double x = 2 * figure.pixels + kGap + 2 * kMargin, y = kMargin + 24.0 * g + 12;
    const Rgb c = FigureColour(figure, static_cast<int>(g));
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, x, y - 10, 24, 10);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, x + 32, y, figure.legend[g], 13, false);
  }

  return canvas.Write(target);
}

}  // namespace stitchlab::sim
