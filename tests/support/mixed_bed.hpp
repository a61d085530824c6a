// The shared test bed of the determinism and checkpoint tests: 2500 spheres of
// 1.0 mm under 60 of 3.6 mm, with random velocities, in a cup (a cylinder
// wall) on a floor at 80 K, heat every 7 steps. Large enough to be reordered
// at every neighbour rebuild, and colliding from the first steps.
#pragma once

#include "cryodrill/particles/random_insertion.hpp"
#include "support/fixtures.hpp"

namespace cryodrill::test {

// `block_axes`: SimulationConfig::block_axes (1: slabs).
inline Simulation mixed_bed(int block_axes = 1) {
  MaterialTable materials = soil_and_steel({0.48, 0.5, 0.1});
  ParticleStore p;
  RegionSettings region;
  region.radius_m = 0.012;
  region.min_m.z = 0.0;
  region.max_m.z = 0.012;
  for (const Vec3& x : insert_spheres(region, 2500, 0.5e-3, 7))
    p.add(materials, 0, 0.5e-3, x, 250.0);
  region.min_m.z = 0.012;
  region.max_m.z = 0.03;
  for (const Vec3& x : insert_spheres(region, 60, 1.8e-3, 8))
    p.add(materials, 0, 1.8e-3, x, 300.0);
  SplitMix64 rng(9);
  for (Vec3& v : p.velocity)
    v = {rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
  Wall cup;
  cup.shape = WallShape::kCylinder;
  cup.radius = 0.0125;
  cup.material = 1;
  SimulationConfig config;
  config.thermal_every = 7;
  config.block_axes = block_axes;
  return Simulation(std::move(materials), std::move(p), {floor_wall(1, 80.0), cup}, config);
}

}  // namespace cryodrill::test
