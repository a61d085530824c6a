// The ETA of a run (issue 19): the wall-clock time left, from the measured
// cost of a step per moving particle and the moving count expected over the
// steps left.
//
// Why not the mean rate so far: a drilling step costs about c x (moving
// particles) (docs/speed.md: 0.17-0.22 us per moving particle on 2 threads),
// and with the dynamic domain the moving column grows as its floor
// (domain_below_bit_m under the bit) goes down: on a paper case from about
// 1,300 particles near the surface to 20,000 at 35 mm, 1.3 to over 5 ms per
// step. The mean rate so far would give far too short an ETA. So:
//   - c is measured over the recent steps (StepCostMeter: the last
//     kCostWindowWallS of wall time), as their wall time over their sum of
//     moving counts;
//   - the moving count at a future step k is predicted as the particles now
//     above the floor that step will have: to first order the ones in the
//     domain then (exact for the frozen bed below the floor, which has not
//     moved), all taken to move. On the paper cases practically nothing
//     above the floor sleeps once the bit is in the soil (docs/speed.md:
//     (depth + 15 mm) x 413 spheres move), while far fewer move during the
//     approach, so the share that moves now would mislead early on; where
//     sleepers stay asleep, the ETA comes out too long;
//   - the ETA is c times the sum of those counts over the steps left
//     (remaining_wall_s).
// Without a floor (no tool, or the domain off) every step left has the moving
// count of now, and the ETA is the recent wall time per step times the steps
// left: the ordinary estimate.
//
// No ETA is given until a run has been measured in this session (a resumed
// run measures again; nothing of this is in a checkpoint) for at least
// kEtaAfterWallS of wall time (enough steps to average the neighbour
// rebuilds and output rows over; the demo reaches 10 % in 8 s) and
// kEtaAfterFraction of the run (on a paper case over a minute).
//
// Measured (2 threads on a shared machine; the predicted end is the elapsed
// time plus the ETA printed at 10 %, 25 % and 50 % of the run, against the
// real end):
//   - the demo (no domain, all 2,152 spheres move), 95 s: -16 %, -7 %, -9 %.
//     The step's cost rose from 0.73 to 0.94 ms as more of the auger was
//     buried, which a cost per moving particle does not see;
//   - the paper's 3 wt% case in air to depth_mm = 8 (2 mm of approach, then
//     6 mm into the soil), 995 s: +55 %, +37 %, +12 %. The moving count is
//     predicted well (7,800 on average over the second half, 7,600 moved),
//     but during the approach only 1,300-1,800 particles move and a step
//     costs 1.2 us per moving particle against 0.6-0.7 us in the soil: the
//     part of a step that does not grow with the moving count weighs more
//     there. The mean rate so far would have said -59 %, -64 %, -28 %.
//
// Nothing here touches the simulation: it reads positions and counts only.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <span>
#include <string>

namespace cryodrill {

// The window of recent steps whose cost is measured.
inline constexpr double kCostWindowWallS = 60.0;
// The least measured before an ETA is given (see above).
inline constexpr double kEtaAfterWallS = 5.0;
inline constexpr double kEtaAfterFraction = 0.01;

// The floor of the dynamic domain over the steps left: at step k (1..steps)
// it stands at start_m - min(k, falling_steps) x drop_per_step_m. It falls
// while the feed goes on and is held after. No floor: start_m = -infinity.
struct FloorPath {
  double start_m = -std::numeric_limits<double>::infinity();  // m, world z, of the last step
  double drop_per_step_m = 0.0;
  std::uint64_t falling_steps = 0;  // clamped to `steps`
  std::uint64_t steps = 0;          // steps left
};

// The sum over the steps k = 1..path.steps of the number of heights above
// that step's floor: the particle-steps of the particles now above it.
// O(heights): each height counts the steps from the first whose floor lies
// below it.
double particle_steps_above(std::span<const double> heights_m, const FloorPath& path);

// The wall time left, s: wall_per_moving_step_s x particle_steps_above(
// heights_m, path) with a floor; without one (path.start_m = -infinity),
// wall_per_moving_step_s x moving_now x path.steps.
double remaining_wall_s(double wall_per_moving_step_s, std::size_t moving_now,
                        std::span<const double> heights_m, const FloorPath& path);

// The cost of the recent steps: fed at points between steps with the wall
// clock, the steps so far and the sum of the moving counts of those steps.
// It keeps a sample a second and measures from the last sample at least
// kCostWindowWallS before the latest point (from the first one, earlier on).
class StepCostMeter {
 public:
  void add(double wall_s, std::uint64_t steps, double moving_steps);
  // Over the window; NaN when it holds no step.
  double wall_per_step_s() const;
  double wall_per_moving_step_s() const;

 private:
  struct Point {
    double wall_s = 0.0;
    std::uint64_t steps = 0;
    double moving_steps = 0.0;
  };
  std::deque<Point> samples_;
  Point latest_;
};

// A duration for a progress line: "45 s", "12 min 05 s", "3 h 07 min".
std::string format_duration(double seconds);

}  // namespace cryodrill
