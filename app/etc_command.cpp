// cryodrill etc: the effective thermal conductivity of a scenario's packing,
// by a virtual steady-plates or transient hot-wire test (docs/etc.md).
#include <fmt/format.h>

#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "cryodrill/etc/virtual_etc.hpp"
#include "cryodrill/sample/bed_geometry.hpp"
#include "cryodrill/sample/sample_cache.hpp"

namespace cryodrill::cli {

namespace {

struct EtcArguments {
  std::string scenario;
  std::string method = "steady";
  std::string json;
  double line_power_w_m = 1.0;
  double source_radius_m = 0.0;
  double z_min_m = -std::numeric_limits<double>::infinity();
  double z_max_m = std::numeric_limits<double>::infinity();
  double below_surface_m = 0.0;  // > 0: the band from this far below the surface to the surface
  double lateral_radius_m = 0.0;
  int slabs = 5;
  int threads = 0;
  std::vector<std::string> overrides;
};

void etc_command(const EtcArguments& args) {
  const Scenario loaded = load_scenario_or_demo(args.scenario, args.overrides);
  set_threads(args.threads, loaded);
  // A sample to prepare is prepared once and cached, as for `run`.
  const Scenario scenario = with_prepared_sample(loaded, default_sample_cache(), &std::cerr);
  EtcOptions options;
  options.method = etc_method_from_string(args.method);
  options.steady.slabs = args.slabs;
  options.hotwire.line_power_w_m = args.line_power_w_m;
  options.hotwire.source_radius_m = args.source_radius_m;
  options.hotwire.z_min_m = args.z_min_m;
  options.hotwire.z_max_m = args.z_max_m;
  options.hotwire.lateral_radius_m = args.lateral_radius_m;
  const Simulation sim = etc_simulation(scenario);
  if (args.below_surface_m > 0.0) {
    if (!scenario.sample)
      throw std::runtime_error("--below-surface needs a scenario with a [sample]");
    const ParticleStore& p = sim.particles();
    const double surface =
        surface_height(p.position, p.radius, scenario.sample->container_radius_m);
    options.hotwire.z_min_m = surface - args.below_surface_m;
    options.hotwire.z_max_m = surface;
    std::cout << fmt::format("the band: {:.2f} to {:.2f} mm (the surface)\n",
                             1e3 * options.hotwire.z_min_m, 1e3 * surface);
  }
  const EtcResult result = measure_etc(sim, options);
  std::cout << args.scenario << ":\n" << etc_summary(result);
  if (!args.json.empty()) {
    write_etc_json(args.json, result);
    std::cout << fmt::format("  written: {}\n", args.json);
  }
}

}  // namespace

void add_etc_command(CLI::App& app) {
  auto args = std::make_shared<EtcArguments>();
  CLI::App* etc = app.add_subcommand(
      "etc", "Measure the effective thermal conductivity of a scenario's packing");
  etc->add_option("scenario", args->scenario,
                  "Scenario TOML file: its particles (or prepared sample) and walls; for steady, "
                  "two parallel plane walls with temperature_c are the plates")
      ->required()
      ->check(CLI::ExistingFile);
  etc->add_option("--method", args->method,
                  "steady (plates, direct solve) or hotwire (line source)")
      ->check(CLI::IsMember({"steady", "hotwire"}))
      ->capture_default_str();
  etc->add_option("--json", args->json, "Write the result as JSON to this file");
  etc->add_option("--line-power", args->line_power_w_m, "hotwire: power per unit length, W/m")
      ->check(kFiniteNumber)
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  etc->add_option("--source-radius", args->source_radius_m,
                  "hotwire: particles with centres within this distance of the axis are heated, "
                  "m (default: one mean diameter)")
      ->check(kFiniteNumber)
      ->check(CLI::PositiveNumber);
  CLI::Option* z_min =
      etc->add_option("--z-min", args->z_min_m,
                      "hotwire: measure the band of particles with centres above this height, m "
                      "(with --z-max; its contacts with the rest are cut)")
          ->check(kFiniteNumber);
  CLI::Option* z_max =
      etc->add_option("--z-max", args->z_max_m, "hotwire: ... and below this height, m")
          ->check(kFiniteNumber);
  etc->add_option("--below-surface", args->below_surface_m,
                  "hotwire: measure the band from this far below the sample's surface (where its "
                  "solid fraction falls to half) to the surface, m; instead of --z-min/--z-max")
      ->check(kFiniteNumber)
      ->check(CLI::PositiveNumber)
      ->excludes(z_min)
      ->excludes(z_max);
  etc->add_option("--lateral-radius", args->lateral_radius_m,
                  "hotwire: the radius the window ends within, and whose particles give the heat "
                  "capacity, m (default: the bed's; the core of a zoned sample: its radius)")
      ->check(kFiniteNumber)
      ->check(CLI::PositiveNumber);
  etc->add_option("--slabs", args->slabs, "steady: interior slabs for the uncertainty")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  etc->add_option("--threads", args->threads, "OpenMP threads (default: scenario, then OpenMP's)")
      ->check(kThreadCount);
  etc->add_option("--set", args->overrides, "Override a scenario key: KEY=VALUE (repeatable)");
  etc->callback([args] { etc_command(*args); });
}

}  // namespace cryodrill::cli
