#include "cryodrill/driver/run_eta.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cryodrill {

double particle_steps_above(std::span<const double> heights_m, const FloorPath& path) {
  const std::uint64_t steps = path.steps;
  const std::uint64_t falling = std::min(path.falling_steps, steps);
  const bool falls = falling > 0 && path.drop_per_step_m > 0.0;
  std::uint64_t sum = 0;
  for (const double z : heights_m) {
    // Above the floor now: above it at every step left (it only falls).
    if (z > path.start_m) {
      sum += steps;
      continue;
    }
    if (!falls)
      continue;
    // Below it now: above it from the first k with min(k, falling) > m.
    const double m = (path.start_m - z) / path.drop_per_step_m;
    if (!(m < static_cast<double>(falling)))
      continue;  // the floor stops above it
    const std::uint64_t first = static_cast<std::uint64_t>(std::floor(m)) + 1;
    sum += steps - first + 1;
  }
  return static_cast<double>(sum);
}

double remaining_wall_s(double wall_per_moving_step_s, std::size_t moving_now,
                        std::span<const double> heights_m, const FloorPath& path) {
  if (path.start_m == -std::numeric_limits<double>::infinity())
    return wall_per_moving_step_s * static_cast<double>(moving_now) *
           static_cast<double>(path.steps);
  return wall_per_moving_step_s * particle_steps_above(heights_m, path);
}

void StepCostMeter::add(double wall_s, std::uint64_t steps, double moving_steps) {
  latest_ = {wall_s, steps, moving_steps};
  if (samples_.empty() || wall_s - samples_.back().wall_s >= 1.0)
    samples_.push_back(latest_);
  // The front stays the last sample at least a window before the latest point.
  while (samples_.size() >= 2 && samples_[1].wall_s <= wall_s - kCostWindowWallS)
    samples_.pop_front();
}

double StepCostMeter::wall_per_step_s() const {
  if (samples_.empty() || latest_.steps <= samples_.front().steps)
    return NAN;
  return (latest_.wall_s - samples_.front().wall_s) /
         static_cast<double>(latest_.steps - samples_.front().steps);
}

double StepCostMeter::wall_per_moving_step_s() const {
  if (samples_.empty() || !(latest_.moving_steps > samples_.front().moving_steps))
    return NAN;
  return (latest_.wall_s - samples_.front().wall_s) /
         (latest_.moving_steps - samples_.front().moving_steps);
}

std::string format_duration(double seconds) {
  const auto s = static_cast<long long>(std::llround(std::max(seconds, 0.0)));
  if (s < 60)
    return fmt::format("{} s", s);
  if (s < 3600)
    return fmt::format("{} min {:02d} s", s / 60, s % 60);
  const long long minutes = (s + 30) / 60;
  return fmt::format("{} h {:02d} min", minutes / 60, minutes % 60);
}

}  // namespace cryodrill
