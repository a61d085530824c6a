#include "cryodrill/sample/prepare.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "cryodrill/io/atomic_file.hpp"
#include "cryodrill/parallel.hpp"
#include "cryodrill/sample/bed_filling.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/scenario/build.hpp"
#include "cryodrill/sim/checkpoint.hpp"

namespace cryodrill {

namespace {

// Steps between equilibrium checks, and between piston-force evaluations.
constexpr int kCheckEvery = 200;
constexpr int kPistonEvery = 10;
// Wall-clock seconds between progress lines.
constexpr double kProgressEvery_s = 15.0;
// Settling counts as converged only once the kinetic energy ratio has risen
// above its threshold and fallen back (the deposited bed starts at rest), or,
// if it never rose, after kQuietSettle_s.
constexpr double kQuietSettle_s = 0.01;
// The piston starts kPistonGap smallest diameters above the highest particle
// and is parked kPistonPark largest diameters above the bed when not in use.
constexpr double kPistonGap = 0.25;
constexpr double kPistonPark = 20.0;
// The unloading piston retreats at piston_speed_m_s until the pressure on it
// has fallen to kPistonRelease of the pressure at the end of the hold, then
// leaves the bed at once.
constexpr double kPistonRelease = 0.05;
// A load that brings the piston below this fraction of the settled surface
// height has failed (the target is out of reach).
constexpr double kPistonLowest = 0.25;

// The piston is the preparation's third wall, after the floor and the cylinder.
constexpr std::size_t kPiston = 2;

Wall piston_wall(const SampleSettings& sample, const MaterialTable& materials, double height) {
  Wall piston;
  piston.shape = WallShape::kPlane;
  piston.point = {0.0, 0.0, height};
  piston.normal = {0.0, 0.0, -1.0};
  piston.material = materials.find(sample.compaction.piston_material);
  return piston;
}

// temperature_c, or the profile at height z (linear, constant beyond its ends), K.
double temperature_at(const SampleSettings& sample, double z) {
  const auto& profile = sample.temperature_profile_k;
  if (profile.empty())
    return sample.temperature_k;
  if (z <= profile.front().first)
    return profile.front().second;
  if (z >= profile.back().first)
    return profile.back().second;
  const auto upper = std::upper_bound(profile.begin(), profile.end(), z,
                                      [](double h, const auto& row) { return h < row.first; });
  const auto lower = upper - 1;
  const double f = (z - lower->first) / (upper->first - lower->first);
  return lower->second + f * (upper->second - lower->second);
}

double highest_top(const ParticleStore& p) {
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    top = std::max(top, p.position[i].z + p.radius[i]);
  return top;
}

// Removes wall `w` and its contact state from a snapshot.
void remove_wall(SimulationSnapshot& s, std::size_t w) {
  const std::size_t walls = s.walls.size();
  std::vector<Vec3> tangential;
  std::vector<double> contact_radius;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (std::size_t k = 0; k < walls; ++k) {
      if (k == w)
        continue;
      tangential.push_back(s.wall_contacts.tangential[i * walls + k]);
      contact_radius.push_back(s.wall_contacts.contact_radius[i * walls + k]);
    }
  s.walls.erase(s.walls.begin() + static_cast<std::ptrdiff_t>(w));
  s.wall_contacts.tangential = std::move(tangential);
  s.wall_contacts.contact_radius = std::move(contact_radius);
}

// Progress lines; due() once kProgressEvery_s have passed since the last.
class Progress {
 public:
  explicit Progress(std::ostream* out) : out_(out), last_(omp_get_wtime()) {}
  bool due() const { return out_ != nullptr && omp_get_wtime() - last_ >= kProgressEvery_s; }
  void line(const std::string& text) {
    if (out_ == nullptr)
      return;
    *out_ << "  " << text << "\n" << std::flush;
    last_ = omp_get_wtime();
  }

