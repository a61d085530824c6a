// A simple cubic lattice of equal spheres under a known contact load, between
// two plates (z) and four adiabatic side walls (x, y), for the ETC tests.
//
// Every contact, between particles and with a wall, carries the same normal
// force F, so the lattice is in static equilibrium without gravity. The
// overlaps follow from Hertz, F = 4/3 E* sqrt(R*) d^(3/2): R* = r/2 between
// particles, r at a wall, with each pair's E*. Centres are one spacing
// s = 2 r - d apart; the walls lie r - d_wall beyond the outer centres.
#pragma once

#include <cmath>
#include <optional>

#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/sim/simulation.hpp"
#include "support/fixtures.hpp"

namespace cryodrill::test {

struct CubicLatticeSpec {
  int nx = 4, ny = 4, nz = 10;
  double radius_m = 5.0e-4;
  double contact_force_n = 0.02;         // 20 kPa on a (2r)^2 cell
  double particle_conductivity = 2.1;    // W/mK
  double plate_conductivity = 1.0e4;     // W/mK: near-ideal plates (k* -> 2 k)
  double heat_capacity = 200.0;          // J/kgK
  double hot_k = 300.0, cold_k = 200.0;  // plate temperatures
  bool plates_conduct = true;            // false: the plates are adiabatic too
};

struct CubicLattice {
  MaterialTable materials;
  std::vector<Wall> walls;  // hot plate (z = 0), cold plate, then x-, x+, y-, y+
  ParticleStore particles;
  double overlap_m = 0.0, wall_overlap_m = 0.0;
  double spacing_m = 0.0;
  double contact_radius_m = 0.0, wall_contact_radius_m = 0.0;
  double conductance_w_k = 0.0, wall_conductance_w_k = 0.0;  // 2 k a, 2 k* a_wall
  double plate_distance_m = 0.0, width_x_m = 0.0, width_y_m = 0.0;

  Simulation simulation() const {
    SimulationConfig config;
    config.gravity_m_s2 = {0.0, 0.0, 0.0};
    return Simulation(materials, particles, walls, config);
  }
};

// Hertz overlap for normal force F: d = (3 F / (4 E* sqrt(R*)))^(2/3).
inline double hertz_overlap(double force_n, double effective_youngs_pa, double effective_radius_m) {
  return std::pow(3.0 * force_n / (4.0 * effective_youngs_pa * std::sqrt(effective_radius_m)),
                  2.0 / 3.0);
}

inline CubicLattice cubic_lattice(const CubicLatticeSpec& spec) {
  CubicLattice lattice;
  Material plate = steel();
  plate.name = "plate";
  plate.conductivity_w_mk = spec.plate_conductivity;
  MaterialTable table;
  table.add(soil(spec.particle_conductivity, spec.heat_capacity));
  table.add(plate);
  table.set_pair(0, 0, {0.5, 0.5, 0.0});
  table.set_pair(0, 1, {0.5, 0.5, 0.0});
  lattice.materials = table;

  const double r = spec.radius_m;
  const PairConstants& pp = table.pair(0, 0);
  const PairConstants& pw = table.pair(0, 1);
  lattice.overlap_m = hertz_overlap(spec.contact_force_n, pp.effective_youngs_pa, 0.5 * r);
  lattice.wall_overlap_m = hertz_overlap(spec.contact_force_n, pw.effective_youngs_pa, r);
  lattice.spacing_m = 2.0 * r - lattice.overlap_m;
  lattice.contact_radius_m = std::sqrt(0.5 * r * lattice.overlap_m);
  lattice.wall_contact_radius_m = std::sqrt(r * lattice.wall_overlap_m);
  lattice.conductance_w_k = 2.0 * pp.conductivity_w_mk * lattice.contact_radius_m;
  lattice.wall_conductance_w_k = 2.0 * pw.conductivity_w_mk * lattice.wall_contact_radius_m;

  const double s = lattice.spacing_m;
  const double edge = r - lattice.wall_overlap_m;  // wall to the outer centres
  lattice.width_x_m = (spec.nx - 1) * s + 2.0 * edge;
  lattice.width_y_m = (spec.ny - 1) * s + 2.0 * edge;
  lattice.plate_distance_m = (spec.nz - 1) * s + 2.0 * edge;

  const auto plane = [](Vec3 point, Vec3 normal, std::optional<double> temperature) {
    Wall w;
    w.shape = WallShape::kPlane;
    w.point = point;
    w.normal = normal;
    w.material = 1;
    w.temperature = temperature;
    return w;
  };
  const double top = lattice.plate_distance_m;
  const std::optional<double> hot = spec.plates_conduct ? std::optional(spec.hot_k) : std::nullopt;
  const std::optional<double> cold =
      spec.plates_conduct ? std::optional(spec.cold_k) : std::nullopt;
  lattice.walls = {plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, hot),
                   plane({0.0, 0.0, top}, {0.0, 0.0, -1.0}, cold),
                   plane({0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, std::nullopt),
                   plane({lattice.width_x_m, 0.0, 0.0}, {-1.0, 0.0, 0.0}, std::nullopt),
                   plane({0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, std::nullopt),
                   plane({0.0, lattice.width_y_m, 0.0}, {0.0, -1.0, 0.0}, std::nullopt)};

  // Particles on a linear temperature profile between the plates.
  for (int k = 0; k < spec.nz; ++k)
    for (int j = 0; j < spec.ny; ++j)
      for (int i = 0; i < spec.nx; ++i) {
        const Vec3 x = {edge + i * s, edge + j * s, edge + k * s};
        const double t = spec.hot_k + (spec.cold_k - spec.hot_k) * x.z / top;
        lattice.particles.add(table, 0, r, x, t);
      }
  return lattice;
}

}  // namespace cryodrill::test
