#include "cryodrill/driver/drilling_record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cryodrill/math/units.hpp"

namespace cryodrill {

using json = nlohmann::json;

const std::vector<std::string>& soil_columns() {
  static const std::vector<std::string> columns = {
      "time_s",           "depth_mm",           "sample_mean_c",
      "sample_max_c",     "soil_max_c",         "active_particles",
      "sample_particles", "sample_ice_lost_kg", "sample_ice_lost_pct",
      "soil_ice_lost_kg", "soil_ice_lost_pct"};
  return columns;
}

namespace {

double celsius(double kelvin) {
  return kelvin - kCelsiusToKelvin;
}

json value(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

double number(const json& j) {
  return j.is_null() ? -std::numeric_limits<double>::infinity() : j.get<double>();
}

}  // namespace

DrillingRecord::DrillingRecord(const DrillingRun& run, std::size_t field, const ToolSettings& tool,
                               const std::filesystem::path& dir, const json* saved)
    : field_(field),
      region_(sample_region(tool, *run.simulation().tool())),
      tmp_peaks_(run.heat(field).settings().measurement_elements.size()) {
  if (saved == nullptr) {
    soil_csv_.emplace(dir / "soil.csv", soil_columns());
    return;
  }
  const json& s = *saved;
  soil_csv_.emplace(dir / "soil.csv", soil_columns(), s.at("soil_rows").get<std::size_t>());
  const auto peak = [](const json& p) { return Peak{number(p[0]), p[1]}; };
  for (std::size_t k = 0; k < tmp_peaks_.size(); ++k)
    tmp_peaks_[k] = peak(s.at("tmp_peaks")[k]);
  sample_mean_peak_ = peak(s.at("sample_mean_peak"));
  sample_max_peak_ = peak(s.at("sample_max_peak"));
  soil_max_peak_ = peak(s.at("soil_max_peak"));
  const json& last = s.at("last");
  last_ = {last[0], number(last[1]), number(last[2]), number(last[3])};
  torque_sum_ = s.at("torque")[0];
  torque_max_ = number(s.at("torque")[1]);
  rows_ = s.at("rows");
}

json DrillingRecord::state() const {
  const auto peak = [](const Peak& p) { return json{value(p.value), p.time_s}; };
  json tmps = json::array();
  for (const Peak& p : tmp_peaks_)
    tmps.push_back(peak(p));
  return {{"soil_rows", soil_csv_->rows()},
          {"tmp_peaks", tmps},
          {"sample_mean_peak", peak(sample_mean_peak_)},
          {"sample_max_peak", peak(sample_max_peak_)},
          {"soil_max_peak", peak(soil_max_peak_)},
          {"last",
           {last_.sample_particles, value(last_.sample_mean_k), value(last_.sample_max_k),
            value(last_.soil_max_k)}},
          {"torque", {torque_sum_, value(torque_max_)}},
          {"rows", rows_}};
}

void DrillingRecord::heat_update(const DrillingRun& run) {
  const DrillingHeat& heat = run.heat(field_);
  const std::vector<std::size_t>& tmps = heat.settings().measurement_elements;
  for (std::size_t k = 0; k < tmps.size(); ++k)
    tmp_peaks_[k].add(heat.rod().temperatures_k()[tmps[k]], run.physical_time());
}

void DrillingRecord::row(const DrillingRun& run, const IceInventory& ice) {
  const Simulation& sim = run.simulation();
  const DrillingState& state = run.heat(field_).state();
  const std::vector<bool> in_sample = in_sample_region(sim.particles(), *sim.tool(), region_);
  last_ = soil_state(sim.particles(), sim.field_temperatures(field_), in_sample);
  const IceInventory::Totals sample_ice = ice.totals(sim.particles(), &in_sample);
  const IceInventory::Totals soil_ice = ice.totals(sim.particles());
  const double t = run.physical_time();
  if (last_.sample_particles > 0) {
    sample_mean_peak_.add(last_.sample_mean_k, t);
    sample_max_peak_.add(last_.sample_max_k, t);
  }
  soil_max_peak_.add(last_.soil_max_k, t);
  torque_sum_ += state.torque_nm;
  ++rows_;
  torque_max_ = std::max(torque_max_, state.torque_nm);
  const double sample_mean = last_.sample_particles > 0 ? celsius(last_.sample_mean_k) : NAN;
  const double sample_max = last_.sample_particles > 0 ? celsius(last_.sample_max_k) : NAN;
  soil_csv_->add_row({t, 1e3 * state.depth_m, sample_mean, sample_max, celsius(last_.soil_max_k),
                      static_cast<double>(sim.active_particles()),
                      static_cast<double>(last_.sample_particles), sample_ice.lost_kg,
                      sample_ice.lost_pct, soil_ice.lost_kg, soil_ice.lost_pct});
}

std::vector<bool> DrillingRecord::sample_mask(const DrillingRun& run) const {
  return in_sample_region(run.simulation().particles(), *run.simulation().tool(), region_);
}

json DrillingRecord::summary(const DrillingRun& run) const {
  const DrillingHeat& heat = run.heat(field_);
  json j;
  j["time_s"] = run.physical_time();
  j["depth_mm"] = 1e3 * heat.state().depth_m;
  j["feed_end_s"] = TimeScale{run.settings().time_scale}.physical_time_s(run.feed_end_s());
  json tmps = json::object();
  const std::vector<std::size_t>& elements = heat.settings().measurement_elements;
  for (std::size_t k = 0; k < elements.size(); ++k)
    tmps[fmt::format("tmp_e{}_c", elements[k] + 1)] = {
        {"final_c", celsius(heat.rod().temperatures_k()[elements[k]])},
        {"peak_c", celsius(tmp_peaks_[k].value)},
        {"peak_time_s", tmp_peaks_[k].time_s}};
  j["tmp"] = tmps;
  const auto or_null = [](const Peak& peak) {
    return std::isfinite(peak.value) ? json(celsius(peak.value)) : json(nullptr);
  };
  j["sample"] = {
      {"region_m",
       {{"z_min", region_.z_min_m}, {"z_max", region_.z_max_m}, {"radius", region_.radius_m}}},
      {"particles_final", last_.sample_particles},
      {"final_mean_c",
       last_.sample_particles > 0 ? json(celsius(last_.sample_mean_k)) : json(nullptr)},
      {"final_max_c",
       last_.sample_particles > 0 ? json(celsius(last_.sample_max_k)) : json(nullptr)},
      {"peak_mean_c", or_null(sample_mean_peak_)},
      {"peak_mean_time_s", sample_mean_peak_.time_s},
      {"peak_max_c", or_null(sample_max_peak_)},
      {"peak_max_time_s", sample_max_peak_.time_s}};
  j["soil_max_c"] = or_null(soil_max_peak_);
  j["torque_nm"] = {{"mean_of_rows", rows_ > 0 ? torque_sum_ / rows_ : 0.0},
                    {"max_of_rows", torque_max_}};
  const DrillingEnergy e = heat.energy(run.simulation());
  j["energy_j"] = {{"source", e.source_j},
                   {"soil_to_tool", e.soil_exchange_j},
                   {"environment_to_tool", e.environment_j},
                   {"walls_to_soil", e.walls_j},
                   {"tool_stored", e.tool_stored_j},
                   {"soil_stored", e.soil_stored_j},
                   {"balance_error", e.balance_error_j}};
  j["energy_balance_error_of_source"] =
      e.source_j != 0.0 ? json(std::abs(e.balance_error_j) / std::abs(e.source_j)) : json(nullptr);
  return j;
}

}  // namespace cryodrill
