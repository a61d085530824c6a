// Canvas: the few drawing operations the figures need, over a Cairo image
// surface, in pixels (origin top left, y down).
//
// Cairo stays inside canvas.cpp (the library links it privately), so the
// figure code and its callers see only this class. A canvas starts white and
// antialiased; text uses Cairo's toy font API with the "sans" face (UTF-8, so
// "°C" works). save_png() replaces the file atomically.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cryodrill/plot/color_map.hpp"

namespace cryodrill::plot {

// The size of a PNG in pixels.
struct PngSize {
  int width = 1200;
  int height = 800;
};

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBottom };

class Canvas {
 public:
  // A white canvas; width and height must be in [16, 16384].
  Canvas(int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const;
  int height() const;

  // Paint state: colour (alpha in [0, 1]), line width in pixels, dash pattern
  // (on/off lengths in pixels; empty for a solid line).
  void set_color(const Rgb& color, double alpha = 1.0);
  void set_line_width(double width_px);
  void set_dash(const std::vector<double>& pattern_px);

  // Path building; stroke() and fill() consume the path, fill_preserve()
  // keeps it for a following stroke().
  void move_to(double x, double y);
  void line_to(double x, double y);
  void close_path();
  void rectangle(double x, double y, double width, double height);
  void circle(double x, double y, double radius);
  void stroke();
  void fill();
  void fill_preserve();

  // Restricts drawing to a rectangle until reset_clip().
  void clip_rectangle(double x, double y, double width, double height);
  void reset_clip();

  // Text: font size in pixels; `angle_rad` turns the text about its anchor
  // (-pi/2 reads bottom to top, for a y-axis label).
  void set_font_size(double size_px);
  void set_bold(bool bold);
  double text_width(const std::string& text) const;
  void text(const std::string& text, double x, double y, HAlign h, VAlign v,
            double angle_rad = 0.0);

  // Encodes the canvas as PNG and writes it to `path` atomically; throws
  // std::runtime_error naming the file when it cannot.
  void save_png(const std::filesystem::path& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One pixel of a PNG, channels 0-255, not premultiplied.
struct PngPixel {
  int r = 0;
  int g = 0;
  int b = 0;
  int a = 0;
};

// The size and one pixel of a PNG file (for checks of written figures);
// throw std::runtime_error naming the file when it cannot be read, or when
// (x, y) lies outside it.
PngSize png_size(const std::filesystem::path& path);
PngPixel png_pixel(const std::filesystem::path& path, int x, int y);

}  // namespace cryodrill::plot
