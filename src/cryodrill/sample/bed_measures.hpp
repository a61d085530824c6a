// What a prepared bed is like: particle counts, bulk density and solid
// fraction (overall, away from the walls, per zone), coordination number,
// overlaps, and how close it is to static equilibrium.
//
// Definitions (docs/sample.md):
// - surface height: bed_geometry.hpp's surface_height();
// - bulk density: total particle mass / (pi R^2 surface height); solid
//   fraction: total particle volume over the same cylinder;
// - interior solid fraction: probed in radii [0, R - 2 d_max] and heights
//   [2 d_max, surface - 2 d_max], clear of the walls and the surface;
// - a zone's solid fraction: probed in its band of radii and in its band of
//   depths scaled from the nominal height to the measured surface;
// - coordination number: 2 x particle-particle contacts / particles (wall
//   contacts are counted apart); per zone, contacts of its particles / its particles;
// - overlap ratio: overlap / smaller radius, over all contacts (walls too);
// - kinetic energy ratio: the mean over particles of each one's translational
//   kinetic energy over its m g d, so that small particles count as much as
//   large ones (rotation is left out: a sphere may spin about the line of its
//   contacts, which the contact law does not resist, without changing the
//   packing);
// - unbalanced force ratio: mean over particles of |net force| / mean Hertz
//   elastic normal force over particle-particle contacts. With the zone
//   membranes of the preparation (prepare.hpp), a particle pressed against
//   its membrane has the membrane's reaction, the radial part of its force,
//   taken off, as for a wall.
#pragma once

#include <cstdint>
#include <vector>

#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

struct ZoneMeasures {
  std::size_t particles = 0;
  double mean_diameter_m = 0.0;
  double solid_fraction = 0.0;
  double coordination_number = 0.0;
  // Particles whose centre lies more than a radius outside the zone's band
  // of radii (small particles that entered a coarser zone's voids).
  std::size_t outside_band = 0;
};

struct BedMeasures {
  std::size_t particles = 0;
  double surface_height_m = 0.0;
  double bulk_density_kg_m3 = 0.0;
  double solid_fraction = 0.0;
  double solid_fraction_interior = 0.0;
  double coordination_number = 0.0;
  std::uint64_t contacts = 0;       // particle-particle
  std::uint64_t wall_contacts = 0;  // particle-wall
  double max_overlap_ratio = 0.0;
  double kinetic_energy_ratio = 0.0;
  double unbalanced_force_ratio = 0.0;
  std::vector<ZoneMeasures> zones;  // as SampleSettings::zones
};

// Probes per solid-fraction band (standard error 0.0016 at phi = 0.58).
constexpr int kSolidFractionProbes = 100000;

// The zones' bands of centre radii, when membranes hold the particles in them.
struct ZoneMembranes {
  const SampleSettings* sample = nullptr;
  const std::vector<int>* zone_of_id = nullptr;  // zone of each particle id

  // The net force of particle i less the reaction of its membrane, if any.
  Vec3 unbalanced_force(const ParticleStore& p, std::size_t i) const;
};

// Measures the bed of `sim` under gravity of magnitude `gravity_m_s2`;
// `zone_of_id[id]` is each particle's zone; `membranes` when they hold the zones.
BedMeasures measure_bed(const Simulation& sim, const SampleSettings& sample,
                        const std::vector<int>& zone_of_id, double gravity_m_s2, bool membranes);

// Kinetic energy ratio alone (cheap: one pass, no contacts).
double kinetic_energy_ratio(const Simulation& sim, double gravity_m_s2);

// Unbalanced force ratio alone (one pass over the pairs); `membranes` may be null.
double unbalanced_force_ratio(const Simulation& sim, const ZoneMembranes* membranes);

// Sum of the Hertz elastic normal forces, 4/3 E* sqrt(r) overlap^(3/2), of the
// particles touching wall `wall` (N). The engine applies the same spring plus
// a dashpot; the dashpot is left out, so this is the quasi-static force.
double wall_elastic_force(const Simulation& sim, std::size_t wall);

}  // namespace cryodrill