 private:
  std::ostream* out_;
  double last_;
};

// The zone membranes: a particle whose centre has left its zone's band of
// radii and still moves away from it has its radial velocity reflected. A
// sleeve without thickness or friction, for the preparation only: without
// it the 1 mm spheres of the paper's core trickle into the voids of the
// 3.6 mm periphery (their size ratio, 0.28, is above the 0.155 below which
// small spheres pass the constrictions of a dense packing of large ones).
void confine_zones(Simulation& sim, const SampleSettings& sample,
                   const std::vector<int>& zone_of_id) {
  ParticleStore& p = sim.mutable_particles();
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    const SampleZoneSettings& zone = sample.zones[zone_of_id[p.id[i]]];
    const double rho = std::hypot(p.position[i].x, p.position[i].y);
    if (rho == 0.0)
      continue;
    const Vec3 radial = {p.position[i].x / rho, p.position[i].y / rho, 0.0};
    const double speed = dot(p.velocity[i], radial);
    const bool outward = rho > zone.radius_max_m && speed > 0.0;
    const bool inward = rho < zone.radius_min_m && speed < 0.0;
    if (outward || inward)
      p.velocity[i] -= (2.0 * speed) * radial;
  }
}

// Local non-viscous damping (Cundall 1987, the default of Itasca's PFC):
// each velocity component loses alpha |F_k| dt / m per step, never changing
// its sign (and each angular velocity component alpha |T_k| dt / I). It
// opposes accelerations, not steady motion, so the piston still drives the
// bed while oscillations die within a few periods. Applied as a velocity
// change after each step, since the engine has no hook for extra forces.
void apply_local_damping(Simulation& sim, double alpha) {
  ParticleStore& p = sim.mutable_particles();
  const std::size_t n = p.size();
  const double dt = sim.time_step();
  const auto damp = [](double& v, double decrement) {
    v = v > 0.0 ? std::max(0.0, v - decrement) : std::min(0.0, v + decrement);
  };
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    const double linear = alpha * dt * p.inv_mass[i];
    const double angular = alpha * dt * p.inv_inertia[i];
    damp(p.velocity[i].x, linear * std::abs(p.force[i].x));
    damp(p.velocity[i].y, linear * std::abs(p.force[i].y));
    damp(p.velocity[i].z, linear * std::abs(p.force[i].z));
    damp(p.angular_velocity[i].x, angular * std::abs(p.torque[i].x));
    damp(p.angular_velocity[i].y, angular * std::abs(p.torque[i].y));
    damp(p.angular_velocity[i].z, angular * std::abs(p.torque[i].z));
  }
}

void add_stage_seconds(SampleReport& report, const Simulation& sim) {
  for (std::size_t k = 0; k < report.stage_seconds.size(); ++k)
    report.stage_seconds[k] += sim.stage_seconds()[k];
}

}  // namespace

std::vector<WallSettings> container_wall_settings(const SampleSettings& sample) {
  WallSettings floor;
  floor.type = WallType::kPlane;
  floor.point_m = {0.0, 0.0, 0.0};
  floor.normal = {0.0, 0.0, 1.0};
  floor.material = sample.wall_material;
  WallSettings cylinder;
  cylinder.type = WallType::kCylinder;
  cylinder.center_x_m = 0.0;
  cylinder.center_y_m = 0.0;
  cylinder.radius_m = sample.container_radius_m;
  cylinder.material = sample.wall_material;
  return {floor, cylinder};
}

