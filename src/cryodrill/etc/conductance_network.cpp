#include "cryodrill/etc/conductance_network.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "cryodrill/contact/hertz_mindlin.hpp"
#include "cryodrill/contact/wall.hpp"
#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/thermal/contact_conduction.hpp"

namespace cryodrill {

namespace {

// The contact radius the engine's law gives at this overlap (a = sqrt(R* d));
// the kinematics are static, so only the geometry matters.
double contact_radius(const PairConstants& pair, const Vec3& normal, double overlap,
                      double effective_radius, double effective_mass) {
  ContactKinematics c;
  c.normal = normal;
  c.overlap = overlap;
  c.effective_radius = effective_radius;
  c.effective_mass = effective_mass;
  return hertz_mindlin(c, pair, Vec3{}, 0.0).contact_radius;
}

// Cosine tolerance for "parallel": 1e-6 rad.
constexpr double kParallelCosine = 1.0 - 0.5e-12;

bool parallel(const Vec3& a, const Vec3& b) {
  return std::abs(dot(a, b)) >= kParallelCosine;
}

bool perpendicular(const Vec3& a, const Vec3& b) {
  return std::abs(dot(a, b)) <= 1.0e-6;
}

// Any unit vector perpendicular to the unit vector `axis`.
Vec3 perpendicular_to(const Vec3& axis) {
  const Vec3 trial = std::abs(axis.x) < 0.9 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
  const Vec3 e = trial - dot(trial, axis) * axis;
  return (1.0 / norm(e)) * e;
}

}  // namespace

double ConductanceNetwork::coordination_number() const {
  return particles == 0
             ? 0.0
             : 2.0 * static_cast<double>(contacts.size()) / static_cast<double>(particles);
}

ConductanceNetwork conductance_network(const Simulation& sim, const std::vector<int>& walls) {
  const ParticleStore& p = sim.particles();
  const MaterialTable& materials = sim.materials();
  ConductanceNetwork network;
  network.particles = p.size();

  // Particle-particle contacts: every listed pair that overlaps (eq. 1). The
  // list's visit uses orphaned `omp for`; the one-thread region binds it
  // here, so that a caller's own parallel region (calibration.hpp runs tests
  // in parallel) cannot split the pairs among its threads.
#pragma omp parallel num_threads(1)
  sim.neighbors().for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t) {
    const Vec3 delta = p.position[i] - p.position[j];
    const double radius_sum = p.radius[i] + p.radius[j];
    const double distance2 = norm2(delta);
    if (distance2 >= radius_sum * radius_sum)
      return;
    const double distance = std::sqrt(distance2);
    const PairConstants& pair = materials.pair(p.material[i], p.material[j]);
    const double a = contact_radius(pair, (1.0 / distance) * delta, radius_sum - distance,
                                    p.radius[i] * p.radius[j] / radius_sum,
                                    p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]));
    network.contacts.push_back({i, j, contact_conductance(pair.conduction_w_mk(), a)});
  });

  // Particle-wall contacts with the walls asked for (eq. 2: the particle radius for R*).
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const int w : walls) {
      const Wall& wall = sim.walls().at(static_cast<std::size_t>(w));
      const WallTouch t = touch(wall, p.position[i], p.radius[i]);
      if (t.overlap <= 0.0)
        continue;
      const PairConstants& pair = materials.pair(p.material[i], wall.material);
      const double a = contact_radius(pair, t.normal, t.overlap, p.radius[i], p.mass[i]);
      network.wall_contacts.push_back(
          {static_cast<std::uint32_t>(i), w, contact_conductance(pair.conduction_w_mk(), a)});
    }
  return network;
}

Plates find_plates(const std::vector<Wall>& walls) {
  std::vector<int> planes;
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].temperature && walls[w].shape == WallShape::kPlane)
      planes.push_back(static_cast<int>(w));
  if (planes.size() != 2)
    throw std::invalid_argument(fmt::format(
        "a steady ETC test needs exactly two plane walls with a temperature_c (the hot and cold "
        "plates; every other wall adiabatic), found {}",
        planes.size()));
  const Wall& a = walls[planes[0]];
  const Wall& b = walls[planes[1]];
  if (!parallel(a.normal, b.normal) || dot(a.normal, b.normal) > 0.0)
    throw std::invalid_argument(
        "the two plates (plane walls with a temperature_c) must be parallel and face each other "
        "(opposite normals, both towards the bed)");
  const double distance = dot(b.point - a.point, a.normal);
  if (distance <= 0.0)
    throw std::invalid_argument(
        "the two plates face away from each other: each normal must point towards the bed");
  if (*a.temperature == *b.temperature)
    throw std::invalid_argument(fmt::format(
        "the two plates are at the same temperature ({:.2f} C): give them different temperature_c",
        *a.temperature - kCelsiusToKelvin));

  Plates plates;
  const bool a_hot = *a.temperature > *b.temperature;
  plates.hot = a_hot ? planes[0] : planes[1];
  plates.cold = a_hot ? planes[1] : planes[0];
  plates.normal = walls[plates.hot].normal;
  plates.distance_m = distance;
  return plates;
}

