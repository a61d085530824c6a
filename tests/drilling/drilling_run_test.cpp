// DrillingRun: a shortened auger drilling a small bed of 1 mm spheres, fast.
// The heat budget of the run closes (prescribed and DEM torque); the tool
// follows the prescribed motion; the CSV outputs agree with each other; above
// the bed the rod is exactly a standalone ToolRod with the same inputs.
// Heat capacities are scaled down so that heat moves in a 0.06 s run.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "cryodrill/drilling/drilling_run.hpp"
#include "cryodrill/mesh/auger.hpp"
#include "cryodrill/particles/random_insertion.hpp"
#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

constexpr double kTipStart = 0.010;  // m: inside the bed (surface ~15 mm)
constexpr double kFeed = 0.010;      // m/s
constexpr double kDepth = 0.0004;    // m: reached at 0.04 s
constexpr double kDwell = 0.02;      // s
constexpr int kElements = 40;        // a 0.2 m rod of 5 mm elements
constexpr double kTorque = 0.5;      // N m, prescribed

// A 40 mm auger (steel, material 1) with a rod of kElements.
ToolBody short_auger() {
  AugerSettings auger;
  auger.meshed_length_m = 0.040;
  auger.flight_length_m = 0.030;
  auger.sampling_length_m = 0.020;
  auger.segments_per_turn = 24;
  return ToolBody(build_auger(auger), 1, 0.005, kElements);
}

// About 1,000 spheres of 1 mm radius at 150 K in a 37 mm cup on an 80 K floor,
// none inside the auger's envelope above the tip's start, all moving towards
// the axis. Scaled-down heat
// capacity (20 J/kg K) so that the contacts change temperatures in 0.06 s.
Simulation make_bed(int attempts = 1000, int thermal_every = 50) {
  MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.1}, test::soil(2.1, 20.0));
  ParticleStore p;
  RegionSettings region;
  region.radius_m = 0.0175;
  region.min_m.z = 0.0;
  region.max_m.z = 0.015;
  const double radius = 1.0e-3;
  const double envelope = 0.010 + radius;
  for (const Vec3& x : insert_spheres(region, attempts, radius, 3))
    if (x.x * x.x + x.y * x.y > envelope * envelope || x.z < kTipStart - radius)
      p.add(materials, 0, radius, x, 150.0);
  // 0.3 m/s towards the axis, so that many particles meet the tool at once.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    p.velocity[i] = -(0.3 / std::sqrt(x.x * x.x + x.y * x.y)) * Vec3{x.x, x.y, 0.0};
  }
  Wall cup;
  cup.shape = WallShape::kCylinder;
  cup.radius = 0.0185;
  cup.material = 1;
  SimulationConfig config;
  config.thermal_every = thermal_every;
  config.gravity_m_s2 = {0.0, 0.0, -1.62};
  return Simulation(std::move(materials), std::move(p), {test::floor_wall(1, 80.0), cup}, config);
}

// The short run: 120 rpm, 10 mm/s to 0.4 mm, 20 ms dwell; a light rod (c
// scaled down 100 times) at 293 K in a 250-300 K convective environment.
DrillingSettings short_run(TorqueSource source) {
  DrillingSettings s;
  s.feed_m_s = kFeed;
  s.start_tip_height_m = kTipStart;
  s.final_depth_m = kDepth;
  s.keep_going_s = kDwell;
  s.torque_source = source;
  s.prescribed_torque_nm = kTorque;
  s.rod.element_count = kElements;
  s.rod.heat_capacity_j_kgk = 3.76;
  s.rod.initial_temperature = {{{0.0, 293.0}}};
  s.rod.ambient_temperature = {{{0.0, 250.0}, {0.2, 300.0}}};
  s.output_interval_s = 0.005;
  s.element_interval_s = 0.01;
  return s;
}

// A fresh directory under the system temp dir (the test that reads the
// files back removes it).
fs::path fresh_dir(const std::string& name) {
  static std::atomic<int> counter{0};
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  fs::path dir =
      fs::temp_directory_path() / ("cryodrill_drilling_" + name + "_" + std::to_string(stamp) +
                                   "_" + std::to_string(counter++));
  fs::create_directories(dir);
  return dir;
}

// A CSV file as its header and rows of numbers.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

Csv read_csv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');)
    csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::vector<double> values;
    for (std::string cell; std::getline(row, cell, ',');)
      values.push_back(std::stod(cell));
    csv.rows.push_back(values);
  }
  return csv;
}

