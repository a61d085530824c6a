// The reduced paper sample (scenarios/sample_small.toml: the paper's two
// zones and sizes in a 40 mm cylinder 20 mm high, about 3,000 particles)
// prepared end to end, then started from.
//
// One test, so that the sample is prepared once (ctest runs each test in a
// process of its own). It runs on one thread: the result is the same for any
// thread count, and one thread is the fastest for 3,000 particles on a
// loaded 2-core machine.
#include "cryodrill/sample/prepare.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cryodrill/sample/bed_measures.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/sample/zone_sizes.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/checkpoint.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

// Settled frictional spheres: between random loose packing, 0.55 (Onoda &
// Liniger 1990, Phys. Rev. Lett. 64:2727, doi:10.1103/PhysRevLett.64.2727;
// Silbert 2010, Soft Matter 6:2918, doi:10.1039/c001973a, for mu >= 0.5) and
// random close packing, 0.64 (Scott & Kilgour 1969, J. Phys. D 2:863,
// doi:10.1088/0022-3727/2/6/311). Measured away from the walls and the surface.
constexpr double kLoosePacking = 0.55;
constexpr double kClosePacking = 0.64;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class OneThread {
 public:
  OneThread() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~OneThread() { omp_set_num_threads(saved_); }

 private:
  int saved_;
};

TEST(SamplePrepare, ReducedPaperSampleIsStaticAndCanBeStartedFrom) {
  const OneThread one_thread;
  // The file steps at 0.3 of the Rayleigh time. Here [sample] gives that as
  // the preparation's step and [simulation] another: the preparation must
  // take the sample's (checked against the run below, which steps at the
  // file's 0.3).
  const Scenario scenario =
      load_scenario_file(CRYODRILL_SOURCE_DIR "/scenarios/sample_small.toml",
                         {"simulation.rayleigh_fraction=0.2", "sample.rayleigh_fraction=0.3"});
  const SampleSettings& settings = *scenario.sample;
  const PreparedSample sample = prepare_sample(scenario);
  const SampleReport& r = sample.report;
  std::printf("reduced paper sample: %zu particles prepared in %.1f s (%llu steps)\n",
              r.prepared.particles, r.wall_time_s, static_cast<unsigned long long>(r.steps));

  // Filled without overlaps, with each zone's count and size.
  EXPECT_LE(r.filled_max_overlap_ratio, 0.0);
  ASSERT_EQ(r.prepared.zones.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(r.prepared.zones[k].particles,
              static_cast<std::size_t>(zone_particle_count(settings, settings.zones[k])));
    EXPECT_NEAR(r.prepared.zones[k].mean_diameter_m, settings.zones[k].diameter_m, 1e-12);
  }
  EXPECT_EQ(r.prepared.zones[0].particles, 2506u);
  EXPECT_EQ(r.prepared.zones[1].particles, 543u);

  // Settled: converged, at a solid fraction of frictional spheres.
  EXPECT_TRUE(r.settle_converged);
  EXPECT_LT(r.settled.kinetic_energy_ratio, settings.settle_energy_ratio);
  EXPECT_GE(r.settled.solid_fraction_interior, kLoosePacking);
  EXPECT_LE(r.settled.solid_fraction_interior, kClosePacking);

  // Compacted: five cycles at the target pressure, denser, then static.
  ASSERT_EQ(r.cycles.size(), 5u);
  for (const CompactionCycle& c : r.cycles)
    EXPECT_GE(c.peak_pressure_pa, settings.compaction.pressure_pa);
  EXPECT_GT(r.prepared.bulk_density_kg_m3, r.settled.bulk_density_kg_m3);
  EXPECT_GT(r.prepared.solid_fraction_interior, r.settled.solid_fraction_interior);
  EXPECT_TRUE(r.relax_converged);
  EXPECT_LT(r.prepared.kinetic_energy_ratio, settings.settle_energy_ratio);
  EXPECT_LT(r.prepared.unbalanced_force_ratio, settings.settle_force_ratio);
  // Hertz overlaps of a compacted bed stay small (under 2 % of a radius).
  EXPECT_LT(r.prepared.max_overlap_ratio, 0.02);
  // Some core particles enter the periphery's voids (docs/sample.md), most
  // stay; hardly a periphery sphere sinks into the core.
  std::printf("outside their band: %zu of %zu core, %zu of %zu periphery\n",
              r.prepared.zones[0].outside_band, r.prepared.zones[0].particles,
              r.prepared.zones[1].outside_band, r.prepared.zones[1].particles);
  EXPECT_LT(r.prepared.zones[0].outside_band, r.prepared.zones[0].particles / 5);
  EXPECT_LE(r.prepared.zones[1].outside_band, r.prepared.zones[1].particles / 100);

  // Written: the checkpoint, its particle table and the report.
  const fs::path dir = fs::temp_directory_path() / "cryodrill_sample_prepare";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path checkpoint = dir / "small.ckpt";
  write_prepared_sample(checkpoint, sample, scenario);
  ASSERT_TRUE(fs::exists(sample_particles_path(checkpoint)));
  const std::string json = read(dir / "sample_report.json");
  for (const char* key :
       {"\"particles\"", "\"bulk_density_kg_m3\"", "\"solid_fraction\"", "\"coordination_number\"",
        "\"max_overlap_ratio\"", "\"surface_height_mm\"", "\"wall_time_s\"", "\"zones\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;

  // Started from by a run (no local damping, no membranes) in the same
  // container with a cold wall, and left alone for 18 ms, the bed stays at
  // rest and keeps its contacts: static equilibrium, not only a quiet moment.
  std::string text = read(CRYODRILL_SOURCE_DIR "/scenarios/sample_small.toml");
  text = text.substr(0, text.find("\n[sample]\n")) +
         "[[wall]]\ntype = \"plane\"\nmaterial = \"steel\"\n\n"
         "[[wall]]\ntype = \"cylinder\"\nradius_m = 0.02\nmaterial = \"steel\"\n"
         "temperature_c = -196.0\n\n[sample]\nfrom = \"small.ckpt\"\n";
  const Scenario run = load_scenario_string(text, "run.toml", dir);
  Simulation sim = simulation_from_sample(run);
  EXPECT_EQ(sim.particles().size(), r.prepared.particles);
  EXPECT_EQ(sim.time(), 0.0);
  EXPECT_EQ(r.time_step_s, sim.time_step());
  const double gravity = norm(run.simulation.gravity_m_s2);
  const std::uint64_t contacts = sim.diagnostics().contacts;
  for (int k = 0; k < 4000; ++k)
    sim.step();
  EXPECT_LT(kinetic_energy_ratio(sim, gravity), settings.settle_energy_ratio);
  EXPECT_LT(unbalanced_force_ratio(sim, nullptr), settings.settle_force_ratio);
  // Contacts within 3 %: a bed at rest still opens and closes some of its
  // grazing contacts as it creeps. The recipe gave under 2 % with the store
  // sorted at every rebuild and 2.6 % with it sorted at every 16th: the same
  // preparation in another summation order.
  EXPECT_NEAR(static_cast<double>(sim.diagnostics().contacts), static_cast<double>(contacts),
              0.03 * static_cast<double>(contacts));
}

}  // namespace
}  // namespace cryodrill
