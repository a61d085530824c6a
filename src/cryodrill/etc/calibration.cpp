#include "cryodrill/etc/calibration.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <toml++/toml.h>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <stdexcept>
#include <thread>

#include "cryodrill/io/atomic_file.hpp"
#include "cryodrill/plot/line_chart.hpp"
#include "cryodrill/sample/prepare.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/scenario/build.hpp"
#include "cryodrill/scenario/key_table.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/scenario/toml_reader.hpp"

namespace cryodrill {

namespace {

// More centre points than this add nothing to the fit but runs.
constexpr int kMaxCentrePoints = 100;

[[noreturn]] void bad_key(const std::filesystem::path& file, const std::string& key,
                          const std::string& problem, const toml::node* node = nullptr) {
  if (node != nullptr && node->source().begin.line > 0)
    throw CalibrationError(
        fmt::format("{}:{}: {}: {}", file.string(), node->source().begin.line, key, problem));
  throw CalibrationError(fmt::format("{}: {}: {}", file.string(), key, problem));
}

// Least-squares closeness to the target, with a faint pull to the design
// centre that picks one point among equally close ones.
struct Objective {
  const CalibrationResult* result;
  double target;
  CodedPoint fixed;                 // coded values, used where !free[i]
  std::array<bool, kFactors> free;  // optimised factors
};

CodedPoint full_point(const Objective& o, const std::vector<double>& x) {
  CodedPoint p = o.fixed;
  std::size_t k = 0;
  for (int i = 0; i < kFactors; ++i)
    if (o.free[i])
      p[i] = x[k++];
  return p;
}

double objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  const Objective& o = *static_cast<const Objective*>(data);
  const CodedPoint p = full_point(o, x);
  const double miss = o.result->predict(p) / o.target - 1.0;
  double pull = 0.0;
  for (const double c : x)
    pull += c * c;
  return miss * miss + 1.0e-10 * pull;
}

// Runs `test` on groups of points sharing (G, d), in parallel over groups.
// The workers are std::threads, not an OpenMP team: the engine calls the
// neighbour list's orphaned `omp for` outside its own parallel regions in
// places (measures, preparation), which inside a caller's team would be a
// worksharing construct the team's threads do not all reach. Each worker
// runs its OpenMP regions on one thread; `workers` of them share the groups.
std::vector<double> run_tests(const std::vector<FactorValues>& points, const VirtualEtcTest& test,
                              int workers) {
  std::map<std::pair<double, double>, std::vector<std::size_t>> groups;
  for (std::size_t p = 0; p < points.size(); ++p)
    groups[{points[p][1], points[p][2]}].push_back(p);
  const std::vector<std::pair<std::pair<double, double>, std::vector<std::size_t>>> list(
      groups.begin(), groups.end());
  std::vector<double> etc(points.size(), 0.0);
  std::vector<std::exception_ptr> failures(list.size());
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    omp_set_num_threads(1);
    for (std::size_t g = next++; g < list.size(); g = next++) {
      try {
        std::vector<double> ks;
        for (const std::size_t p : list[g].second)
          ks.push_back(points[p][0]);
        const std::vector<double> values = test(list[g].first.first, list[g].first.second, ks);
        for (std::size_t k = 0; k < ks.size(); ++k)
          etc[list[g].second[k]] = values.at(k);
      } catch (const std::exception& e) {
        // Name the packing: a design of 15 points fails on one.
        failures[g] = std::make_exception_ptr(std::runtime_error(
            fmt::format("the virtual test of the packing with shear modulus {:.4g} Pa and "
                        "diameter {:.4g} m: {}",
                        list[g].first.first, list[g].first.second, e.what())));
      } catch (...) {
        failures[g] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < std::max(1, std::min<int>(workers, static_cast<int>(list.size()))); ++w)
    threads.emplace_back(work);
  for (std::thread& t : threads)
    t.join();
  for (const std::exception_ptr& failure : failures)
    if (failure)
      std::rethrow_exception(failure);
  return etc;
}

// A calibration file is read as a scenario is (scenario/toml_reader.hpp):
// each key is converted and range-checked by a TableReader, and a refusal
// names the file, the line and the key.
std::vector<std::string> read_strings(const TableReader& reader, std::string_view key) {
  std::vector<std::string> out;
  const toml::node& node = reader.require(key);
  const toml::array* array = node.as_array();
  if (array == nullptr)
    fail(reader.origins().where(node), reader.key_path(key),
         "expected an array of strings, got " + type_name(node));
  for (std::size_t i = 0; i < array->size(); ++i)
    out.push_back(
        to_string(reader.origins(), (*array)[i], fmt::format("{}[{}]", reader.key_path(key), i)));
  return out;
}

void read_calibration_scenario(const TableReader& reader, CalibrationSettings& s) {
  if (reader.find("scenario") != nullptr)  // resolved against the file's folder below
    s.scenario = reader.required_string("scenario");
}

void read_zones(const TableReader& reader, CalibrationSettings& s) {
  if (reader.find("zones") != nullptr)
    s.zones = read_strings(reader, "zones");
}

void read_targets(const TableReader& reader, CalibrationSettings& s) {
  const toml::node* node = reader.find("targets_w_mk");
  if (node == nullptr)
    return;
  const toml::array* array = node->as_array();
  if (array == nullptr)
    fail(reader.origins().where(*node), "targets_w_mk",
         "expected an array of numbers, got " + type_name(*node));
  for (std::size_t i = 0; i < array->size(); ++i)
    s.targets_w_mk.push_back(
        to_number(reader.origins(), (*array)[i], fmt::format("targets_w_mk[{}]", i), kPositive));
}

void read_target_names(const TableReader& reader, CalibrationSettings& s) {
  if (reader.find("target_names") != nullptr)
    s.target_names = read_strings(reader, "target_names");
}

void read_method(const TableReader& reader, CalibrationSettings& s) {
  if (reader.find("method") == nullptr)
    return;
  try {
    s.etc.method = etc_method_from_string(reader.required_string("method"));
  } catch (const std::invalid_argument& error) {
    fail(reader.origins().where(*reader.find("method")), "method", error.what());
  }
}

// [factors.<name>]: range = [low, high], 0 < low < high, and optionally a
// fixed value within it.
void read_factors(const TableReader& reader, CalibrationSettings& s) {
  const toml::table* factors = reader.subtable("factors");
  if (factors == nullptr)
    return;
  const std::vector<std::string_view> names(kFactorNames.begin(), kFactorNames.end());
  const TableReader factors_reader(reader.origins(), *factors, "factors", names, "factors");
  for (int i = 0; i < kFactors; ++i) {
    const toml::table* table = factors_reader.subtable(kFactorNames[i]);
    if (table == nullptr)
      continue;
    const TableReader factor(reader.origins(), *table, factors_reader.key_path(kFactorNames[i]),
                             {"range", "fixed"});
    const auto range = to_numbers<2>(reader.origins(), factor.require("range"),
                                     factor.key_path("range"), kPositive);
    if (!(range[1] > range[0]))
      fail(reader.origins().where(*factor.find("range")), factor.key_path("range"),
           fmt::format("must be [low, high] with low < high (got [{}, {}])", range[0], range[1]));
    CalibrationFactor& f = s.factors[i];
    f.low = range[0];
    f.high = range[1];
    if (factor.find("fixed") != nullptr)
      f.fixed = factor.required_number("fixed", {f.low, true, f.high, true});
  }
}

const std::vector<Key<CalibrationSettings>>& calibration_keys() {
  static const std::vector<Key<CalibrationSettings>> keys = {
      {.name = "scenario", .read = read_calibration_scenario},
      {.name = "material", .field = &CalibrationSettings::material},
      {.name = "zones", .read = read_zones},
      {.name = "targets_w_mk", .read = read_targets},
      {.name = "target_names", .read = read_target_names},
      {.name = "centre_points",
       .field = &CalibrationSettings::centre_points,
       .integers = {.min = 1, .max = kMaxCentrePoints}},
      {.name = "log_scale", .field = &CalibrationSettings::log_scale},
      {.name = "method", .read = read_method},
      {.name = "line_power_w_m",
       .field = +[](CalibrationSettings& s) -> double& { return s.etc.hotwire.line_power_w_m; },
       .bounds = kPositive},
      {.name = "source_radius_m",
       .field = +[](CalibrationSettings& s) -> double& { return s.etc.hotwire.source_radius_m; },
       .bounds = kNonNegative},
      {.name = "factors", .read = read_factors},
  };
  return keys;
}

}  // namespace

CalibrationSettings load_calibration_file(const std::filesystem::path& path) {
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw CalibrationError(
        fmt::format("{}:{}: {}", path.string(), e.source().begin.line, e.description()));
  }
  CalibrationSettings s;
  s.source = path;
  try {
    const Origins origins(path.string());
    const auto& keys = calibration_keys();
    read_keys(TableReader(origins, root, "", key_names(keys), "at the top level"), keys, s);
  } catch (const ScenarioError& error) {
    throw CalibrationError(error.what());
  }

