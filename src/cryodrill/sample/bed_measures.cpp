#include "cryodrill/sample/bed_measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cryodrill/sample/bed_geometry.hpp"

namespace cryodrill {

namespace {

// 4/3 E* sqrt(R*) overlap^(3/2).
double hertz_elastic_force(double effective_youngs_pa, double effective_radius, double overlap) {
  return 4.0 / 3.0 * effective_youngs_pa * std::sqrt(effective_radius) * overlap *
         std::sqrt(overlap);
}

// Particle-particle contacts, in the neighbour list's order: calls
// visit(i, j, overlap, elastic normal force).
template <class Visit>
void for_each_contact(const Simulation& sim, Visit&& visit) {
  const ParticleStore& p = sim.particles();
  sim.neighbors().for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t) {
    const double contact = p.radius[i] + p.radius[j];
    const double distance2 = norm2(p.position[i] - p.position[j]);
    if (distance2 >= contact * contact)
      return;
    const double overlap = contact - std::sqrt(distance2);
    const double effective_radius = p.radius[i] * p.radius[j] / contact;
    const double youngs = sim.materials().pair(p.material[i], p.material[j]).effective_youngs_pa;
    visit(i, j, overlap, hertz_elastic_force(youngs, effective_radius, overlap));
  });
}

// Mean |unbalanced force| over mean contact force, given the contact sum.
double unbalanced_ratio(const ParticleStore& p, const ZoneMembranes* membranes,
                        double contact_force, std::uint64_t contacts) {
  if (contacts == 0 || contact_force == 0.0)
    return std::numeric_limits<double>::infinity();
  double unbalanced = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    unbalanced += norm(membranes ? membranes->unbalanced_force(p, i) : p.force[i]);
  return (unbalanced / static_cast<double>(p.size())) /
         (contact_force / static_cast<double>(contacts));
}

}  // namespace

Vec3 ZoneMembranes::unbalanced_force(const ParticleStore& p, std::size_t i) const {
  const SampleZoneSettings& zone = sample->zones[(*zone_of_id)[p.id[i]]];
  const double rho = std::hypot(p.position[i].x, p.position[i].y);
  if (rho == 0.0)
    return p.force[i];
  const Vec3 radial = {p.position[i].x / rho, p.position[i].y / rho, 0.0};
  const double radial_force = dot(p.force[i], radial);
  const bool held_outside = rho >= zone.radius_max_m && radial_force > 0.0;
  const bool held_inside = rho <= zone.radius_min_m && radial_force < 0.0;
  return held_outside || held_inside ? p.force[i] - radial_force * radial : p.force[i];
}

double kinetic_energy_ratio(const Simulation& sim, double gravity_m_s2) {
  // Mean over particles of (m v^2 / 2) / (m g d) = v^2 / (4 g r).
  const ParticleStore& p = sim.particles();
  if (p.size() == 0 || !(gravity_m_s2 > 0.0))
    return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    sum += norm2(p.velocity[i]) / (4.0 * gravity_m_s2 * p.radius[i]);
  return sum / static_cast<double>(p.size());
}

double unbalanced_force_ratio(const Simulation& sim, const ZoneMembranes* membranes) {
  double contact_force = 0.0;
  std::uint64_t contacts = 0;
  for_each_contact(sim, [&](std::uint32_t, std::uint32_t, double, double force) {
    contact_force += force;
    ++contacts;
  });
  return unbalanced_ratio(sim.particles(), membranes, contact_force, contacts);
}

double wall_elastic_force(const Simulation& sim, std::size_t wall) {
  const ParticleStore& p = sim.particles();
  const Wall& w = sim.walls()[wall];
  double force = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const WallTouch t = touch(w, p.position[i], p.radius[i]);
    if (t.overlap <= 0.0)
      continue;
    const double youngs = sim.materials().pair(p.material[i], w.material).effective_youngs_pa;
    force += hertz_elastic_force(youngs, p.radius[i], t.overlap);
  }
  return force;
}

