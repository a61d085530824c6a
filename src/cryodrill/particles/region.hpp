// A region of space that particles are inserted into ([generate] region in a
// scenario, the sample's zones): an upright cylinder or an axis-aligned box.
#pragma once

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

enum class RegionType { kCylinder, kBox };

struct RegionSettings {
  RegionType type = RegionType::kCylinder;
  double center_x_m = 0.0;  // cylinder
  double center_y_m = 0.0;
  double radius_m = 0.03;
  // Box corners; a cylinder uses min_m.z and max_m.z as its bottom and top.
  Vec3 min_m = {0.0, 0.0, 0.0};
  Vec3 max_m = {0.0, 0.0, 0.05};
};

}  // namespace cryodrill