  // What must be there, which no line can point at when it is not.
  if (s.scenario.empty())
    bad_key(path, "scenario", "required");
  s.scenario = (std::filesystem::absolute(path).parent_path() / s.scenario).lexically_normal();
  if (s.targets_w_mk.empty())
    bad_key(path, "targets_w_mk", "at least one target is required", root.get("targets_w_mk"));
  if (!s.target_names.empty() && s.target_names.size() != s.targets_w_mk.size())
    bad_key(path, "target_names", "one name per target", root.get("target_names"));
  for (int i = 0; i < kFactors; ++i)
    if (s.factors[i].high <= 0.0)
      bad_key(path, std::string("factors.") + kFactorNames[i], "required (range = [low, high])");

  // The scenario, its material and zones, checked now rather than when the
  // first virtual test needs them.
  Scenario scenario;
  try {
    scenario = load_scenario_file(s.scenario);
  } catch (const ScenarioError& error) {
    bad_key(path, "scenario", error.what(), root.get("scenario"));
  }
  if (std::none_of(scenario.materials.begin(), scenario.materials.end(),
                   [&](const MaterialSettings& m) { return m.name == s.material; }))
    bad_key(path, "material",
            fmt::format("\"{}\" is not a [[material]] of {}", s.material, s.scenario.string()),
            root.get("material"));
  for (const std::string& zone : s.zones)
    if (!scenario.sample ||
        std::none_of(scenario.sample->zones.begin(), scenario.sample->zones.end(),
                     [&](const SampleZoneSettings& z) { return z.name == zone; }))
      bad_key(path, "zones",
              fmt::format("\"{}\" is not a [[sample.zone]] of {}", zone, s.scenario.string()),
              root.get("zones"));
  return s;
}

