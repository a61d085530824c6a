#include "cryodrill/particles/particle_store.hpp"

#include <numbers>

#include "cryodrill/materials/material_table.hpp"

namespace cryodrill {

void ParticleStore::add(const MaterialTable& materials, int material_index, double radius_m,
                        const Vec3& pos, double temperature_k, const Vec3& vel, const Vec3& omega) {
  double volume = 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
  double m = materials[material_index].density_kg_m3 * volume;
  id.push_back(static_cast<std::uint32_t>(size()));
  material.push_back(material_index);
  radius.push_back(radius_m);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * radius_m * radius_m));
  position.push_back(pos);
  velocity.push_back(vel);
  angular_velocity.push_back(omega);
  force.push_back({});
  torque.push_back({});
  temperature.push_back(temperature_k);
  heat_flow.push_back(0.0);
}

namespace {
template <class T>
void apply_order(std::vector<T>& field, const std::vector<std::uint32_t>& order) {
  std::vector<T> reordered(field.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    reordered[k] = field[order[k]];
  field.swap(reordered);
}
}  // namespace

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  apply_order(id, order);
  apply_order(material, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inv_mass, order);
  apply_order(inv_inertia, order);
  apply_order(position, order);
  apply_order(velocity, order);
  apply_order(angular_velocity, order);
  apply_order(force, order);
  apply_order(torque, order);
  apply_order(temperature, order);
  apply_order(heat_flow, order);
}

}  // namespace cryodrill
