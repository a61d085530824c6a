// What the benchmark programs share: option parsing, the settled bed (equal
// 1 mm soil spheres inserted at random in a steel cylinder on a floor held at
// -196 C, settled under gravity with all threads) and the lines that describe
// it. Every result line is `name key=value ...`, so that a script can grep it.
#pragma once

#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cryodrill/contact/wall.hpp"
#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/particles/random_insertion.hpp"
#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill::bench {

constexpr double kDiameterM = 1.0e-3;
constexpr double kCylinderRadiusM = 0.035;
constexpr double kRegionRadiusM = 0.0345;  // the insertion region inside it
constexpr double kRegionBottomM = 0.0005;
// Solid fraction of the insertion region: random sequential insertion reaches
// ~0.38 at best, so 0.32 fills quickly.
constexpr double kInsertionSolidFraction = 0.32;
constexpr double kFloorTemperatureK = -196.0 + kCelsiusToKelvin;
constexpr double kInitialTemperatureK = -150.0 + kCelsiusToKelvin;
constexpr std::uint64_t kSeed = 1;
// Settled when the mean kinetic energy per particle is below this fraction of m g d.
constexpr double kSettledEnergyFraction = 1.0e-3;
constexpr int kSettleCheckEvery = 100;    // steps between kinetic-energy checks
constexpr int kSettleReportEvery = 5000;  // steps between progress lines

struct Bed {
  MaterialTable materials;
  std::vector<Wall> walls;
  ParticleStore particles;
  double region_top_m = 0.0;
};

inline int parse_int(std::string_view key, const std::string& text, int min_value) {
  std::size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < min_value)
    throw std::invalid_argument(
        fmt::format("{} expects an integer >= {}, got \"{}\"", key, min_value, text));
  return value;
}

inline double parse_positive_double(std::string_view key, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value > 0.0))
    throw std::invalid_argument(fmt::format("{} expects a number > 0, got \"{}\"", key, text));
  return value;
}

// "1,2,4" -> {1, 2, 4}; throws on an empty list or a bad entry.
inline std::vector<int> parse_threads_list(std::string_view key, const std::string& text) {
  std::vector<int> threads;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');)
    threads.push_back(parse_int(key, item, 1));
  if (threads.empty())
    throw std::invalid_argument(fmt::format("{} needs at least one thread count", key));
  return threads;
}

// Soil spheres in a steel cylinder of `cylinder_radius_m` on a cold steel
// floor, inserted at random in a region of `region_radius_m` tall enough for
// the requested solid fraction.
inline Bed make_bed(int count, double cylinder_radius_m = kCylinderRadiusM,
                    double region_radius_m = kRegionRadiusM) {
  Bed bed;

  // Materials and the two interactions.
  Material soil;
  soil.name = "soil";
  soil.density_kg_m3 = 3000.0;
  soil.shear_modulus_pa = 4.0e7;
  soil.poisson_ratio = 0.25;
  soil.conductivity_w_mk = 2.1;
  soil.heat_capacity.constant_j_kgk = 200.0;
  Material steel;
  steel.name = "steel";
  steel.density_kg_m3 = 7850.0;
  steel.shear_modulus_pa = 8.0e10;
  steel.poisson_ratio = 0.25;
  steel.conductivity_w_mk = 12.7;
  steel.heat_capacity.constant_j_kgk = 376.0;
  const int soil_index = bed.materials.add(soil);
  const int steel_index = bed.materials.add(steel);
  bed.materials.set_pair(soil_index, soil_index, PairProperties{0.48, 0.5, 0.0});
  bed.materials.set_pair(soil_index, steel_index, PairProperties{0.5, 0.5, 0.0});

  // Walls: the cold floor and the adiabatic cylinder.
  Wall floor;
  floor.shape = WallShape::kPlane;
  floor.point = {0.0, 0.0, 0.0};
  floor.normal = {0.0, 0.0, 1.0};
  floor.material = steel_index;
  floor.temperature = kFloorTemperatureK;
  Wall cylinder;
  cylinder.shape = WallShape::kCylinder;
  cylinder.point = {0.0, 0.0, 0.0};
  cylinder.radius = cylinder_radius_m;
  cylinder.material = steel_index;
  bed.walls = {floor, cylinder};

  // Insertion region: height = particle volume / (solid fraction x area), plus
  // one diameter, since centres keep one radius from the top and the bottom
  // (without it a thin bed of a few thousand particles does not fit).
  const double radius = 0.5 * kDiameterM;
  const double particle_volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double area = std::numbers::pi * region_radius_m * region_radius_m;
  const double height = count * particle_volume / (kInsertionSolidFraction * area) + kDiameterM;
  RegionSettings region;
  region.type = RegionType::kCylinder;
  region.radius_m = region_radius_m;
  region.min_m = {0.0, 0.0, kRegionBottomM};
  region.max_m = {0.0, 0.0, kRegionBottomM + height};
  bed.region_top_m = region.max_m.z;

  for (const Vec3& x : insert_spheres(region, count, radius, kSeed))
    bed.particles.add(bed.materials, soil_index, radius, x, kInitialTemperatureK);
  return bed;
}

