// Axis ranges and tick values that read well: steps of 1, 2 or 5 times a
// power of ten (Heckbert, "Nice numbers for graph labels", Graphics Gems,
// 1990), and tick labels with just the decimals the step needs.
#pragma once

#include <string>
#include <vector>

namespace cryodrill::plot {

// An axis range with its ticks; ticks[0] == lo and ticks.back() == hi when the
// range was widened by nice_axis.
struct NiceAxis {
  double lo = 0.0;
  double hi = 1.0;
  double step = 0.2;
  std::vector<double> ticks;
};

// The 1-2-5 step that splits `span` (> 0) into about `intervals` parts.
double nice_step(double span, int intervals = 5);

// [lo, hi] widened to whole steps, with about `intervals` intervals. An empty
// range (lo == hi) is widened around its value; non-finite bounds give [0, 1].
NiceAxis nice_axis(double lo, double hi, int intervals = 5);

// The multiples of `step` inside [lo, hi] (with a tolerance of 1e-9 step), for
// a fixed range that is not widened.
std::vector<double> ticks_within(double lo, double hi, double step);

// A tick value with the decimals its step needs ("0.25", "-150", never "-0").
std::string format_tick(double value, double step);

}  // namespace cryodrill::plot
