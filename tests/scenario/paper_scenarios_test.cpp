// The paper's seven cases under scenarios/paper/ load (what `cryodrill check`
// does first) and carry the paper's values: Table 2's feeds, Table 3's
// particle properties, section 5's vacuum changes, and the speed settings;
// and the particle k calibrated for this model, with the paper's one --set away.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>

#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"

namespace cryodrill {
namespace {

struct PaperCase {
  const char* file;
  bool vacuum;
  double ice_wt_pct;
  double papers_conductivity_w_mk;  // the paper's particle k (Table 3, sec. 5.1)
  double target_etc_w_mk;           // the measured ETC (sec. 3, sec. 5.1)
  double heat_capacity_j_kgk;
  double feed_mm_min;  // Table 2
};

constexpr PaperCase kCases[] = {
    {"air_0wt", false, 0.0, 2.1, 0.209, 200.0, 50.0},
    {"air_3wt", false, 3.0, 6.2, 0.554, 257.5, 98.4},
    {"air_4wt", false, 4.0, 8.1, 0.677, 277.7, 58.3},
    {"air_5wt", false, 5.0, 10.0, 0.861, 297.9, 25.0},
    {"vacuum_3wt", true, 3.0, 4.5, 0.408, 257.5, 98.4},
    {"vacuum_4wt", true, 4.0, 5.6, 0.509, 277.7, 58.3},
    {"vacuum_5wt", true, 5.0, 6.9, 0.591, 297.9, 25.0},
};

// The ETC per unit particle k of the prepared paper sample, in the core over
// the drilled 100 mm (docs/etc.md, "The paper cases, calibrated"), W/mK per
// W/mK. scripts/etc_paper_cases.sh measures it again on the sample.
constexpr double kCoreEtcPerK = 0.01591;

TEST(PaperScenarios, LoadWithThePapersValues) {
  for (const PaperCase& c : kCases) {
    const std::string path =
        std::string(CRYODRILL_SOURCE_DIR "/scenarios/paper/") + c.file + ".toml";
    SCOPED_TRACE(path);
    const Scenario s = load_scenario_file(path);
    ASSERT_TRUE(s.sample && s.tool);
    EXPECT_EQ(s.sample->ice_wt_pct, c.ice_wt_pct);
    EXPECT_EQ(s.sample->temperature_k, -196.0 + kCelsiusToKelvin);
    // Calibrated: target / (ETC per k), rounded to three figures (0.5 %).
    EXPECT_NEAR(s.materials[0].conductivity_w_mk, c.target_etc_w_mk / kCoreEtcPerK,
                0.005 * c.target_etc_w_mk / kCoreEtcPerK);
    EXPECT_NE(test::read_text(path).find(fmt::format("--set material.0.conductivity_w_mk={:.1f}",
                                                     c.papers_conductivity_w_mk)),
              std::string::npos);
    EXPECT_EQ(s.materials[0].heat_capacity_j_kgk, c.heat_capacity_j_kgk);
    const DrillingSettings& d = s.tool->drive;
    EXPECT_DOUBLE_EQ(d.feed_m_s, c.feed_mm_min * 1e-3 / 60.0);
    EXPECT_EQ(d.rotation_rpm, 120.0);
    EXPECT_DOUBLE_EQ(d.final_depth_m, 0.1);
    EXPECT_EQ(d.domain_below_tip_m, 0.015);  // sec. 4.1
    EXPECT_EQ(d.rod.environment,
              c.vacuum ? RodEnvironment::kRadiation : RodEnvironment::kConvection);
    if (c.vacuum)
      EXPECT_EQ(d.rod.emissivity, 0.24);
    else
      EXPECT_EQ(d.rod.convection_w_m2k, 25.0);
    EXPECT_EQ(d.measurement_elements, (std::vector<std::size_t>{1, 5, 13, 20}));
    // The accelerations docs/speed.md chose on the full case: no time scaling
    // (S = 1.5 biased the bit past 27 mm, S = 3 sooner), a step of 0.4, sleeping.
    EXPECT_EQ(s.simulation.time_scale, 1.0);
    EXPECT_EQ(s.simulation.rayleigh_fraction, 0.4);
    EXPECT_EQ(s.simulation.thermal_fraction, 0.1);
    EXPECT_TRUE(s.simulation.sleep.enabled);

    // And `cryodrill check` says ok.
    const test::CliResult check = test::cli("check " + path);
    EXPECT_EQ(check.status, 0) << check.output;
  }
}

}  // namespace
}  // namespace cryodrill
