// What a drilling run's driver records beyond the DrillingRun's own CSV files
// (drilling/drilling_run.hpp): soil.csv, one row per output.timeseries_every_s
// (the sample's mean and maximum, the soil's maximum, the ice lost), and the
// peaks that summary.json reports (the TMPs at every heat update, the
// sample's and the soil's temperatures at every row, the torque).
#pragma once

#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/ice/ice_inventory.hpp"
#include "cryodrill/io/csv_table.hpp"

namespace cryodrill {

// The header of soil.csv (units in every name).
const std::vector<std::string>& soil_columns();

// A running peak and when it happened.
struct Peak {
  double value = -std::numeric_limits<double>::infinity();
  double time_s = 0.0;
  void add(double v, double t) {
    if (v > value) {
      value = v;
      time_s = t;
    }
  }
};

class DrillingRecord {
 public:
  // The record of thermal field `field` of `run` (0: the particles' own). A
  // fresh record starts soil.csv in `dir`; resuming, `saved` is what state()
  // gave at the checkpoint and soil.csv is cut back to its rows.
  DrillingRecord(const DrillingRun& run, std::size_t field, const ToolSettings& tool,
                 const std::filesystem::path& dir, const nlohmann::json* saved);

  // For a checkpoint. Doubles round trip exactly through JSON, which has no
  // infinity: a peak not yet seen is stored as null.
  nlohmann::json state() const;

  // At every heat update: the TMP peaks.
  void heat_update(const DrillingRun& run);
  // A row of soil.csv, and the sample's and soil's peaks.
  void row(const DrillingRun& run, const IceInventory& ice);

  // The sample region, in the tool's frame.
  const SampleRegion& region() const { return region_; }
  // Which particles are in the sample now (store order).
  std::vector<bool> sample_mask(const DrillingRun& run) const;
  // summary.json's "drilling".
  nlohmann::json summary(const DrillingRun& run) const;

 private:
  std::size_t field_ = 0;
  SampleRegion region_;
  std::optional<CsvTable> soil_csv_;
  SoilState last_;
  std::vector<Peak> tmp_peaks_;
  Peak sample_mean_peak_, sample_max_peak_, soil_max_peak_;
  double torque_sum_ = 0.0;
  double torque_max_ = -std::numeric_limits<double>::infinity();
  std::size_t rows_ = 0;
};

}  // namespace cryodrill