CalibrationResult calibrate(const CalibrationSettings& settings, const VirtualEtcTest& test,
                            bool parallel) {
  const int workers = parallel ? omp_get_max_threads() : 1;
  CalibrationResult result;
  const CompositeDesign design = central_composite_design(settings.centre_points);
  result.alpha = design.alpha;
  result.log_scale = settings.log_scale;
  const bool log_scale = settings.log_scale;

  // The design in the factors' units, and its virtual tests.
  std::vector<FactorValues> values;
  for (std::size_t p = 0; p < design.points.size(); ++p) {
    DesignRun run;
    run.kind = design.kinds[p];
    run.coded = design.points[p];
    for (int i = 0; i < kFactors; ++i)
      run.values[i] = settings.factors[i].decode(run.coded[i], design.alpha, log_scale);
    values.push_back(run.values);
    result.design.push_back(run);
  }
  const std::vector<double> simulated = run_tests(values, test, workers);

  // The response surface.
  for (std::size_t p = 0; p < result.design.size(); ++p)
    result.design[p].simulated_w_mk = simulated[p];
  std::vector<double> response = simulated;
  if (log_scale)
    for (double& y : response) {
      if (!(y > 0.0))
        throw std::runtime_error("calibration: a virtual test gave no positive ETC");
      y = std::log(y);
    }
  result.surface = fit_quadratic_surface(design.points, response);
  for (DesignRun& run : result.design)
    run.predicted_w_mk = result.predict(run.coded);

  // The closest factors to each target, inside the ranges.
  std::vector<FactorValues> optima;
  for (std::size_t t = 0; t < settings.targets_w_mk.size(); ++t) {
    Objective o{&result, settings.targets_w_mk[t], {}, {}};
    std::vector<double> lower, upper, x;
    for (int i = 0; i < kFactors; ++i) {
      const CalibrationFactor& f = settings.factors[i];
      o.free[i] = !f.fixed;
      o.fixed[i] = f.fixed ? f.encode(*f.fixed, design.alpha, log_scale) : 0.0;
      if (o.free[i]) {
        lower.push_back(-design.alpha);
        upper.push_back(design.alpha);
        x.push_back(0.0);
      }
    }
    CalibratedTarget target;
    target.name = t < settings.target_names.size() ? settings.target_names[t]
                                                   : fmt::format("target {}", t + 1);
    target.target_w_mk = settings.targets_w_mk[t];
    if (!x.empty()) {
      nlopt::opt optimiser(x.size() == 1 ? nlopt::LN_COBYLA : nlopt::LN_BOBYQA,
                           static_cast<unsigned>(x.size()));
      optimiser.set_lower_bounds(lower);
      optimiser.set_upper_bounds(upper);
      optimiser.set_min_objective(objective, &o);
      optimiser.set_xtol_abs(1.0e-10);
      optimiser.set_ftol_abs(1.0e-20);
      optimiser.set_maxeval(20000);
      double best = 0.0;
      try {
        optimiser.optimize(x, best);
      } catch (const nlopt::roundoff_limited&) {
        // the point reached is as good as round-off allows
      }
    }
    target.coded = full_point(o, x);
    for (int i = 0; i < kFactors; ++i)
      target.values[i] = settings.factors[i].fixed
                             ? *settings.factors[i].fixed
                             : settings.factors[i].decode(target.coded[i], design.alpha, log_scale);
    target.predicted_w_mk = result.predict(target.coded);
    optima.push_back(target.values);
    result.targets.push_back(target);
  }

  // One more virtual test at each optimum.
  const std::vector<double> verified = run_tests(optima, test, workers);
  for (std::size_t t = 0; t < result.targets.size(); ++t) {
    result.targets[t].verified_w_mk = verified[t];
    result.targets[t].verified_error = verified[t] / result.targets[t].target_w_mk - 1.0;
  }
  return result;
}

