#include "cryodrill/plot/canvas.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "cryodrill/io/atomic_file.hpp"

namespace cryodrill::plot {

namespace {

// Owns a surface read from a PNG file.
struct PngSurface {
  explicit PngSurface(const std::filesystem::path& path)
      : surface(cairo_image_surface_create_from_png(path.c_str())) {
    const cairo_status_t status = cairo_surface_status(surface);
    if (status != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(surface);
      throw std::runtime_error(
          fmt::format("{}: cannot read PNG: {}", path.string(), cairo_status_to_string(status)));
    }
  }
  ~PngSurface() { cairo_surface_destroy(surface); }
  PngSurface(const PngSurface&) = delete;
  PngSurface& operator=(const PngSurface&) = delete;

  cairo_surface_t* surface;
};

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

struct Canvas::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  bool bold = false;

  void select_font() const {
    cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  }
};

Canvas::Canvas(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width < 16 || height < 16 || width > 16384 || height > 16384)
    throw std::invalid_argument(
        fmt::format("figure size {}x{} px is outside 16-16384 px", width, height));
  impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  impl_->cr = cairo_create(impl_->surface);
  if (cairo_status(impl_->cr) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(fmt::format("cannot create a {}x{} px image: {}", width, height,
                                         cairo_status_to_string(cairo_status(impl_->cr))));

  // White background, round joins, the sans face.
  cairo_set_source_rgb(impl_->cr, 1.0, 1.0, 1.0);
  cairo_paint(impl_->cr);
  cairo_set_line_join(impl_->cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(impl_->cr, CAIRO_LINE_CAP_BUTT);
  impl_->select_font();
  cairo_set_source_rgb(impl_->cr, 0.0, 0.0, 0.0);
}

Canvas::~Canvas() {
  cairo_destroy(impl_->cr);
  cairo_surface_destroy(impl_->surface);
}

int Canvas::width() const {
  return cairo_image_surface_get_width(impl_->surface);
}

int Canvas::height() const {
  return cairo_image_surface_get_height(impl_->surface);
}

void Canvas::set_color(const Rgb& color, double alpha) {
  cairo_set_source_rgba(impl_->cr, color.r, color.g, color.b, alpha);
}

void Canvas::set_line_width(double width_px) {
  cairo_set_line_width(impl_->cr, width_px);
}

void Canvas::set_dash(const std::vector<double>& pattern_px) {
  cairo_set_dash(impl_->cr, pattern_px.data(), static_cast<int>(pattern_px.size()), 0.0);
}

void Canvas::move_to(double x, double y) {
  cairo_move_to(impl_->cr, x, y);
}

void Canvas::line_to(double x, double y) {
  cairo_line_to(impl_->cr, x, y);
}

void Canvas::close_path() {
  cairo_close_path(impl_->cr);
}

void Canvas::rectangle(double x, double y, double width, double height) {
  cairo_rectangle(impl_->cr, x, y, width, height);
}

void Canvas::circle(double x, double y, double radius) {
  cairo_new_sub_path(impl_->cr);
  cairo_arc(impl_->cr, x, y, radius, 0.0, 2.0 * std::numbers::pi);
  cairo_close_path(impl_->cr);
}

void Canvas::stroke() {
  cairo_stroke(impl_->cr);
}

void Canvas::fill() {
  cairo_fill(impl_->cr);
}

void Canvas::fill_preserve() {
  cairo_fill_preserve(impl_->cr);
}

void Canvas::clip_rectangle(double x, double y, double width, double height) {
  cairo_reset_clip(impl_->cr);
  cairo_rectangle(impl_->cr, x, y, width, height);
  cairo_clip(impl_->cr);
}

void Canvas::reset_clip() {
  cairo_reset_clip(impl_->cr);
}

void Canvas::set_font_size(double size_px) {
  cairo_set_font_size(impl_->cr, size_px);
}

void Canvas::set_bold(bool bold) {
  impl_->bold = bold;
  impl_->select_font();
}

double Canvas::text_width(const std::string& text) const {
  cairo_text_extents_t extents;
  cairo_text_extents(impl_->cr, text.c_str(), &extents);
  return extents.x_advance;
}

void Canvas::text(const std::string& text, double x, double y, HAlign h, VAlign v,
                  double angle_rad) {
  cairo_t* cr = impl_->cr;
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);

  // The baseline start relative to the anchor, from the advance and the
  // font's (not the string's) ascent and descent, so labels line up.
  double dx = 0.0;
  if (h == HAlign::kCenter)
    dx = -0.5 * extents.x_advance;
  else if (h == HAlign::kRight)
    dx = -extents.x_advance;
  double dy = 0.0;
  if (v == VAlign::kTop)
    dy = font.ascent;
  else if (v == VAlign::kMiddle)
    dy = 0.5 * (font.ascent - font.descent);
  else
    dy = -font.descent;

  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle_rad);
  cairo_move_to(cr, dx, dy);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
  cairo_restore(cr);
}

void Canvas::save_png(const std::filesystem::path& path) const {
  cairo_surface_flush(impl_->surface);
  std::string png;
  const cairo_status_t status =
      cairo_surface_write_to_png_stream(impl_->surface, append_to_string, &png);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(
        fmt::format("{}: cannot encode PNG: {}", path.string(), cairo_status_to_string(status)));
  try {
    write_file_atomically(path, png);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(
        fmt::format("cannot write figure {}: {}", path.string(), error.what()));
  }
}

PngSize png_size(const std::filesystem::path& path) {
  PngSurface png(path);
  return {cairo_image_surface_get_width(png.surface), cairo_image_surface_get_height(png.surface)};
}

PngPixel png_pixel(const std::filesystem::path& path, int x, int y) {
  PngSurface png(path);
  const int width = cairo_image_surface_get_width(png.surface);
  const int height = cairo_image_surface_get_height(png.surface);
  if (x < 0 || y < 0 || x >= width || y >= height)
    throw std::runtime_error(fmt::format("{}: pixel ({}, {}) outside the {}x{} image",
                                         path.string(), x, y, width, height));

  // Cairo's image formats hold native-endian 32-bit words 0xAARRGGBB with
  // premultiplied alpha (RGB24 leaves the alpha byte unused).
  cairo_surface_flush(png.surface);
  const unsigned char* row =
      cairo_image_surface_get_data(png.surface) + y * cairo_image_surface_get_stride(png.surface);
  std::uint32_t word = 0;
  std::memcpy(&word, row + 4 * x, sizeof word);
  const bool has_alpha = cairo_image_surface_get_format(png.surface) == CAIRO_FORMAT_ARGB32;
  PngPixel pixel;
  pixel.a = has_alpha ? static_cast<int>(word >> 24) : 255;
  auto unpremultiply = [&](std::uint32_t channel) {
    if (pixel.a == 0)
      return 0;
    return static_cast<int>(std::lround(255.0 * static_cast<double>(channel) / pixel.a));
  };
  pixel.r = unpremultiply((word >> 16) & 0xff);
  pixel.g = unpremultiply((word >> 8) & 0xff);
  pixel.b = unpremultiply(word & 0xff);
  return pixel;
}

}  // namespace cryodrill::plot