BedMeasures measure_bed(const Simulation& sim, const SampleSettings& sample,
                        const std::vector<int>& zone_of_id, double gravity_m_s2, bool membranes) {
  const ParticleStore& p = sim.particles();
  const std::size_t n = p.size();
  const double R = sample.container_radius_m;
  BedMeasures m;
  m.particles = n;
  m.zones.resize(sample.zones.size());

  // Counts, sizes and the totals.
  double mass = 0.0, volume = 0.0, largest = 0.0;
  std::vector<int> zone(n);
  for (std::size_t i = 0; i < n; ++i) {
    zone[i] = zone_of_id[p.id[i]];
    ZoneMeasures& z = m.zones[zone[i]];
    ++z.particles;
    const SampleZoneSettings& band = sample.zones[zone[i]];
    const double rho = std::hypot(p.position[i].x, p.position[i].y);
    if (rho > band.radius_max_m + p.radius[i] || rho < band.radius_min_m - p.radius[i])
      ++z.outside_band;
    z.mean_diameter_m += 2.0 * p.radius[i];
    mass += p.mass[i];
    volume += 4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i];
    largest = std::max(largest, 2.0 * p.radius[i]);
  }

  // The surface, the bulk density and the solid fractions.
  m.surface_height_m = surface_height(p.position, p.radius, R);
  const double bed_volume = std::numbers::pi * R * R * m.surface_height_m;
  m.bulk_density_kg_m3 = bed_volume > 0.0 ? mass / bed_volume : 0.0;
  m.solid_fraction = bed_volume > 0.0 ? volume / bed_volume : 0.0;
  const Band interior{0.0, R - 2.0 * largest, 2.0 * largest, m.surface_height_m - 2.0 * largest};
  m.solid_fraction_interior =
      band_solid_fraction(p.position, p.radius, interior, kSolidFractionProbes, sample.seed);
  for (std::size_t k = 0; k < sample.zones.size(); ++k) {
    const SampleZoneSettings& settings = sample.zones[k];
    const double scale = m.surface_height_m / sample.height_m;
    const Band band{settings.radius_min_m, std::min(settings.radius_max_m, R),
                    scale * (sample.height_m - settings.depth_max_m),
                    scale * (sample.height_m - settings.depth_min_m)};
    m.zones[k].solid_fraction =
        band_solid_fraction(p.position, p.radius, band, kSolidFractionProbes, sample.seed + 1 + k);
  }

  // Contacts: coordination, overlaps, the mean contact force.
  std::vector<int> contacts_of(n, 0);
  double contact_force = 0.0;
  m.max_overlap_ratio = 0.0;
  for_each_contact(sim, [&](std::uint32_t i, std::uint32_t j, double overlap, double force) {
    ++m.contacts;
    ++contacts_of[i];
    ++contacts_of[j];
    contact_force += force;
    m.max_overlap_ratio =
        std::max(m.max_overlap_ratio, overlap / std::min(p.radius[i], p.radius[j]));
  });
  for (std::size_t i = 0; i < n; ++i)
    for (const Wall& w : sim.walls()) {
      const WallTouch t = touch(w, p.position[i], p.radius[i]);
      if (t.overlap > 0.0) {
        ++m.wall_contacts;
        m.max_overlap_ratio = std::max(m.max_overlap_ratio, t.overlap / p.radius[i]);
      }
    }
  m.coordination_number = n > 0 ? 2.0 * static_cast<double>(m.contacts) / n : 0.0;
  for (std::size_t i = 0; i < n; ++i)
    m.zones[zone[i]].coordination_number += contacts_of[i];
  for (ZoneMeasures& z : m.zones) {
    if (z.particles == 0)
      continue;
    z.mean_diameter_m /= static_cast<double>(z.particles);
    z.coordination_number /= static_cast<double>(z.particles);
  }

  // Equilibrium.
  m.kinetic_energy_ratio = kinetic_energy_ratio(sim, gravity_m_s2);
  const ZoneMembranes held{&sample, &zone_of_id};
  m.unbalanced_force_ratio =
      unbalanced_ratio(p, membranes ? &held : nullptr, contact_force, m.contacts);
  return m;
}

}  // namespace cryodrill
