// bench_settled_bed: the step on a settled bed, timed for several thread counts.
//
// Builds a bed of equal 1 mm soil spheres inside a steel cylinder on a floor
// held at -196 C, lets it settle under gravity with all threads, then, for each
// thread count, starts a fresh Simulation from the settled particles, warms it
// up (the contact history is not carried by ParticleStore, so the first steps
// rebuild it) and times a fixed number of steps with heat conduction on. The
// final state hash must be the same for every thread count: the engine is
// deterministic, and the program exits non-zero when it is not.
//
// Every result line is `name key=value ...`, so that a script can grep it:
//   threads=2 steps=2000 wall_s=... particle_steps_per_s=...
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
#include <optional>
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

namespace cryodrill {
namespace {

constexpr double kDiameterM = 1.0e-3;
constexpr double kCylinderRadiusM = 0.035;
constexpr double kRegionRadiusM = 0.0345;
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

constexpr std::array<const char*, static_cast<int>(Stage::kCount)> kStageNames = {
    "kick_drift", "neighbors", "contacts", "kick", "heat"};

struct Options {
  int particles = 50000;
  double settle_s = 0.15;
  int steps = 2000;
  int warmup_steps = 200;
  std::vector<int> threads_list = {1, 2};
  int thermal_every = 0;  // 0: derived by the engine
};

struct Bed {
  MaterialTable materials;
  std::vector<Wall> walls;
  ParticleStore particles;
  double region_top_m = 0.0;
};

void print_usage() {
  fmt::print(
      "usage: bench_settled_bed [--particles N] [--settle-s S] [--steps N] [--warmup N]\n"
      "                         [--threads-list 1,2,...] [--thermal-every N]\n");
}

int parse_int(std::string_view key, const std::string& text, int min_value) {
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

double parse_positive_double(std::string_view key, const std::string& text) {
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

// Returns no options when --help was asked for; throws on a bad option.
std::optional<Options> parse_options(int argc, char** argv) {
  Options options;
  for (int k = 1; k < argc; ++k) {
    const std::string_view key = argv[k];
    if (key == "--help" || key == "-h")
      return std::nullopt;
    if (k + 1 >= argc)
      throw std::invalid_argument(fmt::format("{} needs a value", key));
    const std::string value = argv[++k];
    if (key == "--particles") {
      options.particles = parse_int(key, value, 1);
    } else if (key == "--settle-s") {
      options.settle_s = parse_positive_double(key, value);
    } else if (key == "--steps") {
      options.steps = parse_int(key, value, 1);
    } else if (key == "--warmup") {
      options.warmup_steps = parse_int(key, value, 0);
    } else if (key == "--thermal-every") {
      options.thermal_every = parse_int(key, value, 0);
    } else if (key == "--threads-list") {
      options.threads_list.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');)
        options.threads_list.push_back(parse_int(key, item, 1));
      if (options.threads_list.empty())
        throw std::invalid_argument("--threads-list needs at least one thread count");
    } else {
      throw std::invalid_argument(fmt::format("unknown option {}", key));
    }
  }
  return options;
}

// Soil spheres in a steel cylinder on a cold steel floor, inserted at random in
// a region tall enough for the requested solid fraction.
Bed make_bed(int count) {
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
  cylinder.radius = kCylinderRadiusM;
  cylinder.material = steel_index;
  bed.walls = {floor, cylinder};

  // Insertion region: height = particle volume / (solid fraction x area), plus
  // one diameter, since centres keep one radius from the top and the bottom
  // (without it a thin bed of a few thousand particles does not fit).
  const double radius = 0.5 * kDiameterM;
  const double particle_volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double area = std::numbers::pi * kRegionRadiusM * kRegionRadiusM;
  const double height = count * particle_volume / (kInsertionSolidFraction * area) + kDiameterM;
  RegionSettings region;
  region.type = RegionType::kCylinder;
  region.radius_m = kRegionRadiusM;
  region.min_m = {0.0, 0.0, kRegionBottomM};
  region.max_m = {0.0, 0.0, kRegionBottomM + height};
  bed.region_top_m = region.max_m.z;

  for (const Vec3& x : insert_spheres(region, count, radius, kSeed))
    bed.particles.add(bed.materials, soil_index, radius, x, kInitialTemperatureK);
  return bed;
}

// Translational plus rotational kinetic energy, summed in particle order.
double kinetic_energy_j(const ParticleStore& p) {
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

ContactCounts count_contacts(const Simulation& sim) {
  ContactCounts counts;
  for (double h : sim.neighbors().conductance)
    counts.particle_pairs += h > 0.0 ? 1 : 0;
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const Wall& wall : sim.walls())
      counts.wall += touch(wall, p.position[i], p.radius[i]).overlap > 0.0 ? 1 : 0;
  counts.per_particle =
      static_cast<double>(2 * counts.particle_pairs + counts.wall) / static_cast<double>(p.size());
  return counts;
}

// Where the bed is: a quick check that nothing escaped or blew up.
void print_bed_state(const Simulation& sim) {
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
double peak_memory_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

struct TimedRun {
  int threads = 0;
  std::uint64_t hash = 0;
};

// One timed run on a copy of the settled bed with `threads` threads.
TimedRun time_steps(const Bed& bed, const ParticleStore& settled, const SimulationConfig& config,
                    const Options& options, int threads) {
  omp_set_num_threads(threads);
  Simulation sim(bed.materials, settled, bed.walls, config);

  // Warm-up, untimed: rebuilds the contact history the copy did not carry.
  for (int s = 0; s < options.warmup_steps; ++s)
    sim.step();

  // The timed steps, with the stage clocks and the rebuild count around them.
  const auto stages_before = sim.stage_seconds();
  const std::uint64_t builds_before = sim.neighbors().build_count();
  const double start = omp_get_wtime();
  for (int s = 0; s < options.steps; ++s)
    sim.step();
  const double wall_s = omp_get_wtime() - start;
  const auto stages_after = sim.stage_seconds();
  const std::uint64_t rebuilds = sim.neighbors().build_count() - builds_before;

  const ContactCounts contacts = count_contacts(sim);
  const double particle_steps =
      static_cast<double>(sim.particles().size()) * static_cast<double>(options.steps);
  fmt::print(
      "threads={} steps={} wall_s={:.3f} particle_steps_per_s={:.4e} ms_per_step={:.3f} "
      "contacts_per_particle={:.3f} particle_contacts={} wall_contacts={} pairs={} "
      "pairs_per_particle={:.3f} rebuilds={} thermal_every={} dt_s={:.4e}\n",
      threads, options.steps, wall_s, particle_steps / wall_s, 1e3 * wall_s / options.steps,
      contacts.per_particle, contacts.particle_pairs, contacts.wall, sim.neighbors().pair_count(),
      static_cast<double>(sim.neighbors().pair_count()) /
          static_cast<double>(sim.particles().size()),
      rebuilds, sim.thermal_every(), sim.time_step());

  // Stage breakdown as a share of the timed wall time; "other" is outside every stage.
  std::string line = fmt::format("stages threads={}", threads);
  double staged = 0.0;
  for (int k = 0; k < static_cast<int>(Stage::kCount); ++k) {
    const double seconds = stages_after[k] - stages_before[k];
    staged += seconds;
    line += fmt::format(" {}_pct={:.1f}", kStageNames[k], 100.0 * seconds / wall_s);
  }
  line += fmt::format(" other_pct={:.1f}\n", 100.0 * (wall_s - staged) / wall_s);
  fmt::print("{}", line);

  const std::uint64_t hash = sim.state_hash();
  fmt::print("hash threads={} state_hash={:016x}\n", threads, hash);
  print_bed_state(sim);
  std::fflush(stdout);
  return {threads, hash};
}

int run(const Options& options) {
  const int all_threads = omp_get_max_threads();
  fmt::print(
      "config particles={} settle_s={} steps={} warmup={} thermal_every={} "
      "max_threads={} procs={}\n",
      options.particles, options.settle_s, options.steps, options.warmup_steps,
      options.thermal_every, all_threads, omp_get_num_procs());

  // The bed, inserted at random.
  double start = omp_get_wtime();
  const Bed bed = make_bed(options.particles);
  fmt::print("insert particles={} region_top_m={:.5f} wall_s={:.3f}\n", bed.particles.size(),
             bed.region_top_m, omp_get_wtime() - start);

  SimulationConfig config;
  config.thermal_every = options.thermal_every;

  // Settle with every thread until the mean kinetic energy per particle is
  // below the threshold (checked once the top of the region has had time to
  // fall to the floor) or the settle time runs out.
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
      all_threads, settle.time_step(), settle.skin(), threshold_j, fall_time_s, options.settle_s);
  std::fflush(stdout);
  double ke_per_particle = kinetic_energy_j(settle.particles()) / n;
  bool settled = false;
  while (settle.time() < options.settle_s) {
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

  // The timed runs, each on its own copy of the settled particles.
  const ParticleStore settled_particles = settle.particles();
  std::vector<TimedRun> runs;
  for (int threads : options.threads_list)
    runs.push_back(time_steps(bed, settled_particles, config, options, threads));

  // Determinism across thread counts.
  bool equal = true;
  for (const TimedRun& r : runs)
    equal = equal && r.hash == runs.front().hash;
  std::string threads_text;
  for (const TimedRun& r : runs)
    threads_text += fmt::format("{}{}", threads_text.empty() ? "" : ",", r.threads);
  fmt::print("hashes threads={} equal={}\n", threads_text, equal ? "yes" : "no");
  fmt::print("memory peak_rss_mib={:.1f}\n", peak_memory_mib());
  if (!equal) {
    fmt::print(stderr, "error: the state hash differs between thread counts\n");
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace cryodrill

int main(int argc, char** argv) {
  std::optional<cryodrill::Options> options;
  try {
    options = cryodrill::parse_options(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    cryodrill::print_usage();
    return 2;
  }
  if (!options) {
    cryodrill::print_usage();
    return 0;
  }
  try {
    return cryodrill::run(*options);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 3;
  }
}