// The prescribed-torque run, done once and shared (with its output files).
struct PrescribedRun {
  fs::path dir = fresh_dir("prescribed");
  std::unique_ptr<DrillingRun> run;
};
const PrescribedRun& prescribed_run() {
  static PrescribedRun* shared = [] {
    auto* r = new PrescribedRun;
    r->run = std::make_unique<DrillingRun>(make_bed(), short_auger(),
                                           short_run(TorqueSource::kConstant), r->dir);
    r->run->run();
    return r;
  }();
  return *shared;
}

// The DEM-torque run, stepped by hand: the largest pose errors against the
// prescribed motion over all its steps.
struct DemRun {
  std::unique_ptr<DrillingRun> run;
  double max_depth_error_m = 0.0;
  double max_angle_error = 0.0;  // relative to omega t
  double max_feed_velocity_after_end = 0.0;
  int steps_feeding = 0, steps_holding = 0;
  double dem_work_j = 0.0;  // sum over steps of M |omega| dt, M the step's DEM torque
};
const DemRun& dem_run() {
  static DemRun* shared = [] {
    auto* r = new DemRun;
    r->run = std::make_unique<DrillingRun>(make_bed(1000, 0), short_auger(),
                                           short_run(TorqueSource::kDem));
    DrillingRun& run = *r->run;
    const double omega = run.angular_velocity();
    while (!run.finished()) {
      run.step();
      const double sense = omega < 0.0 ? -1.0 : 1.0;
      r->dem_work_j += -sense * run.simulation().tool_torque().z * std::abs(omega) *
                       run.simulation().time_step();
      const ToolPose& pose = run.simulation().tool()->pose;
      const double t = run.time();
      const double depth = kTipStart - pose.tip_height_m;
      const double expected = std::min(kFeed * t, kDepth);
      r->max_depth_error_m = std::max(r->max_depth_error_m, std::abs(depth - expected));
      r->max_angle_error =
          std::max(r->max_angle_error, std::abs(pose.angle_rad - omega * t) / std::abs(omega * t));
      if (t >= run.feed_end_s()) {
        ++r->steps_holding;
        r->max_feed_velocity_after_end =
            std::max(r->max_feed_velocity_after_end, std::abs(pose.feed_velocity_m_s));
      } else {
        ++r->steps_feeding;
      }
    }
    return r;
  }();
  return *shared;
}

TEST(DrillingRun, EnergyBalanceClosesWithPrescribedTorque) {
  const DrillingRun& run = *prescribed_run().run;
  const DrillingEnergy e = run.energy();
  // The source is P = M omega over the run time exactly: only the sum of the
  // heat intervals' round-off separates them.
  const double expected_source = kTorque * std::abs(run.angular_velocity()) * run.time();
  EXPECT_TRUE(test::near_relative(e.source_j, expected_source, 1e-12));
  // The budget closes to 0.1 % of the source heat (round-off in practice).
  EXPECT_LE(std::abs(e.balance_error_j), 1e-3 * e.source_j)
      << "source " << e.source_j << " env " << e.environment_j << " walls " << e.walls_j << " tool "
      << e.tool_stored_j << " soil " << e.soil_stored_j;
  // Both sides booked the same soil-tool heat (summed in other orders).
  EXPECT_NEAR(e.soil_exchange_j, e.tool_heat_j, 1e-9 * e.source_j);
  // Guard against a vacuous pass: the warm tool heated the cold soil by at
  // least 1e-4 of the source, the floor cooled it, the environment took heat.
  EXPECT_LT(e.tool_heat_j, -1e-4 * e.source_j);
  EXPECT_LT(e.walls_j, 0.0);
  EXPECT_NE(e.environment_j, 0.0);
  EXPECT_GE(run.time(), run.end_time_s());
}

TEST(DrillingRun, EnergyBalanceClosesWithDemTorque) {
  const DrillingRun& run = *dem_run().run;
  const DrillingEnergy e = run.energy();
  // The soil resists the turning: the drive puts heat in (a loose bed: ~3e-5
  // J), exactly the work of the steps' DEM torques (the run ends at a heat
  // update, so every step is booked; only the order of the sums differs).
  ASSERT_GT(e.source_j, 0.0);
  EXPECT_TRUE(test::near_relative(e.source_j, dem_run().dem_work_j, 1e-9));
  EXPECT_LE(std::abs(e.balance_error_j), 1e-3 * e.source_j)
      << "source " << e.source_j << " env " << e.environment_j << " walls " << e.walls_j << " tool "
      << e.tool_stored_j << " soil " << e.soil_stored_j;
  EXPECT_NEAR(e.soil_exchange_j, e.tool_heat_j, 1e-9 * e.source_j);
  EXPECT_NE(e.tool_heat_j, 0.0);
}

