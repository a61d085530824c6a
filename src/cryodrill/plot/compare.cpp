#include "cryodrill/plot/compare.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cryodrill/io/numeric_csv.hpp"
#include "cryodrill/math/units.hpp"
#include "cryodrill/plot/csv_columns.hpp"
#include "cryodrill/plot/line_chart.hpp"

namespace cryodrill::plot {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The range of a measured temperature, C: absolute zero, and far above any
// drilling test (squared errors of larger values overflow).
constexpr double kMaxMeasuredC = 1.0e4;

bool is_tmp_column(const std::string& name) {
  return name.starts_with("tmp_");
}

// "tmp_e2_c" -> "element 2" (as tmp_temperatures.png labels it); other tmp_
// names without the prefix and suffix.
std::string tmp_legend(std::string name) {
  name.erase(0, 4);
  if (name.ends_with("_c"))
    name.erase(name.size() - 2);
  if (name.size() > 1 && name.front() == 'e' &&
      name.find_first_not_of("0123456789", 1) == std::string::npos)
    return "element " + name.substr(1);
  return name;
}

std::string join(const std::vector<std::string>& names) {
  return names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "));
}

// A number for the table: "-" when there is none.
std::string table_number(double value) {
  return std::isfinite(value) ? fmt::format("{:.3f}", value) : std::string("-");
}

}  // namespace

double interpolate_linear(const std::vector<double>& time_s, const std::vector<double>& value,
                          double at_s) {
  if (time_s.size() != value.size() || time_s.empty())
    throw std::invalid_argument(
        fmt::format("interpolate_linear: {} times and {} values", time_s.size(), value.size()));
  if (!(at_s >= time_s.front() && at_s <= time_s.back()))
    throw std::invalid_argument(fmt::format("interpolate_linear: {} s outside [{}, {}] s", at_s,
                                            time_s.front(), time_s.back()));
  if (at_s == time_s.back())
    return value.back();

  // The segment [k - 1, k] with time_s[k - 1] <= at_s < time_s[k].
  const auto after = std::upper_bound(time_s.begin(), time_s.end(), at_s);
  const auto k = static_cast<std::size_t>(after - time_s.begin());
  const double fraction = (at_s - time_s[k - 1]) / (time_s[k] - time_s[k - 1]);
  return value[k - 1] + (value[k] - value[k - 1]) * fraction;
}

TmpError compare_tmp_series(std::string column, const std::vector<double>& simulated_time_s,
                            const std::vector<double>& simulated_c,
                            const std::vector<double>& measured_time_s,
                            const std::vector<double>& measured_c) {
  if (simulated_time_s.size() != simulated_c.size() || measured_time_s.size() != measured_c.size())
    throw std::invalid_argument(fmt::format("{}: times and temperatures differ in length", column));
  TmpError tmp;
  tmp.column = std::move(column);
  tmp.measured_time_s = measured_time_s;
  tmp.measured_c = measured_c;

  // The finite simulated points, in time order.
  for (std::size_t i = 0; i < simulated_time_s.size(); ++i) {
    if (!std::isfinite(simulated_time_s[i]) || !std::isfinite(simulated_c[i]))
      continue;
    if (!tmp.simulated_time_s.empty() && simulated_time_s[i] < tmp.simulated_time_s.back())
      throw std::invalid_argument(
          fmt::format("{}: simulated time decreases at row {} ({} s < {} s)", tmp.column, i + 1,
                      simulated_time_s[i], tmp.simulated_time_s.back()));
    tmp.simulated_time_s.push_back(simulated_time_s[i]);
    tmp.simulated_c.push_back(simulated_c[i]);
  }
  tmp.simulated_from_s = tmp.simulated_time_s.empty() ? kNaN : tmp.simulated_time_s.front();
  tmp.simulated_to_s = tmp.simulated_time_s.empty() ? kNaN : tmp.simulated_time_s.back();

  // The error at each measured time inside the simulated range.
  double max_abs = 0.0;
  double sum = 0.0;
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < measured_time_s.size(); ++i) {
    const double t = measured_time_s[i];
    if (tmp.simulated_time_s.empty() || !(t >= tmp.simulated_from_s && t <= tmp.simulated_to_s)) {
      ++tmp.outside_range;
      continue;
    }
    const double error =
        interpolate_linear(tmp.simulated_time_s, tmp.simulated_c, t) - measured_c[i];
    max_abs = std::max(max_abs, std::abs(error));
    sum += error;
    sum_squares += error * error;
    ++tmp.points;
  }
  const double n = static_cast<double>(tmp.points);
  tmp.max_abs_error_c = tmp.points > 0 ? max_abs : kNaN;
  tmp.mean_error_c = tmp.points > 0 ? sum / n : kNaN;
  tmp.rms_error_c = tmp.points > 0 ? std::sqrt(sum_squares / n) : kNaN;
  return tmp;
}

