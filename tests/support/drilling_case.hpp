// A short drilling case shared by the tests: an auger 40 mm long enters a
// lattice bed of 2 mm spheres in 0.17 s.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "support/cli.hpp"

namespace cryodrill::test {

// Three square layers of 2 mm spheres, 1.9 mm apart (slightly overlapping,
// so the bed is loaded from the start), inside a 16 mm cup.
inline void write_lattice_bed(const std::filesystem::path& path) {
  std::string csv = "x_m,y_m,z_m,radius_m,temperature_c,material\n";
  const double radius = 0.001;
  const double spacing = 0.0019;
  for (int k = 0; k < 3; ++k)
    for (int i = -8; i <= 8; ++i)
      for (int j = -8; j <= 8; ++j) {
        const double x = i * spacing;
        const double y = j * spacing;
        if (x * x + y * y > 0.0148 * 0.0148)
          continue;
        csv += fmt::format("{},{},{},{},-150,soil\n", x, y, radius + k * spacing, radius);
      }
  write_text(path, csv);
}

// Heat capacities scaled down 10 (soil) and 100 (rod) times so that heat
// moves in a 0.17 s run.
inline const std::string kDrillingScenario = R"(
[output]
timeseries_every_s = 0.01
snapshot_every_s = 0.1

[[material]]
name = "soil"
heat_capacity_j_kgk = 20.0
[[material]]
name = "steel"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10
conductivity_w_mk = 12.7
[[interaction]]
materials = ["soil", "soil"]
friction = 0.48
[[interaction]]
materials = ["soil", "steel"]
friction = 0.5
[[wall]]
type = "plane"
material = "steel"
[[wall]]
type = "cylinder"
radius_m = 0.016
material = "steel"
[particles]
csv = "bed.csv"

[tool]
material = "steel"
[tool.auger]
meshed_length_m = 0.04
flight_length_m = 0.03
sampling_length_m = 0.02
segments_per_turn = 24
[tool.rod]
element_count = 40
heat_capacity_j_kgk = 3.76
initial_temperature_c = 20.0
[drilling]
rotation_rpm = 120.0
feed_mm_min = 600.0
depth_mm = 1.5
keep_going_s = 0.02
start_clearance_m = 0.0003
)";

}  // namespace cryodrill::test