// Translational plus rotational kinetic energy, summed in particle order.
inline double kinetic_energy_j(const ParticleStore& p) {
  double energy = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    energy += 0.5 * p.mass[i] * norm2(p.velocity[i]) +
              0.5 / p.inv_inertia[i] * norm2(p.angular_velocity[i]);
  return energy;
}

// Particle-particle contacts (pairs with a conductance) and particle-wall contacts.
struct ContactCounts {
  std::uint64_t particle_pairs = 0;
  std::uint64_t wall = 0;
  double per_particle = 0.0;  // coordination: each pair counts for both particles
};

inline ContactCounts count_contacts(const Simulation& sim) {
  ContactCounts counts;
  for (double a : sim.neighbors().contact_radius)
    counts.particle_pairs += a > 0.0 ? 1 : 0;
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const Wall& wall : sim.walls())
      counts.wall += touch(wall, p.position[i], p.radius[i]).overlap > 0.0 ? 1 : 0;
  counts.per_particle =
      static_cast<double>(2 * counts.particle_pairs + counts.wall) / static_cast<double>(p.size());
  return counts;
}

// Where the bed is: a quick check that nothing escaped or blew up.
inline void print_bed_state(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  double max_speed = 0.0, min_z = std::numeric_limits<double>::max(), max_top = -min_z;
  double max_axis_distance = 0.0, min_t = min_z, max_t = -min_z;
  std::size_t non_finite = 0, fastest = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if (!std::isfinite(x.x + x.y + x.z + norm2(p.velocity[i]) + p.temperature[i]))
      ++non_finite;
    if (norm(p.velocity[i]) > max_speed) {
      max_speed = norm(p.velocity[i]);
      fastest = i;
    }
    min_z = std::min(min_z, x.z - p.radius[i]);
    max_top = std::max(max_top, x.z + p.radius[i]);
    max_axis_distance = std::max(max_axis_distance, std::hypot(x.x, x.y) + p.radius[i]);
    min_t = std::min(min_t, p.temperature[i]);
    max_t = std::max(max_t, p.temperature[i]);
  }
  const Diagnostics d = sim.diagnostics();
  fmt::print(
      "bed time_s={:.6f} max_speed_m_s={:.4e} lowest_bottom_m={:.4e} top_m={:.5f} "
      "max_outer_radius_m={:.5f} mean_t_k={:.4f} min_t_k={:.4f} max_t_k={:.4f} "
      "wall_heat_j={:.4e} non_finite={} fastest_z_m={:.5f} fastest_axis_distance_m={:.5f} "
      "fastest_spin_rad_s={:.4e}\n",
      d.time_s, max_speed, min_z, max_top, max_axis_distance, d.mean_temperature_k, min_t, max_t,
      sim.wall_heat_j(), non_finite, p.position[fastest].z,
      std::hypot(p.position[fastest].x, p.position[fastest].y), norm(p.angular_velocity[fastest]));
}