TEST(DrillingRun, ToolFollowsPrescribedMotion) {
  const DemRun& r = dem_run();
  // Depth = feed t until the final depth, then held (round-off of start -
  // feed t at 10 mm heights: 1e-12 m); angle = omega t (round-off).
  EXPECT_LE(r.max_depth_error_m, 1e-12);
  EXPECT_LE(r.max_angle_error, 1e-12);
  EXPECT_EQ(r.max_feed_velocity_after_end, 0.0);
  // The feed ends at depth / feed = 0.04 s (to round-off); both phases ran.
  EXPECT_NEAR(r.run->feed_end_s(), kDepth / kFeed, 1e-15);
  EXPECT_GT(r.steps_feeding, 1000);
  EXPECT_GT(r.steps_holding, 1000);
  EXPECT_NEAR(r.run->state().depth_m, kDepth, 1e-15);
}

TEST(DrillingRun, ThermalCsvMatchesElementsCsv) {
  const PrescribedRun& r = prescribed_run();
  const Csv thermal = read_csv(r.dir / "tool_thermal.csv");
  const Csv elements = read_csv(r.dir / "tool_elements.csv");
  const Csv drilling = read_csv(r.dir / "drilling.csv");
  const Csv energy = read_csv(r.dir / "energy.csv");
  ASSERT_EQ(thermal.header, (std::vector<std::string>{"time_s", "depth_mm", "tmp_e2_c", "tmp_e6_c",
                                                      "tmp_e14_c", "tmp_e21_c"}));
  ASSERT_EQ(elements.header.size(), 1u + kElements);
  EXPECT_EQ(elements.header[1], "e1_c");
  EXPECT_EQ(drilling.header,
            (std::vector<std::string>{"time_s", "depth_mm", "torque_nm", "axial_force_n", "power_w",
                                      "dem_torque_nm"}));
  // The series tables share their rows' times.
  ASSERT_EQ(drilling.rows.size(), thermal.rows.size());
  ASSERT_EQ(energy.rows.size(), thermal.rows.size());
  // Every TMP column equals its element's column at the same times, exactly
  // (both are written from the same rod state, in shortest exact form).
  int matched = 0;
  for (const std::vector<double>& row : elements.rows) {
    auto same_time = std::find_if(thermal.rows.begin(), thermal.rows.end(),
                                  [&](const std::vector<double>& t) { return t[0] == row[0]; });
    ASSERT_NE(same_time, thermal.rows.end()) << "no thermal row at t = " << row[0];
    for (int e : {2, 6, 14, 21})
      EXPECT_EQ((*same_time)[thermal.column("tmp_e" + std::to_string(e) + "_c")],
                row[elements.column("e" + std::to_string(e) + "_c")]);
    ++matched;
  }
  // Guard: start, every 10 ms and the end (about 8 rows), and the tip warmed.
  EXPECT_GE(matched, 6);
  EXPECT_GT(thermal.rows.back()[2], thermal.rows.front()[2]);
  // The last row is the run's end: the final depth in mm, and the power M omega.
  EXPECT_NEAR(thermal.rows.back()[1], 1e3 * kDepth, 1e-9);
  EXPECT_TRUE(test::near_relative(drilling.rows.back()[4],
                                  kTorque * std::abs(r.run->angular_velocity()), 1e-15));
  fs::remove_all(r.dir);
}

TEST(DrillingRun, BuriedElementsLieBelowTheSurface) {
  // At the last heat update an element is buried exactly when its top is at
  // or below the soil surface near the axis.
  const DrillingRun& run = *prescribed_run().run;
  const double tip = run.simulation().tool()->pose.tip_height_m;
  const double surface = run.state().soil_surface_m;
  int buried = 0;
  for (std::size_t e = 0; e < run.rod().element_count(); ++e) {
    EXPECT_EQ(run.buried()[e], tip + 0.005 * static_cast<double>(e + 1) <= surface) << e;
    buried += run.buried()[e] ? 1 : 0;
  }
  // Guard: the surface (particles thrown up around the auger) covers the
  // bit's element and more, but not the whole rod.
  EXPECT_GE(buried, 1);
  EXPECT_LT(buried, kElements / 2);
}

