// Filling a sample without overlaps: random sequential insertion in layers,
// then geometric deposition.
//
// 1. Insertion. The zones' particles are placed at random, layer by layer
//    from the floor up, in a column of the container tall enough that every
//    zone, in the part of its band its centres can reach, is at
//    insertion_solid_fraction or looser (random sequential insertion of
//    spheres saturates near 0.38: Torquato, Uche & Stillinger 2006, Phys.
//    Rev. E 74:061308). Each zone fills its band of radii, and its
//    band of depths stretched by the same factor as the column. Within a layer
//    the largest spheres go first. A candidate is kept only if it overlaps no
//    sphere and no wall.
// 2. Deposition. Falling 40 % of the column's height under gravity would cost
//    most of a preparation's simulated time (about 0.15 s for the paper's
//    sample), so the spheres are first deposited geometrically, one at a time
//    from the lowest up, onto the ones already deposited: each falls straight
//    down onto what lies below it, then rolls, trying random moves into the
//    lower half-space and falling again after each that overlaps nothing,
//    until 300 tries in a row have failed (a Monte Carlo form of the
//    sequential deposition of Visscher & Bolsterli 1972, Nature 239:504,
//    doi:10.1038/239504a0, whose rolling spheres pack at 0.58). Spheres only
//    move down, keep their zone's band of radii, and never overlap; settling
//    then only has to load the contacts (docs/sample.md).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cryodrill/math/vec3.hpp"
#include "cryodrill/scenario/settings.hpp"

namespace cryodrill {

class SampleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FilledBed {
  std::vector<Vec3> position;             // m, sphere centres
  std::vector<double> radius;             // m
  std::vector<int> zone;                  // index into SampleSettings::zones
  double column_height_m = 0.0;           // height of the insertion column
  double inserted_solid_fraction = 0.0;   // of the column after insertion
  double deposited_solid_fraction = 0.0;  // below the free surface, after deposition
};

// Builds the spheres of `sample` (not its from form). Throws SampleError when
// a zone's particles do not fit.
FilledBed fill_sample(const SampleSettings& sample);

// Largest overlap between two spheres or a sphere and the container (floor
// z = 0, cylinder of container_radius_m), relative to the smaller radius;
// <= 0 when nothing overlaps.
double max_overlap_ratio(const std::vector<Vec3>& position, const std::vector<double>& radius,
                         double container_radius_m);

}  // namespace cryodrill
