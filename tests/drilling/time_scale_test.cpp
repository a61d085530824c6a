// Time scaling S (DESIGN.md 1.6) on the drill alone: a tool turning in air
// above a few particles with a prescribed torque. Its heat history is the
// same in physical time for S = 1 and S = 10, the source is M omega t at the
// physical rpm, and every output is in physical time.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "cryodrill/driver/run.hpp"
#include "cryodrill/ice/sublimation.hpp"
#include "cryodrill/io/numeric_csv.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

// The tool starts 20 mm above 20 particles resting far from its axis and
// turns for 0.3 s (physical) without feeding into them. A light rod (c / 100)
// so that the 0.3 N m source warms it measurably.
std::string scenario(double time_scale, double particle_temperature_c = -150.0) {
  return fmt::format(R"(
[simulation]
time_scale = {}
[ice]
ice_wt_pct = 3.0
[output]
timeseries_every_s = 0.05
[[material]]
name = "soil"
[[material]]
name = "steel"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10
[[interaction]]
materials = ["soil", "soil"]
[[interaction]]
materials = ["soil", "steel"]
[[wall]]
type = "plane"
material = "steel"
[particles.generate]
count = 20
diameter_m = 0.002
material = "soil"
temperature_c = {}
region = {{ type = "box", min_m = [0.03, 0.03, 0.001], max_m = [0.05, 0.05, 0.004] }}
[tool]
material = "steel"
[tool.auger]
meshed_length_m = 0.04
flight_length_m = 0.03
sampling_length_m = 0.02
segments_per_turn = 16
[tool.rod]
element_count = 40
heat_capacity_j_kgk = 3.76
initial_temperature_c = 20.0
ambient_temperature_c = 20.0
[drilling]
rotation_rpm = 120.0
start_tip_height_m = 0.03
depth_mm = 0.0
keep_going_s = 0.3
torque_nm = 0.3
)",
                     time_scale, particle_temperature_c);
}

struct Result {
  nlohmann::json summary;
  NumericCsv thermal;
};

Result run(double time_scale, double particle_temperature_c = -150.0) {
  // One folder per case: the tests of this file may run at the same time.
  const fs::path dir =
      test::scratch_dir(fmt::format("time_scale_{}_{}", time_scale, particle_temperature_c));
  const Scenario s =
      load_scenario_string(scenario(time_scale, particle_temperature_c), "case.toml", dir);
  run_scenario(s, {dir / "run"});
  return {nlohmann::json::parse(test::read_text(dir / "run" / "summary.json")),
          read_numeric_csv(dir / "run" / "tool_thermal.csv")};
}

TEST(TimeScale, ToolHeatHistoryIsTheSameInPhysicalTime) {
  const Result slow = run(1.0);
  const Result fast = run(10.0);

  // The source is M omega t at the physical 120 rpm, whatever S (the run ends
  // at the first heat update after 0.3 s, so t is the run's own end time).
  const double omega = 2.0 * std::numbers::pi * 120.0 / 60.0;
  for (const Result* r : {&slow, &fast}) {
    const nlohmann::json& d = r->summary.at("drilling");
    const double t = d.at("time_s").get<double>();
    EXPECT_GE(t, 0.3);
    EXPECT_NEAR(d.at("energy_j").at("source").get<double>(), 0.3 * omega * t, 1e-9 * 0.3 * omega)
        << "S = " << r->summary.at("time_scale");
    EXPECT_LT(d.at("energy_balance_error_of_source").get<double>(), 1e-9);
  }
  EXPECT_EQ(fast.summary.at("time_scale").get<double>(), 10.0);

  // Rows at the same physical times (every 0.05 s of output), and the bit's
  // rise the same to 1 %: both rods step at most 12.5 ms of physical time
  // (a quarter of the row interval) with backward Euler, at different
  // instants, and the S = 1 curve is interpolated linearly between rows
  // 0.05 s apart. A wrong scaling of the source or the heat capacity would
  // be off by a factor near S.
  const std::vector<double> t_slow = slow.thermal.values("time_s");
  const std::vector<double> t_fast = fast.thermal.values("time_s");
  ASSERT_GE(t_fast.size(), 6u);
  ASSERT_GE(t_slow.size(), 6u);
  const std::vector<double> bit_slow = slow.thermal.values("tmp_e2_c");
  const std::vector<double> bit_fast = fast.thermal.values("tmp_e2_c");
  // The S = 1 bit temperature at the scaled run's last row, by linear
  // interpolation between its own rows (both runs end within one heat
  // interval after 0.3 s).
  const double t_end = t_fast.back();
  std::size_t k = 1;
  while (k + 1 < t_slow.size() && t_slow[k] < t_end)
    ++k;
  const double w = (t_end - t_slow[k - 1]) / (t_slow[k] - t_slow[k - 1]);
  const double rise_slow = (1.0 - w) * bit_slow[k - 1] + w * bit_slow[k] - 20.0;
  const double rise_fast = bit_fast.back() - 20.0;
  EXPECT_GT(rise_slow, 1.0) << "the source warms the light rod";
  EXPECT_NEAR(rise_fast, rise_slow, 1e-2 * rise_slow);
  // The rows of the scaled run fall on the physical output times.
  for (std::size_t k = 1; k + 1 < t_fast.size(); ++k)
    EXPECT_NEAR(t_fast[k], 0.05 * k, 0.02) << "row " << k;
}

// The particles sit apart from the tool at one temperature (the floor is
// adiabatic and they touch only each other), so each loses ice at the
// constant rate J(T) a_eff V for the whole run: the soil's loss in
// summary.json is that sum, and the same in physical time for S = 10.
TEST(TimeScale, IceLossFollowsTheParticlesHistoryInPhysicalTime) {
  const double temperature_c = -80.0;  // warm enough to lose ice measurably in 0.3 s
  const Result slow = run(1.0, temperature_c);
  const Result fast = run(10.0, temperature_c);
  const SublimationSettings model;  // the defaults, as in the scenario
  const double rate = sublimation_rate_kg_m3_s(temperature_c + 273.15, model);
  const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(0.001, 3);
  for (const Result* r : {&slow, &fast}) {
    const nlohmann::json& soil = r->summary.at("ice").at("soil");
    const double t = r->summary.at("drilling").at("time_s").get<double>();
    const double expected = soil.at("particles_with_ice").get<double>() * rate * volume * t;
    ASSERT_EQ(soil.at("particles_with_ice").get<int>(), 20);
    // The loss (about 2e-6 of the ice) is the difference of two ice masses:
    // every heat update's subtraction rounds at 1e-16 of the ice, 1e-10 of
    // the loss, over a few hundred updates.
    EXPECT_NEAR(soil.at("lost_kg").get<double>(), expected, 1e-7 * expected);
    EXPECT_GT(soil.at("lost_pct").get<double>(), 0.0);
    EXPECT_LT(soil.at("lost_pct").get<double>(), 100.0);
  }
}

}  // namespace
}  // namespace cryodrill
