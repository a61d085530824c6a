// Golden state: the bits of three cases after a fixed number of steps, pinned
// as hashes, at 1 and 2 threads. The other determinism tests compare thread
// counts and restarts with each other; a change that moved the bits the same
// way everywhere (a reordered sum in a refactor, a changed default) would
// pass them and fail here.
//
// Each case gives two hashes: Simulation::state_hash() (positions, velocities,
// spins, temperatures) and an FNV-1a hash of the bytes of the checkpoint the
// state writes (every piece of evolving state: contact histories, sleep
// state, the tool's pose and reaction, the rod's temperatures in the drilling
// run's own state).
//
// When a change moves them on purpose, run
//   build/tests/cryodrill_tests --gtest_filter='GoldenState.*'
// and take the new values from the failures, and say why in the commit.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/sample/sample_particles.hpp"
#include "cryodrill/scenario/build.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/checkpoint.hpp"
#include "support/cli.hpp"
#include "support/drilling_case.hpp"
#include "support/mixed_bed.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

struct Golden {
  std::uint64_t state = 0;
  std::uint64_t checkpoint = 0;
};

// The hashes of a simulation's state, and of the checkpoint it writes with
// `driver_state` (a drilling run's own state) in its header.
Golden hashes_of(const Simulation& sim, const std::string& driver_state, const fs::path& dir) {
  CheckpointHeader header;
  header.settings_hash = 1;
  header.label = "golden";
  header.driver_state = driver_state;
  const fs::path path = dir / "golden.ckpt";
  write_checkpoint(path, header, sim.snapshot());
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return {sim.state_hash(), settings_hash(bytes)};
}

// Runs `make_hashes` at 1 and 2 threads; both must give `expected`.
template <class MakeHashes>
void expect_golden(const Golden& expected, MakeHashes make_hashes) {
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    omp_set_num_threads(threads);
    const Golden got = make_hashes();
    EXPECT_EQ(got.state, expected.state) << std::hex << "state 0x" << got.state;
    EXPECT_EQ(got.checkpoint, expected.checkpoint) << std::hex << "checkpoint 0x" << got.checkpoint;
  }
  omp_set_num_threads(saved);
}

// A walled bed: mixed sizes falling onto a cold floor in a cup, heat on.
TEST(GoldenState, WalledBed) {
  const fs::path dir = test::scratch_dir("golden_walled_bed");
  expect_golden({0x578fa0225278212d, 0x1f739dd1d857bfb0}, [&] {
    Simulation sim = test::mixed_bed();
    const double start_mean_k = sim.diagnostics().mean_temperature_k;
    for (int s = 0; s < 2000; ++s)
      sim.step();
    // Not vacuous: the bed has landed (contacts) and conducted.
    EXPECT_GT(sim.diagnostics().contacts, 50u);
    EXPECT_NE(sim.diagnostics().mean_temperature_k, start_mean_k);
    return hashes_of(sim, "", dir);
  });
}

// The same bed with the neighbour list in blocks along all three axes
// ([simulation] block_axes = 3): the colours' order of the sums.
TEST(GoldenState, WalledBedInBlocks) {
  const fs::path dir = test::scratch_dir("golden_walled_bed_blocks");
  expect_golden({0xeb8e3e21e259cdbd, 0xd721058571db3a68}, [&] {
    Simulation sim = test::mixed_bed(3);
    for (int s = 0; s < 2000; ++s)
      sim.step();
    EXPECT_GT(sim.diagnostics().contacts, 50u);
    return hashes_of(sim, "", dir);
  });
}

// Drilling with the dynamic domain's floor and sleeping: the shared short
// drilling case (tests/support/drilling_case.hpp), stepped part way in.
TEST(GoldenState, DrillingWithDomainFloorAndSleeping) {
  const fs::path dir = test::scratch_dir("golden_drilling");
  test::write_lattice_bed(dir / "bed.csv");
  const std::string text = test::kDrillingScenario + R"(
domain_below_bit_m = 0.002
[simulation.sleep]
rest_time_s = 0.002
tool_margin_m = 0.002
)";
  const Scenario scenario = load_scenario_string(text, "case.toml", dir);
  expect_golden({0x42d996f203fa00cb, 0x652a56535e66d602}, [&] {
    DrillingRun run = build_drilling_run(scenario, {});
    for (int s = 0; s < 20000; ++s)
      run.step();
    // Not vacuous: the floor froze the bottom layer, something slept, and
    // the tool is in the bed, pushing it.
    const Simulation& sim = run.simulation();
    EXPECT_LT(sim.active_particles(), sim.particles().size());
    EXPECT_GT(sim.asleep_particles(), 0u);
    EXPECT_GT(norm(sim.tool_force()), 0.0);
    return hashes_of(sim, run.state_text(), dir);
  });
}

// A prepared sample taking a tool: a settled bed written as a prepared
// sample (checkpoint and particle table, as `cryodrill prepare` writes
// them), then drilled from `[sample] from`.
TEST(GoldenState, PreparedSampleTakesATool) {
  const fs::path dir = test::scratch_dir("golden_sample");
  // The drilling case's materials and container (its text up to [particles]),
  // with a generated bed to settle.
  const std::string& drilling_case = test::kDrillingScenario;
  const std::string materials = drilling_case.substr(0, drilling_case.find("[particles]"));
  const Scenario bed = load_scenario_string(materials + R"(
[particles.generate]
count = 500
diameter_m = 0.002
material = "soil"
temperature_c = -196.0
seed = 5
region = { type = "cylinder", radius_m = 0.015, z_min_m = 0.0, z_max_m = 0.014 }
)",
                                            "bed.toml", dir);
  {
    Simulation settle = build_simulation(bed);
    settle.run_until(0.2);
    SimulationSnapshot snapshot = settle.snapshot();
    snapshot.counters.time_s = 0.0;
    snapshot.counters.step_count = 0;
    CheckpointHeader header;
    header.settings_hash = sample_settings_hash(bed, {"soil"});
    header.label = "prepare";
    write_checkpoint(dir / "bed.ckpt", header, snapshot);
    SampleParticleData data;
    for (std::uint32_t id = 0; id < 500; ++id) {
      data.id.push_back(id);
      data.zone.push_back(0);
      data.material.push_back("soil");
      data.ice_wt_pct.push_back(3.0);
    }
    write_sample_particles(sample_particles_path(dir / "bed.ckpt"), data);
  }

  std::string drilling = test::kDrillingScenario;
  const std::string csv_source = "[particles]\ncsv = \"bed.csv\"\n";
  drilling.replace(drilling.find(csv_source), csv_source.size(), "[sample]\nfrom = \"bed.ckpt\"\n");
  const Scenario scenario = load_scenario_string(drilling, "case.toml", dir);
  expect_golden({0x28f1b5cc32cec0e6, 0x57edae8f17c89e97}, [&] {
    DrillingRun run = build_drilling_run(scenario, {});
    for (int s = 0; s < 25000; ++s)
      run.step();
    EXPECT_GT(norm(run.simulation().tool_force()), 0.0)
        << "tip at " << run.simulation().tool()->pose.tip_height_m << " m";
    return hashes_of(run.simulation(), run.state_text(), dir);
  });
}

}  // namespace
}  // namespace cryodrill