// Peak resident set size of this process, MiB (ru_maxrss is in KiB on Linux).
inline double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Inserts the bed and settles it with every thread until the mean kinetic
// energy per particle is below the threshold (checked once the top of the
// region has had time to fall to the floor) or `settle_s` runs out; prints
// the `insert`, `settle_setup`, `settle_progress`, `settle` and `bed` lines.
// Returns the bed with its particles settled.
inline Bed settled_bed(int count, double settle_s, const SimulationConfig& config,
                       double cylinder_radius_m = kCylinderRadiusM,
                       double region_radius_m = kRegionRadiusM) {
  // The bed, inserted at random.
  double start = omp_get_wtime();
  Bed bed = make_bed(count, cylinder_radius_m, region_radius_m);
  fmt::print("insert particles={} region_top_m={:.5f} wall_s={:.3f}\n", bed.particles.size(),
             bed.region_top_m, omp_get_wtime() - start);

  const int all_threads = omp_get_max_threads();
  omp_set_num_threads(all_threads);
  start = omp_get_wtime();
  Simulation settle(bed.materials, bed.particles, bed.walls, config);
  const double particle_mass = bed.particles.mass[0];
  const double threshold_j = kSettledEnergyFraction * particle_mass * 9.81 * kDiameterM;
  const double fall_time_s = std::sqrt(2.0 * bed.region_top_m / 9.81);
  const double n = static_cast<double>(bed.particles.size());
  fmt::print(
      "settle_setup threads={} dt_s={:.4e} skin_m={:.4e} threshold_ke_per_particle_j={:.4e} "
      "(1e-3 m g d) earliest_check_s={:.4f} max_settle_s={}\n",
      all_threads, settle.time_step(), settle.skin(), threshold_j, fall_time_s, settle_s);
  std::fflush(stdout);
  double ke_per_particle = kinetic_energy_j(settle.particles()) / n;
  bool settled = false;
  while (settle.time() < settle_s) {
    settle.step();
    const std::uint64_t steps = settle.step_count();
    if (steps % kSettleCheckEvery != 0)
      continue;
    ke_per_particle = kinetic_energy_j(settle.particles()) / n;
    if (steps % kSettleReportEvery == 0) {
      fmt::print("settle_progress steps={} time_s={:.5f} wall_s={:.1f} ke_per_particle_j={:.4e}\n",
                 steps, settle.time(), omp_get_wtime() - start, ke_per_particle);
      std::fflush(stdout);
    }
    if (settle.time() >= fall_time_s && ke_per_particle < threshold_j) {
      settled = true;
      break;
    }
  }
  ke_per_particle = kinetic_energy_j(settle.particles()) / n;
  const double settle_wall_s = omp_get_wtime() - start;
  const ContactCounts settle_contacts = count_contacts(settle);
  fmt::print(
      "settle steps={} time_s={:.5f} wall_s={:.2f} particle_steps_per_s={:.4e} "
      "ke_per_particle_j={:.4e} threshold_j={:.4e} reached={} contacts_per_particle={:.3f} "
      "rebuilds={} thermal_every={}\n",
      settle.step_count(), settle.time(), settle_wall_s,
      n * static_cast<double>(settle.step_count()) / settle_wall_s, ke_per_particle, threshold_j,
      settled ? "yes" : "no", settle_contacts.per_particle, settle.neighbors().build_count(),
      settle.thermal_every());
  print_bed_state(settle);
  std::fflush(stdout);
  bed.particles = settle.particles();
  return bed;
}

// `stages threads=T k_pct=...` for the stage clocks between two readings,
// as a share of `wall_s`; "other" is outside every stage.
inline std::string stage_line(int threads,
                              const std::array<double, static_cast<int>(Stage::kCount)>& before,
                              const std::array<double, static_cast<int>(Stage::kCount)>& after,
                              double wall_s) {
  std::string line = fmt::format("stages threads={}", threads);
  double staged = 0.0;
  for (int k = 0; k < static_cast<int>(Stage::kCount); ++k) {
    const double seconds = after[k] - before[k];
    staged += seconds;
    line +=
        fmt::format(" {}_pct={:.1f}", stage_name(static_cast<Stage>(k)), 100.0 * seconds / wall_s);
  }
  line += fmt::format(" other_pct={:.1f}\n", 100.0 * (wall_s - staged) / wall_s);
  return line;
}

// Reads `--key value` pairs: `set(key, value)` applies one and returns false
// for a key it does not know. Returns false when --help was asked for; throws
// std::invalid_argument on a key without a value or an unknown key.
template <class Set>
bool parse_key_values(int argc, char** argv, Set set) {
  for (int k = 1; k < argc; ++k) {
    const std::string_view key = argv[k];
    if (key == "--help" || key == "-h")
      return false;
    if (k + 1 >= argc)
      throw std::invalid_argument(fmt::format("{} needs a value", key));
    const std::string value = argv[++k];
    if (!set(key, value))
      throw std::invalid_argument(fmt::format("unknown option {}", key));
  }
  return true;
}

// The last lines of a benchmark: `hashes threads=1,2 equal=yes|no` (whether
// the runs of every thread count ended in the same state) and the peak
// memory. Returns the exit status: 1 when the states differ.
inline int finish(const std::vector<int>& threads, bool equal) {
  std::string list;
  for (int t : threads)
    list += fmt::format("{}{}", list.empty() ? "" : ",", t);
  fmt::print("hashes threads={} equal={}\n", list, equal ? "yes" : "no");
  fmt::print("memory peak_rss_mib={:.1f}\n", peak_memory_mib());
  if (!equal) {
    fmt::print(stderr, "error: the state hash differs between thread counts\n");
    return 1;
  }
  return 0;
}

// A benchmark's main(): `parse(argc, argv)` gives its options (an empty
// optional when it was asked for help); a bad command line prints the error
// and `usage()` and exits with 2; `run(options)` is the exit status, and an
// error while running exits with 3.
template <class Parse, class Usage, class Run>
int bench_main(int argc, char** argv, Parse parse, Usage usage, Run run) {
  decltype(parse(argc, argv)) options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    usage();
    return 2;
  }
  if (!options) {
    usage();
    return 0;
  }
  try {
    return run(*options);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 3;
  }
}

}  // namespace cryodrill::bench
