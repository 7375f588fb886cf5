#pragma once

// The drawing surface every figure of stitchlab is made on: the report's charts (client/),
// the maze and scene renders (sim/), the receptive-field heat maps (worker/planner/analysis/).
// An RGB image and its Cairo context; a finished canvas goes to a PNG file or to PNG bytes.

#include <cairo.h>

#include <string>

#include "absl/status/status.h"
#include "render/png.h"

namespace stitchlab::render {

inline constexpr double kPi = 3.14159265358979323846;

// RGB in 0..1.
struct Colour {
  double r, g, b;
};

struct Point {
  double x, y;
};

struct Rect {
  double x, y, w, h;
  bool Contains(Point p) const { return p.x >= x && p.x <= x + w && p.y >= y && p.y <= y + h; }
};

// Owns its surface and context; not copyable. Starts white.
class Canvas {
 public:
  Canvas(int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  int width() const { return width_; }
  int height() const { return height_; }

  void Rgb(Colour c, double alpha = 1) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }
  void Font(double size, bool bold = false);
  double TextWidth(const std::string& text);
  // Draws `text` anchored at (x, y): `ax` 0, 0.5, 1 = left, centre, right; `ay` the same for
  // top, middle, bottom of the font's line box; `angle` in radians about the anchor.
  void Text(const std::string& text, double x, double y, double ax, double ay, double angle = 0);
  void Line(Colour c, double width, Point a, Point b);

  // Writes the image to `target`. INTERNAL with Cairo's reason if drawing failed; UNAVAILABLE
  // if the file cannot be written.
  absl::Status Write(const PngTarget& target);

 private:
  int width_, height_;
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

}  // namespace stitchlab::render