MeasurementComparison compare_with_measurement(const std::filesystem::path& simulated_csv,
                                               const std::filesystem::path& measured_csv) {
  const CsvColumns simulated = read_csv_columns(simulated_csv);
  const NumericCsv measured = read_numeric_csv(measured_csv);
  const std::vector<double>& simulated_time_s = simulated.column("time_s");
  const std::vector<double> measured_time_s = measured.values("time_s");

  MeasurementComparison comparison;
  comparison.simulated_csv = simulated_csv;
  comparison.measured_csv = measured_csv;
  comparison.measured_rows = measured.rows.size();

  // The tmp_ columns of each file: those in both compared, the rest listed.
  for (const std::string& name : simulated.names()) {
    if (!is_tmp_column(name))
      continue;
    if (std::find(measured.columns.begin(), measured.columns.end(), name) ==
        measured.columns.end()) {
      comparison.simulated_only.push_back(name);
      continue;
    }
    // A measured temperature must be one: not below absolute zero, nor so
    // high that the squared errors overflow.
    const std::vector<double> measured_c = measured.values(name);
    for (std::size_t r = 0; r < measured_c.size(); ++r)
      if (measured_c[r] < kAbsoluteZeroC || measured_c[r] > kMaxMeasuredC)
        throw CsvError(fmt::format("{}:{}: column {}: {} is not a temperature in C ({} to {})",
                                   measured_csv.string(), measured.lines[r], name, measured_c[r],
                                   kAbsoluteZeroC, kMaxMeasuredC));
    try {
      comparison.tmps.push_back(compare_tmp_series(name, simulated_time_s, simulated.column(name),
                                                   measured_time_s, measured_c));
    } catch (const std::invalid_argument& error) {
      throw std::runtime_error(fmt::format("{}: {}", simulated_csv.string(), error.what()));
    }
  }
  for (const std::string& name : measured.columns)
    if (is_tmp_column(name) && !simulated.has(name))
      comparison.measured_only.push_back(name);

  // Nothing to compare is an error, naming both files.
  if (comparison.tmps.empty()) {
    std::vector<std::string> simulated_tmps;
    for (const std::string& name : simulated.names())
      if (is_tmp_column(name))
        simulated_tmps.push_back(name);
    throw std::runtime_error(
        fmt::format("no TMP column in both {} ({}) and {} ({}): the measured file needs time_s and "
                    "columns named as the simulated ones (tmp_eN_c)",
                    simulated_csv.string(), join(simulated_tmps), measured_csv.string(),
                    join(comparison.measured_only)));
  }
  const bool any_point = std::any_of(comparison.tmps.begin(), comparison.tmps.end(),
                                     [](const TmpError& tmp) { return tmp.points > 0; });
  if (!any_point) {
    const TmpError& first = comparison.tmps.front();
    throw std::runtime_error(fmt::format(
        "none of the {} measured times of {} lies inside the simulated time range of {} "
        "({} to {} s)",
        comparison.measured_rows, measured_csv.string(), simulated_csv.string(),
        first.simulated_from_s, first.simulated_to_s));
  }
  return comparison;
}