VirtualEtcTest scenario_virtual_test(const CalibrationSettings& settings) {
  // Which keys carry G, d and k in the scenario.
  const Scenario base = load_scenario_file(settings.scenario);
  int material = -1;
  for (std::size_t m = 0; m < base.materials.size(); ++m)
    if (base.materials[m].name == settings.material)
      material = static_cast<int>(m);
  if (material < 0)
    throw std::runtime_error(fmt::format("{}: material \"{}\" is not in {}",
                                         settings.source.string(), settings.material,
                                         settings.scenario.string()));
  std::vector<std::string> diameter_keys;
  if (base.sample && base.sample->from.empty()) {
    for (std::size_t z = 0; z < base.sample->zones.size(); ++z) {
      const SampleZoneSettings& zone = base.sample->zones[z];
      const bool listed = settings.zones.empty()
                              ? zone.material == settings.material
                              : std::find(settings.zones.begin(), settings.zones.end(),
                                          zone.name) != settings.zones.end();
      if (!listed)
        continue;
      if (zone.diameter_m <= 0.0)
        throw std::runtime_error(fmt::format(
            "{}: zone \"{}\" has a size distribution: the diameter factor needs equal spheres",
            settings.scenario.string(), zone.name));
      diameter_keys.push_back(fmt::format("sample.zone.{}.diameter_m", z));
    }
  } else if (base.particles.generate) {
    diameter_keys.push_back("particles.generate.diameter_m");
  }
  if (diameter_keys.empty())
    throw std::runtime_error(fmt::format(
        "{}: the diameter factor needs a [sample] to prepare (zones of diameter_m) or generated "
        "particles; {} has neither",
        settings.source.string(), settings.scenario.string()));
  const std::filesystem::path scenario_path = settings.scenario;
  const EtcOptions options = settings.etc;

  return [=](double shear_modulus, double diameter, const std::vector<double>& conductivities) {
    std::vector<std::string> overrides = {
        fmt::format("material.{}.shear_modulus_pa={:.17e}", material, shear_modulus)};
    for (const std::string& key : diameter_keys)
      overrides.push_back(fmt::format("{}={:.17e}", key, diameter));

    // The packing, once for every conductivity.
    const Scenario scenario = load_scenario_file(scenario_path, overrides);
    std::optional<SimulationSnapshot> prepared;
    if (scenario.sample)
      prepared = prepare_sample(scenario).snapshot;
    std::vector<double> etc;
    for (const double k : conductivities) {
      std::vector<std::string> with_k = overrides;
      with_k.push_back(fmt::format("material.{}.conductivity_w_mk={:.17e}", material, k));
      const Scenario s = load_scenario_file(scenario_path, with_k);
      if (prepared) {
        Simulation sim(build_material_table(s), prepared->particles, prepared->walls,
                       simulation_config(s));
        sim.restore(*prepared);
        etc.push_back(measure_etc(sim, options).etc_w_mk);
      } else {
        etc.push_back(measure_etc(build_simulation(s), options).etc_w_mk);
      }
    }
    return etc;
  };
}

