// The section plot (the paper's Fig. 8 and 10): a vertical section through
// the drill axis, the particles the plane y = plane_y cuts drawn as filled
// circles coloured by temperature, with a colour bar in °C.
//
// A sphere of radius r at distance dy = |y - plane_y| < r from the plane cuts
// it in a circle of radius sqrt(r^2 - dy^2) around (x, z); that circle is
// drawn, in mm, with equal scales on both axes. The colour map is viridis
// over the temperature range (given, or the cut particles' range widened to
// nice ticks); temperatures outside it take the end colours. Tool outlines
// (polygons in the same (x, z) plane) are drawn on top in grey, regions (the
// sample's) as dashed red polygons, and the drill axis, when given, as a
// dashed line.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cryodrill/plot/axes_frame.hpp"
#include "cryodrill/plot/canvas.hpp"

namespace cryodrill::plot {

// Particles as a struct of arrays (the columns of particles_final.csv); all
// five must have the same length.
struct SectionParticles {
  std::vector<double> x_m;
  std::vector<double> y_m;
  std::vector<double> z_m;
  std::vector<double> radius_m;
  std::vector<double> temperature_c;
};

// A point of a tool outline in the section plane.
struct OutlinePoint {
  double x_m = 0.0;
  double z_m = 0.0;
};
using Outline = std::vector<OutlinePoint>;  // a closed polygon

struct SectionPlot {
  std::string title;
  double plane_y_m = 0.0;                        // the section plane y = plane_y_m
  std::optional<double> axis_x_m;                // draws the drill axis x = axis_x_m, dashed
  std::optional<AxisRange> temperature_range_c;  // colour bar range; automatic when absent
  std::vector<Outline> tool_outlines_m;          // drawn over the particles, filled grey
  std::vector<Outline> region_outlines_m;        // drawn over those, dashed, not filled
};

// How many particles the plane cuts.
std::size_t count_section_particles(const SectionParticles& particles, double plane_y_m);

// Writes the section as a PNG of `size`, atomically; returns the frame of the
// section (axes in mm). Throws std::invalid_argument for columns of unequal
// length, std::runtime_error naming the file when it cannot be written.
PlotFrame write_section_plot_png(const std::filesystem::path& path,
                                 const SectionParticles& particles, const SectionPlot& plot,
                                 PngSize size = {1000, 1000});

}  // namespace cryodrill::plot
