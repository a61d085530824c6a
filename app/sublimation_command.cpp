// cryodrill sublimation: the ice lost by a soil held at one temperature for a
// while (the paper's section 5.2 estimate), from the model in
// cryodrill/ice/sublimation.hpp. docs/ice.md describes it.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "cryodrill/ice/sublimation.hpp"

namespace cryodrill::cli {

namespace {

struct SublimationArguments {
  double temperature_c = 0.0;
  double minutes = 0.0;
  double ice_vol_pct = 0.0;
  double ice_wt_pct = 0.0;
  bool json = false;
  SublimationSettings settings;
  // The two ice-content options, to tell which one was given.
  CLI::Option* vol_option = nullptr;
  CLI::Option* wt_option = nullptr;
};

// A number as JSON: shortest round-trip form; JSON has no infinity, so null.
std::string json_number(double value) {
  return std::isfinite(value) ? fmt::format("{}", value) : "null";
}

void sublimation_command(const SublimationArguments& args) {
  const bool by_volume = args.vol_option->count() > 0;
  if (by_volume == (args.wt_option->count() > 0))
    throw std::invalid_argument("give the ice content once: --ice-vol-pct or --ice-wt-pct");
  validate(args.settings);
  if (!(args.temperature_c > -kCelsiusToKelvin))
    throw std::invalid_argument(
        fmt::format("--temperature-c: must be above -273.15 (got {})", args.temperature_c));

  // Both ice contents, one given and one derived, as fractions.
  const double given = (by_volume ? args.ice_vol_pct : args.ice_wt_pct) / 100.0;
  if (!(given > 0.0 && given <= 1.0))
    throw std::invalid_argument(fmt::format("{}: must be in (0, 100] (got {})",
                                            by_volume ? "--ice-vol-pct" : "--ice-wt-pct",
                                            given * 100.0));
  const double volume_fraction =
      by_volume ? given : ice_volume_fraction_from_mass_fraction(given, args.settings);
  const double mass_fraction =
      by_volume ? ice_mass_fraction_from_volume_fraction(given, args.settings) : given;

  const IceLossEstimate loss = estimate_ice_loss(
      args.temperature_c + kCelsiusToKelvin, args.minutes * 60.0, volume_fraction, args.settings);

  if (args.json) {
    const SublimationSettings& s = args.settings;
    std::cout << fmt::format(
        "{{\"loss_pct\": {}, \"temperature_c\": {}, \"minutes\": {}, \"ice_vol_pct\": {}, "
        "\"ice_wt_pct\": {}, \"ice_given_as\": \"{}\", \"vapour_pressure_pa\": {}, "
        "\"flux_kg_m2_s\": {}, \"time_to_full_loss_min\": {}, \"coefficient\": {}, "
        "\"exposed_area_per_volume_m2_m3\": {}, \"ice_density_kg_m3\": {}, "
        "\"grain_density_kg_m3\": {}}}\n",
        json_number(loss.loss_pct), json_number(args.temperature_c), json_number(args.minutes),
        json_number(100.0 * volume_fraction), json_number(100.0 * mass_fraction),
        by_volume ? "vol_pct" : "wt_pct", json_number(loss.vapour_pressure_pa),
        json_number(loss.flux_kg_m2_s), json_number(loss.time_to_full_loss_s / 60.0),
        json_number(s.coefficient), json_number(s.exposed_area_per_volume_m2_m3),
        json_number(s.ice_density_kg_m3), json_number(s.grain_density_kg_m3));
    return;
  }

  const std::string gone = std::isfinite(loss.time_to_full_loss_s)
                               ? fmt::format("{:.3g} min", loss.time_to_full_loss_s / 60.0)
                               : std::string("never");
  std::cout << fmt::format(
      "ice lost: {:.3g} % of the ice in {:g} min at {:g} C ({:.3g} vol% = {:.3g} wt% ice)\n"
      "  vapour pressure {:.4g} Pa, free-sublimation flux {:.4g} kg/(m^2 s), all gone after "
      "{}\n",
      loss.loss_pct, args.minutes, args.temperature_c, 100.0 * volume_fraction,
      100.0 * mass_fraction, loss.vapour_pressure_pa, loss.flux_kg_m2_s, gone);
}

}  // namespace

void add_sublimation_command(CLI::App& app) {
  auto args = std::make_shared<SublimationArguments>();
  CLI::App* sub = app.add_subcommand(
      "sublimation", "Ice lost by sublimation from a soil held at one temperature (docs/ice.md)");
  sub->add_option("--temperature-c", args->temperature_c, "Soil temperature, degrees C")
      ->required();
  sub->add_option("--minutes", args->minutes, "Time held at that temperature, min")
      ->required()
      ->check(CLI::NonNegativeNumber);
  args->vol_option = sub->add_option("--ice-vol-pct", args->ice_vol_pct,
                                     "Ice content, % of the particle (grains + ice) volume");
  args->wt_option = sub->add_option("--ice-wt-pct", args->ice_wt_pct,
                                    "Ice content, % of the particle (grains + ice) mass");
  args->vol_option->excludes(args->wt_option);
  sub->add_flag("--json", args->json, "Print one JSON object instead of text");

  // The model's parameters (defaults: SublimationSettings).
  SublimationSettings& s = args->settings;
  sub->add_option("--coefficient", s.coefficient, "Sublimation coefficient alpha, in (0, 1]")
      ->capture_default_str();
  sub->add_option("--exposed-area", s.exposed_area_per_volume_m2_m3,
                  "Effective exposed ice area per soil volume, m^2/m^3")
      ->capture_default_str();
  sub->add_option("--ice-density", s.ice_density_kg_m3, "Ice density, kg/m^3")
      ->capture_default_str();
  sub->add_option("--grain-density", s.grain_density_kg_m3,
                  "Dry grain density, kg/m^3 (for wt% <-> vol%)")
      ->capture_default_str();
  sub->callback([args] { sublimation_command(*args); });
}

}  // namespace cryodrill::cli