TEST(DrillingRun, StartsInsideAHeatIntervalOfARestoredSample) {
  // A bed stepped 17 steps without a tool: its heat interval (50 steps) is
  // under way when the run starts. The rod's first step spans the particles'
  // whole interval, the source only the run's share of it.
  Simulation bed = make_bed(400, 50);
  for (int s = 0; s < 17; ++s)
    bed.step();
  ASSERT_EQ(bed.steps_since_heat(), 17);
  DrillingRun run(std::move(bed), short_auger(), short_run(TorqueSource::kConstant));
  run.run_until(0.01);
  while (run.simulation().steps_since_heat() != 0)
    run.step();
  const DrillingEnergy e = run.energy();
  EXPECT_TRUE(test::near_relative(e.source_j,
                                  kTorque * std::abs(run.angular_velocity()) * run.time(), 1e-12));
  EXPECT_LE(std::abs(e.balance_error_j), 1e-3 * e.source_j);
  EXPECT_NE(e.tool_heat_j, 0.0);
}

TEST(DrillingRun, AboveTheBedMatchesAStandaloneRod) {
  // The tool starts 50 mm above the bed: no contact, so the rod sees only the
  // source and the environment, as a standalone ToolRod stepped alike.
  DrillingSettings settings = short_run(TorqueSource::kConstant);
  settings.start_tip_height_m = 0.065;
  DrillingRun run(make_bed(200, 50), short_auger(), settings);
  ToolRod standalone(settings.rod, settings.start_tip_height_m);
  const std::vector<double> no_soil(kElements, 0.0);
  const std::unique_ptr<bool[]> none_buried = std::make_unique<bool[]>(kElements);
  const double power = kTorque * std::abs(run.angular_velocity());
  int steps = 0, rod_steps = 0;
  while (!run.finished()) {
    run.step();
    ++steps;
    if (run.simulation().steps_since_heat() != 0)
      continue;
    standalone.step(steps * run.simulation().time_step(), power, no_soil,
                    {none_buried.get(), static_cast<std::size_t>(kElements)},
                    run.simulation().tool()->pose.tip_height_m);
    steps = 0;
    ++rod_steps;
  }
  // Bit for bit: the same operations on the same inputs.
  for (std::size_t e : settings.measurement_elements)
    EXPECT_EQ(run.rod().temperatures_k()[e], standalone.temperatures_k()[e]) << "element " << e;
  EXPECT_EQ(run.rod().ledger().environment_j, standalone.ledger().environment_j);
  // Guard: no contact, nothing buried, many rod steps, the bit warmed.
  EXPECT_EQ(run.simulation().tool_heat_j(), 0.0);
  EXPECT_EQ(std::count(run.buried().begin(), run.buried().end(), true), 0);
  EXPECT_GT(rod_steps, 100);
  EXPECT_GT(run.rod().temperatures_k()[0], 293.0 + 1.0);
}

TEST(DrillingRun, TimeSeriesTorqueIntegratesExactly) {
  // M(t) from 0.2 to 1.0 N m over 0.05 s, then held: the source heat is
  // omega times the integral of M over the run (exact for the linear series).
  DrillingSettings settings = short_run(TorqueSource::kTimeSeries);
  settings.start_tip_height_m = 0.065;
  settings.torque_series = {{0.0, 0.2}, {0.05, 1.0}};
  DrillingRun run(make_bed(200, 50), short_auger(), settings);
  run.run();
  const double t = run.time();
  const double integral = t <= 0.05 ? 0.2 * t + 8.0 * t * t : 0.03 + (t - 0.05) * 1.0;
  EXPECT_TRUE(test::near_relative(run.energy().source_j,
                                  std::abs(run.angular_velocity()) * integral, 1e-12));
  EXPECT_DOUBLE_EQ(run.prescribed_torque_nm(0.025), 0.6);
  EXPECT_DOUBLE_EQ(run.prescribed_torque_nm(1.0), 1.0);
}

TEST(DrillingRun, SettingsAreChecked) {
  DrillingSettings settings;
  EXPECT_NO_THROW(validate(settings));
  // Paper Table 3 defaults: 120 rpm, 50 mm/min, 100 mm.
  EXPECT_DOUBLE_EQ(std::abs(angular_velocity_rad_s(settings)), 4.0 * std::acos(-1.0));
  EXPECT_DOUBLE_EQ(final_tip_height(settings), -0.1);
  settings.feed_m_s = 0.0;
  EXPECT_THROW(validate(settings), std::invalid_argument);
  settings = {};
  settings.measurement_elements = {200};
  EXPECT_THROW(validate(settings), std::invalid_argument);
  settings = {};
  settings.torque_source = TorqueSource::kTimeSeries;
  EXPECT_THROW(validate(settings), std::invalid_argument);
  // A tool whose rod differs from the settings' is refused.
  EXPECT_THROW(DrillingRun(make_bed(200, 50), short_auger(), DrillingSettings{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace cryodrill