PreparedSample prepare_sample(const Scenario& scenario, const PrepareOptions& options) {
  if (!scenario.sample || !scenario.sample->from.empty())
    throw std::invalid_argument(fmt::format(
        "{}: prepare needs a [sample] to generate (not [sample] from)", scenario.source.string()));
  const SampleSettings& sample = *scenario.sample;
  const CompactionSettings& compaction = sample.compaction;
  const double gravity = norm(scenario.simulation.gravity_m_s2);
  if (!(gravity > 0.0))
    throw SampleError("simulation.gravity_m_s2: a sample settles under gravity, which is zero");
  const double start = omp_get_wtime();
  PreparedSample out;
  SampleReport& report = out.report;
  Progress progress(options.progress);

  // Fill: spheres without overlaps, deposited.
  FilledBed bed = fill_sample(sample);
  report.column_height_m = bed.column_height_m;
  report.inserted_solid_fraction = bed.inserted_solid_fraction;
  report.deposited_solid_fraction = bed.deposited_solid_fraction;
  report.filled_max_overlap_ratio =
      max_overlap_ratio(bed.position, bed.radius, sample.container_radius_m);
  report.fill_wall_s = omp_get_wtime() - start;
  progress.line(fmt::format(
      "filled {} particles in {:.1f} s: insertion column {:.1f} mm at solid fraction {:.3f}, "
      "deposited to {:.3f}",
      bed.position.size(), report.fill_wall_s, 1e3 * bed.column_height_m,
      bed.inserted_solid_fraction, bed.deposited_solid_fraction));

  // The particles, ids in filling order, and their zone and ice content.
  MaterialTable materials = build_material_table(scenario);
  ParticleStore store;
  std::vector<int> zone_of_id;
  for (std::size_t i = 0; i < bed.position.size(); ++i) {
    const SampleZoneSettings& zone = sample.zones[bed.zone[i]];
    store.add(materials, materials.find(zone.material), bed.radius[i], bed.position[i],
              temperature_at(sample, bed.position[i].z));
    zone_of_id.push_back(bed.zone[i]);
    out.particle_data.id.push_back(static_cast<std::uint32_t>(i));
    out.particle_data.zone.push_back(bed.zone[i]);
    out.particle_data.material.push_back(zone.material);
    out.particle_data.ice_wt_pct.push_back(zone.ice_wt_pct);
  }
  double mass = 0.0, smallest = 2.0 * store.radius.front(), largest = 0.0;
  for (std::size_t i = 0; i < store.size(); ++i) {
    mass += store.mass[i];
    smallest = std::min(smallest, 2.0 * store.radius[i]);
    largest = std::max(largest, 2.0 * store.radius[i]);
  }
  const double area = std::numbers::pi * sample.container_radius_m * sample.container_radius_m;

  // A step of the preparation: the engine's, then the local damping and the
  // zone membranes while they are on.
  bool membranes = sample.confine_zones;
  bool damping = sample.local_damping > 0.0;
  const auto step = [&](Simulation& simulation) {
    simulation.step();
    if (damping)
      apply_local_damping(simulation, sample.local_damping);
    if (membranes)
      confine_zones(simulation, sample, zone_of_id);
  };

  // Settle in the container, the piston parked above.
  std::vector<Wall> walls = build_walls(container_wall_settings(sample), materials);
  walls.push_back(piston_wall(sample, materials, highest_top(store) + kPistonPark * largest));
  // Sleeping is an acceleration of drilling runs: the preparation moves every
  // particle (and the sample cache's hash leaves [simulation.sleep] out).
  SimulationConfig config = simulation_config(scenario);
  config.sleep = SleepSettings{};
  if (sample.rayleigh_fraction)
    config.rayleigh_fraction = *sample.rayleigh_fraction;
  Simulation sim(materials, std::move(store), walls, config);
  report.time_step_s = sim.time_step();
  report.threads = omp_get_max_threads();
  const double settle_start = omp_get_wtime();
  double peak_ratio = 0.0;
  while (sim.time() < sample.settle_max_s) {
    for (int k = 0; k < kCheckEvery; ++k)
      step(sim);
    const double ratio = kinetic_energy_ratio(sim, gravity);
    peak_ratio = std::max(peak_ratio, ratio);
    if (progress.due())
      progress.line(fmt::format(
          "settling: t = {:.4f} s, kinetic energy ratio {:.2e} (until < {:.1e}), {:.3g} "
          "particle-steps/s",
          sim.time(), ratio, sample.settle_energy_ratio,
          sim.step_count() * sim.particles().size() / (omp_get_wtime() - settle_start)));
    const bool rose = peak_ratio > sample.settle_energy_ratio || sim.time() >= kQuietSettle_s;
    if (rose && ratio < sample.settle_energy_ratio) {
      report.settle_converged = true;
      break;
    }
  }
  report.settle_s = sim.time();
  report.settle_wall_s = omp_get_wtime() - settle_start;
  double measure_start = omp_get_wtime();
  report.settled = measure_bed(sim, sample, zone_of_id, gravity, membranes);
  report.measure_wall_s += omp_get_wtime() - measure_start;
  progress.line(fmt::format(
      "settled{} in {:.4f} s (simulated, {:.0f} s wall): surface {:.2f} mm, solid fraction {:.4f}",
      report.settle_converged ? "" : " (NOT converged: settle_max_s reached)", report.settle_s,
      report.settle_wall_s, 1e3 * report.settled.surface_height_m, report.settled.solid_fraction));

  // Compaction: load, hold, unload, `cycles` times. The membranes are off
  // from here: the small particles that can enter the voids of a coarser
  // zone next to theirs do so while the bed is pressed.
  membranes = false;
  const double compaction_start = omp_get_wtime();
  const double compaction_t0 = sim.time();
  Wall& piston = sim.mutable_walls()[kPiston];
  piston.point.z = highest_top(sim.particles()) + kPistonGap * smallest;
  const double speed = compaction.piston_speed_m_s;
  const double target_height = compaction.target == CompactionTarget::kBulkDensity
                                   ? mass / (compaction.bulk_density_kg_m3 * area)
                                   : 0.0;
  for (int cycle = 1; cycle <= compaction.cycles; ++cycle) {
    enum class Phase { kLoad, kHold, kUnload } phase = Phase::kLoad;
    CompactionCycle record;
    const double cycle_t0 = sim.time();
    double hold_end = 0.0;
    double pressure = 0.0;
    double release_pressure = 0.0;
    for (std::uint64_t k = 0;; ++k) {
      if (k % kPistonEvery == 0) {
        pressure = wall_elastic_force(sim, kPiston) / area;
        record.peak_pressure_pa = std::max(record.peak_pressure_pa, pressure);
      }
      if (phase == Phase::kLoad) {
        const bool reached = compaction.target == CompactionTarget::kPressure
                                 ? pressure >= compaction.pressure_pa
                                 : piston.point.z <= target_height;
        record.capped = pressure >= compaction.max_pressure_pa;
        if (reached || record.capped) {
          phase = Phase::kHold;
          hold_end = sim.time() + compaction.hold_s;
        } else if (piston.point.z < kPistonLowest * report.settled.surface_height_m) {
          throw SampleError(fmt::format(
              "sample.compaction: the piston came down to {:.1f} mm without reaching its target",
              1e3 * piston.point.z));
        }
      }
      if (phase == Phase::kHold && sim.time() >= hold_end) {
        record.piston_height_m = piston.point.z;
        record.bulk_density_kg_m3 = mass / (area * piston.point.z);
        release_pressure = kPistonRelease * pressure;
        phase = Phase::kUnload;
      }
      if (phase == Phase::kUnload && k % kPistonEvery == 0 && pressure <= release_pressure)
        break;

      // The piston's velocity for this step; the engine moves no wall itself.
      double velocity = 0.0;
      if (phase == Phase::kLoad) {
        velocity = -speed;
      } else if (phase == Phase::kHold && compaction.target == CompactionTarget::kPressure &&
                 !record.capped) {
        velocity = -speed * std::clamp(1.0 - pressure / compaction.pressure_pa, -1.0, 1.0);
      } else if (phase == Phase::kUnload) {
        velocity = cycle == compaction.cycles ? compaction.unload_speed_m_s : speed;
      }
      piston.velocity = {0.0, 0.0, velocity};
      piston.point.z += velocity * sim.time_step();
      step(sim);
      if (progress.due())
        progress.line(
            fmt::format("compaction cycle {}/{}: t = {:.4f} s, piston at {:.2f} mm, "
                        "pressure {:.3g} Pa",
                        cycle, compaction.cycles, sim.time(), 1e3 * piston.point.z, pressure));
    }
    // Release: the piston leaves at once, so that its contact dashpots (the
    // engine does not clip the normal force at zero) do not drag the top
    // particles up as it retreats; it waits just above the bed.
    piston.velocity = {};
    piston.point.z = highest_top(sim.particles()) + kPistonGap * smallest;
    record.duration_s = sim.time() - cycle_t0;
    report.cycles.push_back(record);
    progress.line(fmt::format(
        "compaction cycle {}/{}: peak {:.3g} Pa{}, bulk density under the piston {:.1f} kg/m3, "
        "{:.4f} s simulated",
        cycle, compaction.cycles, record.peak_pressure_pa,
        record.capped ? " (capped at max_pressure_pa)" : "", record.bulk_density_kg_m3,
        record.duration_s));
  }
  report.compaction_s = sim.time() - compaction_t0;
  report.compaction_wall_s = omp_get_wtime() - compaction_start;

  // Remove the piston: carry the state into a simulation without it.
  piston.point.z = highest_top(sim.particles()) + kPistonPark * largest;
  add_stage_seconds(report, sim);
  SimulationSnapshot state = sim.snapshot();
  remove_wall(state, kPiston);
  walls.pop_back();
  Simulation relaxed(materials, state.particles, walls, config);
  relaxed.restore(std::move(state));

  // Relax to static equilibrium as a run will see the bed: without
  // membranes and without local damping (which slows what still creeps).
  damping = false;
  const double relax_start = omp_get_wtime();
  const double relax_t0 = relaxed.time();
  while (relaxed.time() - relax_t0 < sample.relax_max_s) {
    for (int k = 0; k < kCheckEvery; ++k)
      step(relaxed);
    const double energy = kinetic_energy_ratio(relaxed, gravity);
    if (progress.due())
      progress.line(
          fmt::format("relaxing: t = {:.4f} s, kinetic energy ratio {:.2e} (until < "
                      "{:.1e}), unbalanced force ratio {:.2e} (until < {:.1e})",
                      relaxed.time() - relax_t0, energy, sample.settle_energy_ratio,
                      unbalanced_force_ratio(relaxed, nullptr), sample.settle_force_ratio));
    if (relaxed.time() - relax_t0 < sample.relax_min_s || energy >= sample.settle_energy_ratio)
      continue;
    if (unbalanced_force_ratio(relaxed, nullptr) < sample.settle_force_ratio) {
      report.relax_converged = true;
      break;
    }
  }
  report.relax_s = relaxed.time() - relax_t0;
  report.relax_wall_s = omp_get_wtime() - relax_start;
  add_stage_seconds(report, relaxed);
  report.steps = relaxed.step_count();

  // Finish: measure, then set the bed at rest (what moves is below the
  // thresholds) with the initial temperatures at the final heights, at time 0.
  measure_start = omp_get_wtime();
  report.prepared = measure_bed(relaxed, sample, zone_of_id, gravity, false);
  report.measure_wall_s += omp_get_wtime() - measure_start;
  ParticleStore& particles = relaxed.mutable_particles();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.temperature[i] = temperature_at(sample, particles.position[i].z);
    particles.velocity[i] = {};
    particles.angular_velocity[i] = {};
  }
  out.snapshot = relaxed.snapshot();
  out.snapshot.counters.time_s = 0.0;
  out.snapshot.counters.step_count = 0;
  out.snapshot.heat.steps_since_heat = 0;
  out.snapshot.heat.wall_heat_j = 0.0;

  // The mechanics a run must share to start from this sample.
  std::vector<std::string> names;
  for (const SampleZoneSettings& zone : sample.zones)
    names.push_back(zone.material);
  report.hashed_settings = sample_mechanics_toml(scenario, names);
  report.settings_hash = settings_hash(report.hashed_settings);
  report.wall_time_s = omp_get_wtime() - start;
  progress.line(fmt::format("relaxed{} in {:.4f} s (simulated); prepared in {:.0f} s wall",
                            report.relax_converged ? "" : " (NOT converged: relax_max_s reached)",
                            report.relax_s, report.wall_time_s));
  return out;
}

