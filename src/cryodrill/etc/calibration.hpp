// Calibration of the particle conductivity k, shear modulus G and diameter d
// against target ETCs (paper section 4.2, DESIGN.md 1.8; docs/etc.md):
//   1. a central composite design over (k, G, d) (response_surface.hpp);
//   2. a virtual ETC test per design point; points that share (G, d) share
//      one packing, and the packings run in parallel (worker threads);
//   3. a quadratic response surface fitted by least squares, with R^2 and
//      residuals (by default to ln ETC against ln factors: see log_scale);
//   4. per target, the factors whose predicted ETC is closest to it (NLopt,
//      bounded derivative-free BOBYQA inside the ranges; factors marked fixed
//      are held; among equally close points the one nearest the design centre);
//   5. one more virtual test at each optimum to verify it.
#pragma once

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cryodrill/etc/response_surface.hpp"
#include "cryodrill/etc/virtual_etc.hpp"

namespace cryodrill {

// Factor order everywhere: conductivity, shear modulus, diameter.
inline constexpr std::array<const char*, kFactors> kFactorNames = {
    "conductivity_w_mk", "shear_modulus_pa", "diameter_m"};

// One factor's range, coded -alpha ... +alpha, linearly or in ln(value).
struct CalibrationFactor {
  double low = 0.0;
  double high = 0.0;
  std::optional<double> fixed;  // held here by the optimiser (within the range)

  double decode(double coded, double alpha, bool log_scale = false) const {
    if (log_scale)
      return std::exp(0.5 * std::log(low * high) + 0.5 * std::log(high / low) * coded / alpha);
    return 0.5 * (low + high) + 0.5 * (high - low) * coded / alpha;
  }
  double encode(double value, double alpha, bool log_scale = false) const {
    if (log_scale)
      return (std::log(value) - 0.5 * std::log(low * high)) / (0.5 * std::log(high / low)) * alpha;
    return (value - 0.5 * (low + high)) / (0.5 * (high - low)) * alpha;
  }
};

struct CalibrationSettings {
  std::filesystem::path scenario;  // the packing's scenario (absolute after loading)
  std::string material = "soil";   // the particle material calibrated
  std::vector<std::string> zones;  // [sample] zones whose diameter is d; empty: all of `material`
  std::vector<double> targets_w_mk;
  std::vector<std::string> target_names;  // optional labels, one per target
  std::array<CalibrationFactor, kFactors> factors;
  int centre_points = 1;
  // true (default): factors coded in ln(value) and the surface fitted to
  // ln(ETC), so that power laws (ETC ~ k exactly, ~ G^(-1/3) by Hertz) are
  // caught exactly by its linear terms; false: the plain quadratic in the
  // values, as the paper describes.
  bool log_scale = true;
  EtcOptions etc;                // method hotwire by default (a prepared bed has no top plate)
  std::filesystem::path source;  // the calibration file
};

// A calibration file refused: the message names the file, the line of the
// key (when the key is there) and the key.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a calibration TOML file (docs/etc.md), and the scenario it names to
// check its material and zones. Throws CalibrationError for a missing or bad
// value: `<file>:<line>: <key>: <problem>`.
CalibrationSettings load_calibration_file(const std::filesystem::path& path);

using FactorValues = std::array<double, kFactors>;  // k (W/mK), G (Pa), d (m)

// The virtual test: the ETC of the packing made with shear modulus G and
// diameter d, for each particle conductivity in `conductivities`.
using VirtualEtcTest = std::function<std::vector<double>(
    double shear_modulus_pa, double diameter_m, const std::vector<double>& conductivities)>;

struct DesignRun {
  std::string kind;  // factorial, axial, centre
  CodedPoint coded{};
  FactorValues values{};
  double simulated_w_mk = 0.0;
  double predicted_w_mk = 0.0;
};

struct CalibratedTarget {
  std::string name;
  double target_w_mk = 0.0;
  FactorValues values{};
  CodedPoint coded{};
  double predicted_w_mk = 0.0;
  double verified_w_mk = 0.0;   // the virtual test at `values`
  double verified_error = 0.0;  // verified / target - 1
};

struct CalibrationResult {
  double alpha = kRotatableAlpha;
  std::vector<DesignRun> design;
  bool log_scale = true;
  QuadraticSurface surface;  // ETC (W/mK), or ln ETC, in coded factors
  double predict(const CodedPoint& x) const {
    const double y = surface.predict(x);
    return log_scale ? std::exp(y) : y;
  }
  std::vector<CalibratedTarget> targets;
};

// Runs steps 1 to 5 with `test` as the virtual test, called for the distinct
// packings by omp_get_max_threads() worker threads when `parallel` (each
// running its OpenMP regions on one thread), else by one worker thread.
CalibrationResult calibrate(const CalibrationSettings& settings, const VirtualEtcTest& test,
                            bool parallel = true);

// The virtual test of a calibration file: the scenario with the factor
// values set (--set style overrides of the material's G and the zones' or
// generated particles' diameter), its sample prepared when it has one to
// prepare (else its particles built), and the ETC measured for each k.
VirtualEtcTest scenario_virtual_test(const CalibrationSettings& settings);

// calibration.json, calibration.md and calibration.png (predicted against
// simulated ETC) in `directory`.
void write_calibration_report(const std::filesystem::path& directory,
                              const CalibrationSettings& settings, const CalibrationResult& result);
std::string calibration_markdown(const CalibrationSettings& settings,
                                 const CalibrationResult& result);

}  // namespace cryodrill
