#include "render/canvas.h"

#include "absl/strings/str_cat.h"

namespace stitchlab::render {

Canvas::Canvas(int width, int height)
    : width_(width),
      height_(height),
      surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)),
      cr_(cairo_create(surface_)) {
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::Font(double size, bool bold) {
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
}

double Canvas::TextWidth(const std::string& text) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr_, text.c_str(), &extents);
  return extents.x_advance;
}

void Canvas::Text(const std::string& text, double x, double y, double ax, double ay, double angle) {
  cairo_font_extents_t font;
  cairo_font_extents(cr_, &font);
  const double width = TextWidth(text);
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  cairo_rotate(cr_, angle);
  cairo_move_to(cr_, -ax * width, font.ascent - ay * (font.ascent + font.descent));
  cairo_show_text(cr_, text.c_str());
  cairo_restore(cr_);
}

void Canvas::Line(Colour c, double width, Point a, Point b) {
  Rgb(c);
  cairo_set_line_width(cr_, width);
  cairo_move_to(cr_, a.x, a.y);
  cairo_line_to(cr_, b.x, b.y);
  cairo_stroke(cr_);
}

absl::Status Canvas::Write(const PngTarget& target) {
  if (const cairo_status_t status = cairo_status(cr_); status != CAIRO_STATUS_SUCCESS) {
    return absl::InternalError(
        absl::StrCat("drawing ", target.name(), ": ", cairo_status_to_string(status)));
  }
  return target.Write(surface_);
}

}  // namespace stitchlab::render