std::string describe_comparison(const MeasurementComparison& comparison) {
  std::string text =
      fmt::format("simulated {} against measured {} ({} rows)\n", comparison.simulated_csv.string(),
                  comparison.measured_csv.string(), comparison.measured_rows);
  text += "error = simulated - measured, in °C\n";
  text += fmt::format("  {:<12} {:>7} {:>8} {:>10} {:>10} {:>10}\n", "TMP", "points", "outside",
                      "max |err|", "RMS", "bias");
  for (const TmpError& tmp : comparison.tmps)
    text += fmt::format("  {:<12} {:>7} {:>8} {:>10} {:>10} {:>10}\n", tmp.column, tmp.points,
                        tmp.outside_range, table_number(tmp.max_abs_error_c),
                        table_number(tmp.rms_error_c), table_number(tmp.mean_error_c));
  if (!comparison.simulated_only.empty())
    text += fmt::format("not compared (only simulated): {}\n", join(comparison.simulated_only));
  if (!comparison.measured_only.empty())
    text += fmt::format("not compared (only measured): {}\n", join(comparison.measured_only));
  return text;
}

std::string comparison_json(const MeasurementComparison& comparison) {
  nlohmann::ordered_json j;
  j["simulated"] = comparison.simulated_csv.string();
  j["measured"] = comparison.measured_csv.string();
  j["measured_rows"] = comparison.measured_rows;
  j["error"] = "simulated minus measured, degrees C";
  // nlohmann writes a NaN (a TMP with no point compared) as null.
  nlohmann::ordered_json tmps = nlohmann::ordered_json::object();
  for (const TmpError& tmp : comparison.tmps) {
    nlohmann::ordered_json entry;
    entry["points"] = tmp.points;
    entry["outside_range"] = tmp.outside_range;
    entry["max_abs_error_c"] = tmp.max_abs_error_c;
    entry["rms_error_c"] = tmp.rms_error_c;
    entry["mean_error_c"] = tmp.mean_error_c;
    entry["simulated_from_s"] = tmp.simulated_from_s;
    entry["simulated_to_s"] = tmp.simulated_to_s;
    tmps[tmp.column] = entry;
  }
  j["tmps"] = tmps;
  j["not_compared"] = {{"simulated_only", comparison.simulated_only},
                       {"measured_only", comparison.measured_only}};
  return j.dump(2) + "\n";
}

PlotFrame write_comparison_png(const std::filesystem::path& path,
                               const MeasurementComparison& comparison, PngSize size) {
  LineChart chart;
  chart.title = "Simulated and measured TMP temperatures";
  chart.x_label = "time (s)";
  chart.y_label = "temperature (°C)";

  // Per TMP its simulation and its measurement, in one colour.
  for (std::size_t k = 0; k < comparison.tmps.size(); ++k) {
    const TmpError& tmp = comparison.tmps[k];
    const std::string legend = tmp_legend(tmp.column);
    LineSeries simulated{legend + " simulated", tmp.simulated_time_s, tmp.simulated_c};
    simulated.color_index = k;
    LineSeries measured{legend + " measured", tmp.measured_time_s, tmp.measured_c};
    measured.color_index = k;
    measured.marks = tmp.measured_c.size() > kMaxMeasurementMarkers ? SeriesMarks::kDashed
                                                                    : SeriesMarks::kMarkers;
    if (tmp.points > 0)
      measured.name += fmt::format(", RMS {:.1f} °C", tmp.rms_error_c);
    chart.series.push_back(std::move(simulated));
    chart.series.push_back(std::move(measured));
  }
  return write_line_chart_png(path, chart, size);
}

}  // namespace cryodrill::plot
