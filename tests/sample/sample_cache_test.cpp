// The cache key of a prepared sample: what shapes the packing changes it,
// what does not (thermal properties, threads, time scale, the drill) does not.
#include <gtest/gtest.h>

#include <string>

#include "cryodrill/sample/sample_cache.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"

namespace cryodrill {
namespace {

Scenario paper_case(const std::vector<std::string>& overrides = {}) {
  return load_scenario_file(CRYODRILL_SOURCE_DIR "/scenarios/paper/air_3wt.toml", overrides);
}

TEST(SampleCache, KeyFollowsWhatShapesThePacking) {
  const std::uint64_t key = sample_preparation_hash(paper_case());
  // Not shaping: the particles' conductivity, conduction modulus and heat capacity, the heat
  // interval's fraction, the threads,
  // the time scale, sleeping (a preparation never sleeps), the drilling, and
  // the run's step where [sample] gives the preparation's.
  EXPECT_EQ(sample_preparation_hash(paper_case(
                {"material.0.conductivity_w_mk=4.5", "material.0.heat_capacity_j_kgk=297.9",
                 "material.0.conduction_shear_modulus_pa=4.0e8", "simulation.threads=2",
                 "simulation.time_scale=10.0", "simulation.sleep.enabled=true",
                 "simulation.sleep.rest_time_s=0.02", "drilling.feed_mm_min=25.0",
                 "simulation.rayleigh_fraction=0.3", "sample.ice_wt_pct=5.0",
                 "sample.zone.0.ice_wt_pct=4.0", "simulation.thermal_fraction=0.1"})),
            key);
  // Shaping: the container, a zone, the shear modulus, the friction, the
  // step, and the blocks (the order of the sums: other bits).
  for (const char* change : {"sample.height_m=0.12", "sample.zone.0.diameter_m=0.0012",
                             "material.0.shear_modulus_pa=5.0e7", "interaction.0.friction=0.3",
                             "sample.rayleigh_fraction=0.3", "simulation.block_axes=3"})
    EXPECT_NE(sample_preparation_hash(paper_case({change})), key) << change;
  // The preparation's step is the same sample whichever key gives it: the
  // paper case ([simulation] 0.4, [sample] 0.2) shares the sample of a
  // scenario that gives 0.2 in [simulation] alone.
  ASSERT_EQ(paper_case().sample->rayleigh_fraction, 0.2);
  Scenario simulation_only = paper_case({"simulation.rayleigh_fraction=0.2"});
  simulation_only.sample->rayleigh_fraction.reset();
  EXPECT_EQ(sample_preparation_hash(simulation_only), key);
  simulation_only.simulation.rayleigh_fraction = 0.4;
  EXPECT_NE(sample_preparation_hash(simulation_only), key);
}

// The seven paper cases differ in conductivity, heat capacity, ice content,
// feed and environment, none of which shapes the packing: one sample serves
// them all, and each run still carries its own ice content.
TEST(SampleCache, ThePaperCasesShareOneSample) {
  const std::uint64_t key = sample_preparation_hash(paper_case());
  for (const char* name :
       {"air_0wt", "air_4wt", "air_5wt", "vacuum_3wt", "vacuum_4wt", "vacuum_5wt"}) {
    const Scenario scenario =
        load_scenario_file(std::string(CRYODRILL_SOURCE_DIR "/scenarios/paper/") + name + ".toml");
    EXPECT_EQ(sample_preparation_hash(scenario), key) << name;
  }
  ASSERT_NE(
      paper_case().sample->ice_wt_pct,
      load_scenario_file(CRYODRILL_SOURCE_DIR "/scenarios/paper/air_5wt.toml").sample->ice_wt_pct);
}

TEST(SampleCache, OtherScenariosPassThrough) {
  // A scenario without a sample to prepare comes back as it is.
  const Scenario demo_like = load_scenario_string(
      "[[material]]\nname = \"soil\"\n[[interaction]]\nmaterials = [\"soil\", \"soil\"]\n"
      "[particles.generate]\ncount = 1\nmaterial = \"soil\"\nregion = { type = \"box\", "
      "min_m = [0.0, 0.0, 0.0], max_m = [0.01, 0.01, 0.01] }\n",
      "bed.toml", "/");
  EXPECT_FALSE(with_prepared_sample(demo_like, "/nonexistent").sample.has_value());
}

}  // namespace
}  // namespace cryodrill