std::string calibration_markdown(const CalibrationSettings& settings,
                                 const CalibrationResult& result) {
  std::string md = fmt::format(
      "# Calibration of {}\n\n"
      "Scenario `{}`, {} virtual ETC tests; central composite design (rotatable, inscribed, "
      "alpha = {:.4f}, {} centre point(s)); quadratic response surface in {} with R² = {:.6f}, "
      "RMS residual {:.3g}.\n\n"
      "| target | ETC target (W/mK) | k (W/mK) | G (Pa) | d (mm) | predicted (W/mK) | verified "
      "(W/mK) | error |\n|---|---|---|---|---|---|---|---|\n",
      settings.material, settings.scenario.filename().string(), to_string(settings.etc.method),
      result.alpha, settings.centre_points,
      settings.log_scale ? "ln ETC against ln factors" : "ETC against the factors",
      result.surface.r2, result.surface.rms_residual);
  for (const CalibratedTarget& t : result.targets)
    md += fmt::format("| {} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:+.2f} % |\n",
                      t.name, t.target_w_mk, t.values[0], t.values[1], 1e3 * t.values[2],
                      t.predicted_w_mk, t.verified_w_mk, 100.0 * t.verified_error);
  md +=
      "\n## Design\n\n| point | k (W/mK) | G (Pa) | d (mm) | simulated (W/mK) | predicted "
      "(W/mK) |\n|---|---|---|---|---|---|\n";
  for (const DesignRun& r : result.design)
    md += fmt::format("| {} | {:.4g} | {:.4g} | {:.4g} | {:.5g} | {:.5g} |\n", r.kind, r.values[0],
                      r.values[1], 1e3 * r.values[2], r.simulated_w_mk, r.predicted_w_mk);
  return md;
}

