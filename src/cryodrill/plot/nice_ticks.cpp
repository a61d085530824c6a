#include "cryodrill/plot/nice_ticks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace cryodrill::plot {

double nice_step(double span, int intervals) {
  const double raw = span / static_cast<double>(std::max(intervals, 1));
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;

  // Round the leading digit to 1, 2, 5 or 10.
  double nice = 10.0;
  if (fraction < 1.5)
    nice = 1.0;
  else if (fraction < 3.0)
    nice = 2.0;
  else if (fraction < 7.0)
    nice = 5.0;
  return nice * magnitude;
}

NiceAxis nice_axis(double lo, double hi, int intervals) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (lo > hi)
    std::swap(lo, hi);

  // An empty range: widen by 10 % of the value, or by 1 around zero.
  if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double half = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= half;
    hi += half;
  }

  // Loose labelling: the range widened to whole nice steps.
  NiceAxis axis;
  axis.step = nice_step(hi - lo, intervals);
  axis.lo = std::floor(lo / axis.step + 1e-9) * axis.step;
  axis.hi = std::ceil(hi / axis.step - 1e-9) * axis.step;
  axis.ticks = ticks_within(axis.lo, axis.hi, axis.step);
  return axis;
}

std::vector<double> ticks_within(double lo, double hi, double step) {
  std::vector<double> ticks;
  if (!(step > 0.0) || !std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
    return ticks;
  const double first = std::ceil(lo / step - 1e-9);
  const double last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && ticks.size() < 1000; k += 1.0) {
    const double tick = k * step;
    ticks.push_back(std::abs(tick) < 1e-9 * step ? 0.0 : tick);
  }
  return ticks;
}

std::string format_tick(double value, double step) {
  const int decimals =
      step > 0.0 ? std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 12) : 0;
  std::string text = fmt::format("{:.{}f}", value, decimals);
  if (text.starts_with('-') && text.find_first_not_of("-0.") == std::string::npos)
    text.erase(0, 1);
  return text;
}

}  // namespace cryodrill::plot
