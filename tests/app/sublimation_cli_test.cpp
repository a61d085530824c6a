// `cryodrill sublimation` end to end: the JSON object carries loss_pct and the
// inputs, wt% and vol% of the same soil agree, and giving both or neither ice
// content exits non-zero with a message.
#include <gtest/gtest.h>

// Header-only; the library links nlohmann_json privately, the test only parses.
#include <nlohmann/json.hpp>

#include <string>

#include "cryodrill/ice/sublimation.hpp"
#include "support/cli.hpp"

namespace {

using cryodrill::test::cli;
using Result = cryodrill::test::CliResult;

nlohmann::json parse_json(const Result& r) {
  return nlohmann::json::parse(r.output);  // throws on anything but one JSON value
}

TEST(SublimationCli, PrintsLossPctAndTheInputsAsJson) {
  const Result r = cli("sublimation --temperature-c -100 --minutes 10 --ice-vol-pct 1 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = parse_json(r);
  ASSERT_TRUE(j.is_object()) << r.output;
  // The paper's -100 °C figure, 0.095 %, within the 1 % of the unit test
  // (sublimation_test.cpp explains it).
  EXPECT_NEAR(j.at("loss_pct").get<double>(), 0.095, 0.095 * 0.01) << r.output;
  EXPECT_EQ(j.at("temperature_c").get<double>(), -100.0);
  EXPECT_EQ(j.at("minutes").get<double>(), 10.0);
  EXPECT_EQ(j.at("ice_vol_pct").get<double>(), 1.0);
  EXPECT_EQ(j.at("ice_given_as").get<std::string>(), "vol_pct");
  // The derived content: 1 vol% is 0.3078 wt% with the default densities.
  EXPECT_NEAR(j.at("ice_wt_pct").get<double>(), 0.30780, 1e-5);
  EXPECT_EQ(j.at("exposed_area_per_volume_m2_m3").get<double>(), 7.32);
}

TEST(SublimationCli, AllIceGoneIsOneHundredPercent) {
  const Result r = cli("sublimation --temperature-c -50 --minutes 10 --ice-vol-pct 1 --json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(parse_json(r).at("loss_pct").get<double>(), 100.0) << r.output;
}

TEST(SublimationCli, WtPercentGivesTheLossOfItsVolPercent) {
  // 4 wt% ice is 11.996 vol% (grains 3000 kg/m^3): the same soil, the same
  // loss, to the 15 or more figures the JSON numbers carry (1e-12 relative).
  const Result by_mass = cli("sublimation --temperature-c -80 --minutes 5 --ice-wt-pct 4 --json");
  ASSERT_EQ(by_mass.status, 0) << by_mass.output;
  const nlohmann::json m = parse_json(by_mass);
  EXPECT_EQ(m.at("ice_given_as").get<std::string>(), "wt_pct");
  const double vol_pct = m.at("ice_vol_pct").get<double>();
  EXPECT_NEAR(vol_pct, 11.996161, 1e-5);
  const double expected =
      cryodrill::estimate_ice_loss(-80.0 + 273.15, 300.0, vol_pct / 100.0, {}).loss_pct;
  EXPECT_NEAR(m.at("loss_pct").get<double>(), expected, 1e-12 * expected);
}

TEST(SublimationCli, PrintsAReadableLine) {
  const Result r = cli("sublimation --temperature-c=-125 --minutes 10 --ice-vol-pct 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ice lost: 0.000269 % of the ice in 10 min at -125 C"), std::string::npos)
      << r.output;
}

TEST(SublimationCli, RejectsBothOrNeitherIceContent) {
  const Result both =
      cli("sublimation --temperature-c -100 --minutes 10 --ice-vol-pct 1 --ice-wt-pct 1");
  EXPECT_NE(both.status, 0) << both.output;
  EXPECT_NE(both.output.find("--ice-wt-pct"), std::string::npos) << both.output;

  const Result neither = cli("sublimation --temperature-c -100 --minutes 10 --json");
  EXPECT_NE(neither.status, 0) << neither.output;
  EXPECT_NE(neither.output.find("--ice-vol-pct or --ice-wt-pct"), std::string::npos)
      << neither.output;

  // Out of range: no ice, and a bad model parameter (named).
  const Result none = cli("sublimation --temperature-c -100 --minutes 10 --ice-vol-pct 0");
  EXPECT_NE(none.status, 0) << none.output;
  const Result bad =
      cli("sublimation --temperature-c -100 --minutes 10 --ice-vol-pct 1 --coefficient 2");
  EXPECT_NE(bad.status, 0) << bad.output;
  EXPECT_NE(bad.output.find("coefficient"), std::string::npos) << bad.output;
}

}  // namespace
