// A run's tool temperatures against a drilling test's: the error at each
// measurement point (TMP) and one figure of both, the way the paper's Fig. 7
// compares them (what `cryodrill compare RUN_DIR MEASURED.csv` does).
//
// The simulation is tool_thermal.csv of a run directory (time_s, depth_mm,
// tmp_e2_c, ...), read leniently (csv_columns.hpp): a non-finite value, such
// as the cut-off last row of a killed run, is left out. The measurement is a
// CSV with time_s and any tmp_eN_c columns, read strictly
// (io/numeric_csv.hpp): every field a finite number, errors naming file and
// line, since it is typed or exported by a person.
//
// For each TMP column in both files, the simulation is interpolated linearly
// at every measured time inside its own time range [first, last] (ends
// included); measured rows outside it are not compared, only counted, since
// extrapolating a temperature history is a guess. The error is simulated
// minus measured: a positive bias is a simulation that runs hot.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "cryodrill/plot/axes_frame.hpp"
#include "cryodrill/plot/canvas.hpp"

namespace cryodrill::plot {

// One TMP compared. The errors are NaN when no measured time lies inside the
// simulated range (points == 0).
struct TmpError {
  std::string column;             // e.g. "tmp_e2_c"
  std::size_t points = 0;         // measured rows compared
  std::size_t outside_range = 0;  // measured rows outside [simulated_from_s, simulated_to_s]
  double max_abs_error_c = 0.0;   // max |simulated - measured|
  double rms_error_c = 0.0;       // sqrt(mean (simulated - measured)^2)
  double mean_error_c = 0.0;      // mean (simulated - measured): the bias
  double simulated_from_s = 0.0;  // the time range of the finite simulated values
  double simulated_to_s = 0.0;

  // The series themselves, for the figure: the finite simulated points and
  // every measured row.
  std::vector<double> simulated_time_s;
  std::vector<double> simulated_c;
  std::vector<double> measured_time_s;
  std::vector<double> measured_c;
};

struct MeasurementComparison {
  std::filesystem::path simulated_csv;
  std::filesystem::path measured_csv;
  std::size_t measured_rows = 0;
  std::vector<TmpError> tmps;               // the columns in both, in the simulated file's order
  std::vector<std::string> simulated_only;  // tmp_ columns not compared
  std::vector<std::string> measured_only;
};

// Linear interpolation of (time_s, value) at `at_s`; `time_s` non-decreasing
// (a repeated time takes the later row's value when `at_s` is past it), and
// `at_s` inside [time_s.front(), time_s.back()]. Throws
// std::invalid_argument otherwise.
double interpolate_linear(const std::vector<double>& time_s, const std::vector<double>& value,
                          double at_s);

// One TMP from its series: `simulated_*` may hold non-finite values (left
// out); its finite times must not decrease (std::invalid_argument otherwise).
TmpError compare_tmp_series(std::string column, const std::vector<double>& simulated_time_s,
                            const std::vector<double>& simulated_c,
                            const std::vector<double>& measured_time_s,
                            const std::vector<double>& measured_c);

// Every TMP column of both files. Throws std::runtime_error naming the file
// (and line, for the measured one) when either cannot be read, lacks time_s,
// or the simulated times decrease; naming both files when they share no
// tmp_ column or no measured time lies inside the simulated range of any.
MeasurementComparison compare_with_measurement(const std::filesystem::path& simulated_csv,
                                               const std::filesystem::path& measured_csv);

// A table for the terminal: one row per TMP compared, then those not compared.
std::string describe_comparison(const MeasurementComparison& comparison);

// The figures as JSON: per TMP, points, outside_range, max_abs_error_c,
// rms_error_c, mean_error_c (null when no point was compared), and the
// columns not compared.
std::string comparison_json(const MeasurementComparison& comparison);

// Temperature (°C) against time (s): each compared TMP's simulation as a
// line and its measurement as markers in the same colour (as a dashed line
// when it has more than kMaxMeasurementMarkers rows, which markers would smear into a
// band). Written atomically; throws std::runtime_error naming the file.
inline constexpr std::size_t kMaxMeasurementMarkers = 150;
PlotFrame write_comparison_png(const std::filesystem::path& path,
                               const MeasurementComparison& comparison, PngSize size = {});

}  // namespace cryodrill::plot