void write_calibration_report(const std::filesystem::path& directory,
                              const CalibrationSettings& settings,
                              const CalibrationResult& result) {
  std::filesystem::create_directories(directory);

  // JSON: the settings, the design, the surface and the targets.
  nlohmann::ordered_json j;
  j["scenario"] = settings.scenario.string();
  j["material"] = settings.material;
  j["method"] = to_string(settings.etc.method);
  j["design"]["type"] = "central composite, rotatable, inscribed";
  j["design"]["alpha"] = result.alpha;
  for (int i = 0; i < kFactors; ++i) {
    j["factors"][kFactorNames[i]]["range"] = {settings.factors[i].low, settings.factors[i].high};
    if (settings.factors[i].fixed)
      j["factors"][kFactorNames[i]]["fixed"] = *settings.factors[i].fixed;
  }
  for (const DesignRun& r : result.design)
    j["design"]["points"].push_back({{"kind", r.kind},
                                     {"coded", r.coded},
                                     {"conductivity_w_mk", r.values[0]},
                                     {"shear_modulus_pa", r.values[1]},
                                     {"diameter_m", r.values[2]},
                                     {"simulated_etc_w_mk", r.simulated_w_mk},
                                     {"predicted_etc_w_mk", r.predicted_w_mk}});
  j["response_surface"]["terms"] = {"1", "k", "G", "d", "k^2", "G^2", "d^2", "k G", "k d", "G d"};
  j["response_surface"]["units"] = settings.log_scale ? "ln(ETC / (W/mK)) against coded ln(factors)"
                                                      : "ETC in W/mK against coded factors";
  j["response_surface"]["coefficients"] = result.surface.coefficients;
  j["response_surface"]["r2"] = result.surface.r2;
  j["response_surface"]["rms_residual"] = result.surface.rms_residual;
  j["response_surface"]["residuals"] = result.surface.residuals;
  for (const CalibratedTarget& t : result.targets)
    j["targets"].push_back({{"name", t.name},
                            {"target_etc_w_mk", t.target_w_mk},
                            {"conductivity_w_mk", t.values[0]},
                            {"shear_modulus_pa", t.values[1]},
                            {"diameter_m", t.values[2]},
                            {"predicted_etc_w_mk", t.predicted_w_mk},
                            {"verified_etc_w_mk", t.verified_w_mk},
                            {"verified_error", t.verified_error}});
  write_file_atomically(directory / "calibration.json", j.dump(2) + "\n");
  write_file_atomically(directory / "calibration.md", calibration_markdown(settings, result));

  // Predicted against simulated ETC: design points and verifications as
  // dots (single points between gaps), and the line of equality.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  plot::LineSeries design{"design points", {}, {}}, verified{"verification", {}, {}};
  double lo = std::numeric_limits<double>::max(), hi = 0.0;
  for (const DesignRun& r : result.design) {
    design.x.insert(design.x.end(), {r.simulated_w_mk, nan});
    design.y.insert(design.y.end(), {r.predicted_w_mk, nan});
    lo = std::min({lo, r.simulated_w_mk, r.predicted_w_mk});
    hi = std::max({hi, r.simulated_w_mk, r.predicted_w_mk});
  }
  for (const CalibratedTarget& t : result.targets) {
    verified.x.insert(verified.x.end(), {t.verified_w_mk, nan});
    verified.y.insert(verified.y.end(), {t.predicted_w_mk, nan});
    lo = std::min({lo, t.verified_w_mk, t.predicted_w_mk});
    hi = std::max({hi, t.verified_w_mk, t.predicted_w_mk});
  }
  plot::LineChart chart;
  chart.title = "Response surface: predicted against simulated ETC";
  chart.x_label = "simulated ETC (W/mK)";
  chart.y_label = "predicted ETC (W/mK)";
  chart.series = {plot::LineSeries{"equality", {lo, hi}, {lo, hi}}, design, verified};
  plot::write_line_chart_png(directory / "calibration.png", chart);
}

}  // namespace cryodrill