std::string sample_report_json(const PreparedSample& sample, const Scenario& scenario) {
  const SampleSettings& settings = *scenario.sample;
  const SampleReport& r = sample.report;
  using nlohmann::json;
  const auto bed_json = [&](const BedMeasures& m) {
    json zones = json::array();
    for (std::size_t k = 0; k < m.zones.size(); ++k) {
      const ZoneMeasures& z = m.zones[k];
      zones.push_back({{"name", settings.zones[k].name},
                       {"material", settings.zones[k].material},
                       {"particles", z.particles},
                       {"mean_diameter_mm", 1e3 * z.mean_diameter_m},
                       {"solid_fraction", z.solid_fraction},
                       {"coordination_number", z.coordination_number},
                       {"outside_band", z.outside_band},
                       {"ice_wt_pct", settings.zones[k].ice_wt_pct}});
    }
    return json{{"particles", m.particles},
                {"surface_height_mm", 1e3 * m.surface_height_m},
                {"bulk_density_kg_m3", m.bulk_density_kg_m3},
                {"solid_fraction", m.solid_fraction},
                {"solid_fraction_interior", m.solid_fraction_interior},
                {"coordination_number", m.coordination_number},
                {"contacts", m.contacts},
                {"wall_contacts", m.wall_contacts},
                {"max_overlap_ratio", m.max_overlap_ratio},
                {"kinetic_energy_ratio", m.kinetic_energy_ratio},
                {"unbalanced_force_ratio", m.unbalanced_force_ratio},
                {"zones", zones}};
  };

  // The prepared bed's measures at the top level, then the details.
  json j = bed_json(r.prepared);
  j["wall_time_s"] = r.wall_time_s;
  j["threads"] = r.threads;
  j["time_step_s"] = r.time_step_s;
  j["steps"] = r.steps;
  j["settings_hash"] = fmt::format("{:016x}", r.settings_hash);
  j["hashed_settings"] = r.hashed_settings;
  j["thresholds"] = {{"settle_energy_ratio", settings.settle_energy_ratio},
                     {"settle_force_ratio", settings.settle_force_ratio},
                     {"kinetic_energy_ratio_definition", "kinetic energy / sum(m g d)"},
                     {"unbalanced_force_ratio_definition",
                      "mean |net force| / mean elastic normal contact force"}};
  j["filling"] = {{"column_height_mm", 1e3 * r.column_height_m},
                  {"inserted_solid_fraction", r.inserted_solid_fraction},
                  {"deposited_solid_fraction", r.deposited_solid_fraction},
                  {"max_overlap_ratio", r.filled_max_overlap_ratio},
                  {"wall_time_s", r.fill_wall_s}};
  j["settling"] = bed_json(r.settled);
  j["settling"]["converged"] = r.settle_converged;
  j["settling"]["simulated_s"] = r.settle_s;
  j["settling"]["wall_time_s"] = r.settle_wall_s;
  json cycles = json::array();
  for (const CompactionCycle& c : r.cycles)
    cycles.push_back({{"peak_pressure_pa", c.peak_pressure_pa},
                      {"piston_height_mm", 1e3 * c.piston_height_m},
                      {"bulk_density_under_piston_kg_m3", c.bulk_density_kg_m3},
                      {"simulated_s", c.duration_s},
                      {"capped", c.capped}});
  j["compaction"] = {
      {"cycles", cycles}, {"simulated_s", r.compaction_s}, {"wall_time_s", r.compaction_wall_s}};
  j["relaxation"] = {{"converged", r.relax_converged},
                     {"simulated_s", r.relax_s},
                     {"wall_time_s", r.relax_wall_s}};
  j["measure_wall_time_s"] = r.measure_wall_s;
  json stages;
  for (std::size_t k = 0; k < r.stage_seconds.size(); ++k)
    stages[stage_name(static_cast<Stage>(k))] = r.stage_seconds[k];
  j["stage_wall_time_s"] = stages;
  return j.dump(2) + "\n";
}

