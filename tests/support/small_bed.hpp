// A few spheres dropped on a floor held at 80 K: a quick, valid state for
// tests that need contacts but not a bed (checkpoint errors, the heat stage).
#pragma once

#include "cryodrill/particles/random_insertion.hpp"
#include "support/fixtures.hpp"

namespace cryodrill::test {

inline constexpr double kSmallBedFloorK = 80.0;  // the floor's temperature, K

// 20 spheres of 0.5 mm (at 250 K unless told), in a cylinder of 4 mm radius just above a
// steel floor at 80 K; `materials` has the soil at 0 and the steel at 1.
inline Simulation small_bed(MaterialTable materials, const SimulationConfig& config = {},
                            const Vec3& velocity_m_s = {}, double temperature_k = 250.0) {
  ParticleStore p;
  RegionSettings region;
  region.radius_m = 0.004;
  region.min_m.z = 0.0;
  region.max_m.z = 0.004;
  for (const Vec3& x : insert_spheres(region, 20, 0.5e-3, 3))
    p.add(materials, 0, 0.5e-3, x, temperature_k, velocity_m_s);
  return Simulation(std::move(materials), std::move(p), {floor_wall(1, kSmallBedFloorK)}, config);
}

}  // namespace cryodrill::test
