#include "cryodrill/etc/steady_etc.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace cryodrill {

namespace {

// Least-squares slope of y against x; NaN unless the x span at least `min_span`.
double fitted_slope(const std::vector<double>& x, const std::vector<double>& y, double min_span) {
  const std::size_t n = x.size();
  if (n < 2 ||
      *std::max_element(x.begin(), x.end()) - *std::min_element(x.begin(), x.end()) < min_span)
    return std::numeric_limits<double>::quiet_NaN();
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  return sxx > 0.0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

SteadyEtcSetup steady_etc_setup(const Simulation& sim) {
  SteadyEtcSetup setup;
  setup.plates = find_plates(sim.walls());
  setup.section = cross_section(sim, setup.plates.normal);
  setup.network = conductance_network(sim, {setup.plates.hot, setup.plates.cold});

  // Clusters of contacts; a cluster conducts when it touches a plate, and the
  // test needs one that touches both.
  const std::size_t n = sim.particles().size();
  ParticleClusters components(n);
  for (const NetworkContact& c : setup.network.contacts)
    components.join(c.i, c.j);
  std::vector<bool> touches_hot(n, false), touches_cold(n, false);
  for (const NetworkWallContact& c : setup.network.wall_contacts) {
    const std::size_t root = components.find(c.particle);
    (c.wall == setup.plates.hot ? touches_hot : touches_cold)[root] = true;
  }
  bool joined = false;
  setup.conducting.assign(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t root = components.find(i);
    setup.conducting[i] = touches_hot[root] || touches_cold[root];
    joined = joined || (touches_hot[root] && touches_cold[root]);
  }
  if (!joined)
    throw std::invalid_argument(
        "no chain of particle contacts joins the two plates: settle the bed between them first "
        "(cryodrill run or prepare), or move a plate onto the bed");
  return setup;
}

std::vector<double> steady_temperatures(const Simulation& sim, const SteadyEtcSetup& setup) {
  const std::size_t n = sim.particles().size();
  const double hot = *sim.walls()[setup.plates.hot].temperature;
  const double cold = *sim.walls()[setup.plates.cold].temperature;

  // Unknowns: the conducting particles, numbered in particle order.
  std::vector<int> unknown(n, -1);
  int count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (setup.conducting[i])
      unknown[i] = count++;

  // The conductance matrix (symmetric, positive definite: every cluster
  // touches a plate) and the plates' share on the right-hand side.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * setup.network.contacts.size() + setup.network.wall_contacts.size());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(count);
  for (const NetworkContact& c : setup.network.contacts) {
    const int a = unknown[c.i], b = unknown[c.j];
    if (a < 0)
      continue;  // both ends are in the same cluster
    const double h = c.conductance_w_k;
    entries.emplace_back(a, a, h);
    entries.emplace_back(b, b, h);
    entries.emplace_back(a, b, -h);
    entries.emplace_back(b, a, -h);
  }
  for (const NetworkWallContact& c : setup.network.wall_contacts) {
    const int a = unknown[c.particle];
    entries.emplace_back(a, a, c.conductance_w_k);
    rhs[a] += c.conductance_w_k * (c.wall == setup.plates.hot ? hot : cold);
  }
  Eigen::SparseMatrix<double> matrix(count, count);
  matrix.setFromTriplets(entries.begin(), entries.end());

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(matrix);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("steady ETC: the conductance matrix could not be factorised");
  const Eigen::VectorXd solution = solver.solve(rhs);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("steady ETC: the sparse solve failed");

  std::vector<double> temperature(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < n; ++i)
    if (unknown[i] >= 0)
      temperature[i] = solution[unknown[i]];
  return temperature;
}

EtcResult steady_etc_from_temperatures(const Simulation& sim, const SteadyEtcSetup& setup,
                                       const std::vector<double>& temperature_k,
                                       const SteadyEtcOptions& options) {
  const ParticleStore& p = sim.particles();
  const Wall& hot_plate = sim.walls()[setup.plates.hot];
  const Wall& cold_plate = sim.walls()[setup.plates.cold];
  const double hot = *hot_plate.temperature;
  const double cold = *cold_plate.temperature;
  const double length = setup.plates.distance_m;
  const double area = setup.section.area_m2;

  EtcResult r;
  r.method = EtcMethod::kSteady;
  r.particles = p.size();
  r.contacts = setup.network.contacts.size();
  r.conducting_particles =
      static_cast<std::size_t>(std::count(setup.conducting.begin(), setup.conducting.end(), true));
  r.plate_contacts = setup.network.wall_contacts.size();
  r.coordination_number = setup.network.coordination_number();
  r.cross_section_m2 = area;
  r.cross_section_source = setup.section.source;
  r.length_m = length;
  r.solid_fraction = particle_volume(p) / (area * length);
  r.hot_temperature_k = hot;
  r.cold_temperature_k = cold;

  // Heat into the bed at the hot plate and out of it at the cold plate.
  double q_hot = 0.0, q_cold = 0.0;
  for (const NetworkWallContact& c : setup.network.wall_contacts) {
    const double t = temperature_k[c.particle];
    if (c.wall == setup.plates.hot)
      q_hot += c.conductance_w_k * (hot - t);
    else
      q_cold += c.conductance_w_k * (t - cold);
  }
  const double q = 0.5 * (q_hot + q_cold);
  r.heat_flow_w = q;
  r.heat_flow_mismatch = std::abs(q_hot - q_cold) / std::abs(q);
  r.etc_w_mk = q * length / (area * (hot - cold));

  // The interior, one largest diameter clear of each plate, cut into slabs of
  // at least two mean diameters; in each, the gradient fitted to the
  // conducting particles' temperatures against their height above the hot plate.
  const double d_max = 2.0 * *std::max_element(p.radius.begin(), p.radius.end());
  const double d_mean = mean_diameter(p);
  const double interior_lo = d_max, interior_hi = length - d_max;
  const int slabs =
      std::clamp(static_cast<int>((interior_hi - interior_lo) / (2.0 * d_mean)), 0, options.slabs);
  std::vector<std::vector<double>> slab_z(slabs), slab_t(slabs);
  std::vector<double> all_z, all_t;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!setup.conducting[i])
      continue;
    const double z = dot(p.position[i] - hot_plate.point, setup.plates.normal);
    if (z < interior_lo || z >= interior_hi)
      continue;
    all_z.push_back(z);
    all_t.push_back(temperature_k[i]);
    if (slabs == 0)
      continue;
    const int s = std::min(
        slabs - 1, static_cast<int>((z - interior_lo) / (interior_hi - interior_lo) * slabs));
    slab_z[s].push_back(z);
    slab_t[s].push_back(temperature_k[i]);
  }
  const double bulk_gradient = fitted_slope(all_z, all_t, 0.5 * d_mean);
  r.bulk_etc_w_mk = std::isnan(bulk_gradient) ? 0.0 : q / (area * std::abs(bulk_gradient));
  for (int s = 0; s < slabs; ++s) {
    const double gradient = fitted_slope(slab_z[s], slab_t[s], 0.5 * d_mean);
    if (!std::isnan(gradient) && gradient != 0.0)
      r.slab_etc_w_mk.push_back(q / (area * std::abs(gradient)));
  }

  // Uncertainty: the standard error of the slabs' mean, with the plates'
  // mismatch (solver or time-stepping residual) in quadrature.
  double spread = 0.0;
  const std::size_t m = r.slab_etc_w_mk.size();
  if (m >= 2) {
    const double mean = std::accumulate(r.slab_etc_w_mk.begin(), r.slab_etc_w_mk.end(), 0.0) /
                        static_cast<double>(m);
    double variance = 0.0;
    for (const double k : r.slab_etc_w_mk)
      variance += (k - mean) * (k - mean);
    variance /= static_cast<double>(m - 1);
    spread = std::sqrt(variance / static_cast<double>(m));
  }
  const double residual = r.heat_flow_mismatch * r.etc_w_mk;
  r.etc_uncertainty_w_mk = std::sqrt(spread * spread + residual * residual);
  return r;
}

EtcResult steady_etc(const Simulation& sim, const SteadyEtcOptions& options) {
  const SteadyEtcSetup setup = steady_etc_setup(sim);
  return steady_etc_from_temperatures(sim, setup, steady_temperatures(sim, setup), options);
}

}  // namespace cryodrill
