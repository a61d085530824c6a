#include "cryodrill/scenario/drilling_settings.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cryodrill {

namespace {

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok)
    throw std::invalid_argument("drilling." + key + ": " + what);
}

}  // namespace

void validate(const DrillingSettings& s) {
  // Kinematics.
  require(std::isfinite(s.rotation_rpm) && s.rotation_rpm >= 0.0, "rotation_rpm",
          "must be finite and >= 0");
  require(std::isfinite(s.start_tip_height_m), "start_tip_height_m", "must be finite");
  if (s.final_tip_height_m) {
    require(std::isfinite(*s.final_tip_height_m) && *s.final_tip_height_m <= s.start_tip_height_m,
            "final_tip_height_m", "must be finite and not above start_tip_height_m");
  } else {
    require(std::isfinite(s.final_depth_m) && s.final_depth_m >= 0.0, "final_depth_m",
            "must be finite and >= 0");
  }
  const bool feeds = final_tip_height(s) < s.start_tip_height_m;
  require(std::isfinite(s.feed_m_s) && (s.feed_m_s > 0.0 || (!feeds && s.feed_m_s >= 0.0)),
          "feed_m_s", "must be finite and > 0 (>= 0 without a depth to drill)");
  require(std::isfinite(s.keep_going_s) && s.keep_going_s >= 0.0, "keep_going_s",
          "must be finite and >= 0");
  require(std::isfinite(s.domain_below_tip_m) && s.domain_below_tip_m >= 0.0, "domain_below_tip_m",
          "must be finite and >= 0");
  require(std::isfinite(s.axis_x_m) && std::isfinite(s.axis_y_m), "axis_x_m",
          "the axis must be finite");

  require(std::isfinite(s.time_scale) && s.time_scale >= 1.0, "time_scale",
          "must be finite and >= 1");

  // Torque.
  if (s.torque_source == TorqueSource::kConstant)
    require(std::isfinite(s.prescribed_torque_nm), "prescribed_torque_nm", "must be finite");
  if (s.torque_source == TorqueSource::kTimeSeries) {
    require(!s.torque_series.empty(), "torque_series", "needs at least one point");
    for (std::size_t k = 0; k < s.torque_series.size(); ++k) {
      const TorquePoint& point = s.torque_series[k];
      require(std::isfinite(point.time_s) && std::isfinite(point.torque_nm), "torque_series",
              "point " + std::to_string(k + 1) + " is not finite");
      require(k == 0 || point.time_s > s.torque_series[k - 1].time_s, "torque_series",
              "times must increase strictly (point " + std::to_string(k + 1) + ")");
    }
  }

  // Rod, measurement points, surface rule, output.
  validate(s.rod);
  for (std::size_t e : s.measurement_elements)
    require(e < static_cast<std::size_t>(s.rod.element_count), "measurement_elements",
            "element index " + std::to_string(e) + " is outside the rod");
  require(std::isfinite(s.surface_margin_m) && s.surface_margin_m >= 0.0, "surface_margin_m",
          "must be finite and >= 0");
  require(std::isfinite(s.output_interval_s) && s.output_interval_s > 0.0, "output_interval_s",
          "must be finite and > 0");
  require(std::isfinite(s.element_interval_s) && s.element_interval_s >= 0.0, "element_interval_s",
          "must be finite and >= 0");
}

double final_tip_height(const DrillingSettings& settings) {
  return settings.final_tip_height_m ? *settings.final_tip_height_m
                                     : settings.start_tip_height_m - settings.final_depth_m;
}

double angular_velocity_rad_s(const DrillingSettings& settings) {
  const double omega = 2.0 * std::numbers::pi * settings.rotation_rpm / 60.0;
  return settings.clockwise_seen_from_above ? -omega : omega;
}

}  // namespace cryodrill