CrossSection cross_section(const Simulation& sim, const Vec3& axis) {
  const std::vector<Wall>& walls = sim.walls();
  const ParticleStore& p = sim.particles();

  // A cylinder wall along the axis (the smallest, if several).
  const Wall* cylinder = nullptr;
  for (const Wall& w : walls)
    if (w.shape == WallShape::kCylinder && parallel(axis, Vec3{0.0, 0.0, 1.0}) &&
        (!cylinder || w.radius < cylinder->radius))
      cylinder = &w;
  if (cylinder) {
    CrossSection s;
    s.area_m2 = std::numbers::pi * cylinder->radius * cylinder->radius;
    s.center = {cylinder->point.x, cylinder->point.y, 0.0};
    s.lateral_radius_m = cylinder->radius;
    s.source = "cylinder wall";
    return s;
  }

  // Two pairs of opposite planes parallel to the axis, perpendicular to each other.
  struct SidePair {
    Vec3 normal;
    double width = 0.0;
    double middle = 0.0;  // of the two planes, along `normal`
  };
  std::vector<SidePair> pairs;
  for (std::size_t u = 0; u < walls.size(); ++u)
    for (std::size_t v = u + 1; v < walls.size(); ++v) {
      const Wall& a = walls[u];
      const Wall& b = walls[v];
      if (a.shape != WallShape::kPlane || b.shape != WallShape::kPlane ||
          !perpendicular(a.normal, axis) || !parallel(a.normal, b.normal) ||
          dot(a.normal, b.normal) > 0.0)
        continue;
      const double width = dot(b.point - a.point, a.normal);
      if (width > 0.0)
        pairs.push_back({a.normal, width, dot(a.point, a.normal) + 0.5 * width});
    }
  for (std::size_t u = 0; u < pairs.size(); ++u)
    for (std::size_t v = u + 1; v < pairs.size(); ++v)
      if (perpendicular(pairs[u].normal, pairs[v].normal)) {
        CrossSection s;
        s.area_m2 = pairs[u].width * pairs[v].width;
        s.center = pairs[u].middle * pairs[u].normal + pairs[v].middle * pairs[v].normal;
        s.lateral_radius_m = 0.5 * std::min(pairs[u].width, pairs[v].width);
        s.source = "side walls";
        return s;
      }

  // The particles' bounding rectangle across the axis.
  const Vec3 e1 = perpendicular_to(axis);
  const Vec3 e2 = cross(axis, e1);
  double lo1 = std::numeric_limits<double>::max(), hi1 = -lo1, lo2 = lo1, hi2 = -lo1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double u1 = dot(p.position[i], e1), u2 = dot(p.position[i], e2);
    lo1 = std::min(lo1, u1 - p.radius[i]);
    hi1 = std::max(hi1, u1 + p.radius[i]);
    lo2 = std::min(lo2, u2 - p.radius[i]);
    hi2 = std::max(hi2, u2 + p.radius[i]);
  }
  CrossSection s;
  s.area_m2 = (hi1 - lo1) * (hi2 - lo2);
  s.center = 0.5 * (lo1 + hi1) * e1 + 0.5 * (lo2 + hi2) * e2;
  s.lateral_radius_m = 0.5 * std::min(hi1 - lo1, hi2 - lo2);
  s.source = "particles";
  return s;
}

double bed_length(const ParticleStore& particles, const Vec3& axis) {
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double u = dot(particles.position[i], axis);
    lo = std::min(lo, u - particles.radius[i]);
    hi = std::max(hi, u + particles.radius[i]);
  }
  return hi - lo;
}

double particle_volume(const ParticleStore& particles) {
  double volume = 0.0;
  for (const double r : particles.radius)
    volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return volume;
}

double mean_diameter(const ParticleStore& particles) {
  double sum = 0.0;
  for (const double r : particles.radius)
    sum += 2.0 * r;
  return particles.size() == 0 ? 0.0 : sum / static_cast<double>(particles.size());
}

}  // namespace cryodrill
