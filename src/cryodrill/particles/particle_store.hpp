// ParticleStore: the state of every sphere, as a struct of arrays.
//
// Each field names its unit and the stage that writes it (see sim/stages.hpp
// for the stages). Constants of a particle's material live in MaterialTable, not
// here; mass and inertia are cached because every stage needs them.
#pragma once

#include <cstdint>
#include <vector>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

class MaterialTable;

struct ParticleStore {
  // Identity and constants, written when the particle is added.
  std::vector<std::uint32_t> id;       // input order, stable across reordering
  std::vector<std::int32_t> material;  // index into MaterialTable
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  std::vector<double> inv_mass;        // 1/kg
  std::vector<double> inv_inertia;     // 1/(kg m^2), solid sphere I = 2/5 m r^2

  // Kinematic state, written by the integrator.
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s

  // Accumulators, zeroed and summed by the contact stage.
  std::vector<Vec3> force;   // N
  std::vector<Vec3> torque;  // N m

  // Thermal state: temperature written by the heat integrator; heat_flow
  // accumulated by the conduction stage (W, positive into the particle).
  std::vector<double> temperature;  // K
  std::vector<double> heat_flow;    // W

  std::size_t size() const { return radius.size(); }

  // Appends one particle at rest; mass and inertia from the material density.
  void add(const MaterialTable& materials, int material_index, double radius_m, const Vec3& pos,
           double temperature_k, const Vec3& vel = {}, const Vec3& omega = {});

  // Reorders every field by `order` (new index k holds old index order[k]).
  void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace cryodrill
