// The thermal conductance network of a packing as it stands, and the geometry
// of a virtual ETC test (docs/etc.md).
//
// Design note. Once a bed is settled its contact network is fixed, so a
// virtual conductivity test is a linear problem on a graph: particles are
// nodes, contacts are edges with the conductances the engine's heat stage
// uses (paper eq. 1 between particles, eq. 2 at a wall, H = 2 k a with the
// Hertz contact radius at the current overlap). The network is rebuilt here
// from public state (positions, radii, the neighbour list's pairs, the pair
// table and the walls) with the engine's own contact law and conduction
// function, so it is the engine's network exactly, not a copy of it.
#pragma once

#include <cstdint>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

// A particle-particle contact: nodes i and j, conductance 2 k a, W/K.
struct NetworkContact {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  double conductance_w_k = 0.0;
};

// A particle-wall contact (eq. 2).
struct NetworkWallContact {
  std::uint32_t particle = 0;
  int wall = 0;  // index into Simulation::walls()
  double conductance_w_k = 0.0;
};

struct ConductanceNetwork {
  std::size_t particles = 0;
  std::vector<NetworkContact> contacts;           // every touching pair, in neighbour-list order
  std::vector<NetworkWallContact> wall_contacts;  // contacts with the walls asked for only

  // 2 x particle-particle contacts / particles (as sample/bed_measures.hpp).
  double coordination_number() const;
};

// The network of `sim` as its particles stand now. Pairs come from the
// neighbour list (valid for the current positions after construction or any
// step); wall contacts are evaluated for the walls in `walls` only (the
// others count as adiabatic), whether or not they carry a temperature.
ConductanceNetwork conductance_network(const Simulation& sim, const std::vector<int>& walls);

// Union-find over the particles: join(i, j) for each contact, then find(i)
// names the cluster of particles that chains of contacts link to i.
class ParticleClusters {
 public:
  explicit ParticleClusters(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
  }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i)
      i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

// The two plates of a steady test: the only two plane walls that carry a
// temperature, parallel and facing each other.
struct Plates {
  int hot = 0;              // wall index of the warmer plate (the first one if equal)
  int cold = 0;             // wall index of the other
  Vec3 normal;              // unit normal of the hot plate, towards the bed and the cold plate
  double distance_m = 0.0;  // L, between the two planes
};

// Throws std::invalid_argument naming what is wrong when the walls do not have
// exactly two temperature-carrying planes, parallel (within 1e-6 rad) and
// facing each other, at different temperatures.
Plates find_plates(const std::vector<Wall>& walls);

// The bed's cross-section perpendicular to `axis` (a unit vector), and where
// the axis of the bed runs. From the walls when they enclose the bed: a
// cylinder parallel to the axis (area pi R^2), or two pairs of opposite
// planes parallel to the axis (the rectangle between them); otherwise the
// bounding rectangle of the particles, spheres included, in two directions
// perpendicular to the axis.
struct CrossSection {
  double area_m2 = 0.0;
  Vec3 center;                    // m, a point on the bed's axis
  double lateral_radius_m = 0.0;  // m, from the axis to the nearest lateral boundary
  std::string source;             // "cylinder wall", "side walls" or "particles"
};

CrossSection cross_section(const Simulation& sim, const Vec3& axis);

// Extent of the bed along `axis` (unit), spheres included: max - min of x.axis -/+ r.
double bed_length(const ParticleStore& particles, const Vec3& axis);

// Total particle volume (spheres, overlaps not subtracted), m^3.
double particle_volume(const ParticleStore& particles);

// Mean particle diameter, m.
double mean_diameter(const ParticleStore& particles);

}  // namespace cryodrill