std::string sample_report_summary(const PreparedSample& sample, const Scenario& scenario) {
  const SampleSettings& settings = *scenario.sample;
  const SampleReport& r = sample.report;
  const BedMeasures& m = r.prepared;
  std::string text = fmt::format(
      "prepared sample: {} particles, surface at {:.2f} mm\n"
      "  bulk density {:.1f} kg/m3 (settled {:.1f}), solid fraction {:.4f} (interior {:.4f}, "
      "settled {:.4f})\n"
      "  coordination number {:.2f}, max overlap / radius {:.2e}\n"
      "  kinetic energy ratio {:.2e}, unbalanced force ratio {:.2e}{}\n",
      m.particles, 1e3 * m.surface_height_m, m.bulk_density_kg_m3, r.settled.bulk_density_kg_m3,
      m.solid_fraction, m.solid_fraction_interior, r.settled.solid_fraction, m.coordination_number,
      m.max_overlap_ratio, m.kinetic_energy_ratio, m.unbalanced_force_ratio,
      r.relax_converged ? "" : " (relaxation NOT converged)");
  for (std::size_t k = 0; k < m.zones.size(); ++k)
    text += fmt::format(
        "  zone {}: {} particles of {:.2f} mm, solid fraction {:.4f}, coordination {:.2f}, {} "
        "outside its band\n",
        settings.zones[k].name, m.zones[k].particles, 1e3 * m.zones[k].mean_diameter_m,
        m.zones[k].solid_fraction, m.zones[k].coordination_number, m.zones[k].outside_band);
  text += fmt::format(
      "  wall time {:.1f} s on {} threads (fill {:.1f}, settle {:.1f}, compaction {:.1f}, relax "
      "{:.1f}, measures {:.1f}); {} steps of {:.3g} s\n",
      r.wall_time_s, r.threads, r.fill_wall_s, r.settle_wall_s, r.compaction_wall_s, r.relax_wall_s,
      r.measure_wall_s, r.steps, r.time_step_s);
  return text;
}

void write_prepared_sample(const std::filesystem::path& checkpoint, const PreparedSample& sample,
                           const Scenario& scenario) {
  if (checkpoint.has_parent_path())
    std::filesystem::create_directories(checkpoint.parent_path());
  CheckpointHeader header;
  header.settings_hash = sample.report.settings_hash;
  header.label = "prepare";
  write_checkpoint(checkpoint, header, sample.snapshot);
  write_sample_particles(sample_particles_path(checkpoint), sample.particle_data);
  write_file_atomically(checkpoint.parent_path() / "sample_report.json",
                        sample_report_json(sample, scenario));
}

}  // namespace cryodrill
