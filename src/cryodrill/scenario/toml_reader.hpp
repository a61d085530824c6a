// Reading TOML documents key by key, with errors that name file:line and the key.
//
// The scenario loader and the calibration file both read through these. A
// TableReader rejects the keys of its table that it does not know, then
// converts and range-checks each value it is asked for. Nodes an override
// wrote ("--set KEY=VALUE") have no line in the file, so Origins remembers
// which override wrote them and messages about them name the override.
#pragma once

#include <fmt/format.h>

#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "cryodrill/math/units.hpp"
#include "cryodrill/math/vec3.hpp"
#include "cryodrill/scenario/scenario_error.hpp"

namespace cryodrill {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Throws ScenarioError("<where>: <key_path>: <what>").
[[noreturn]] void fail(const std::string& where, const std::string& key_path,
                       const std::string& what);

std::string join(const std::vector<std::string_view>& words, std::string_view separator);

// "a string", "an integer", ... for "expected X, got Y" messages.
std::string type_name(const toml::node& node);

// The double a decimal text reads as.
double parse_double(const std::string& text);

// Shortest text that reads back as the same double, always with a '.' or an
// exponent so that TOML sees a float; large magnitudes in exponent form (4e+07).
std::string format_number(double value);

// A TOML basic string.
std::string quote(std::string_view text);

// [x, y, z] and [x, y] in format_number's form.
std::string format_vec3(const Vec3& v);
std::string format_vec2(double x, double y);

// The value to write in the file so that the loader's conversion `load` gives
// back exactly `stored`, starting from `nearest` (the inverse conversion): the
// shortest decimal that does, else a double within a few ulps of `nearest`
// that does, else `nearest` itself.
template <class Load>
double file_value(double stored, double nearest, Load load) {
  for (int digits = 1; digits <= 17; ++digits) {
    const double candidate = parse_double(fmt::format("{:.{}g}", nearest, digits));
    if (load(candidate) == stored)
      return candidate;
  }
  double up = nearest;
  double down = nearest;
  for (int step = 0; step < 8; ++step) {
    up = std::nextafter(up, kInfinity);
    if (load(up) == stored)
      return up;
    down = std::nextafter(down, -kInfinity);
    if (load(down) == stored)
      return down;
  }
  return nearest;
}

double celsius_to_kelvin(double celsius);
// The °C to write so that reading it back gives `kelvin` bit for bit.
double kelvin_to_celsius(double kelvin);

// Where the nodes of the document come from: a line of the file, or an override.
class Origins {
 public:
  explicit Origins(std::string file) : file_(std::move(file)) {}

  // Records that `node` and everything below it were written by an override.
  void mark(const toml::node& node, const std::string& override_text);

  // "<file>:<line>" or "--set KEY=VALUE".
  std::string where(const toml::node& node) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::unordered_map<const toml::node*, std::string> by_override_;
};

// An allowed range of a number, and the words for it.
struct Bounds {
  double low = -kInfinity;
  bool low_inclusive = false;
  double high = kInfinity;
  bool high_inclusive = false;

  bool contains(double value) const {
    const bool above_low = low_inclusive ? value >= low : value > low;
    const bool below_high = high_inclusive ? value <= high : value < high;
    return above_low && below_high;
  }

  // "> 0", ">= 0", "(0, 1]"; "a number" when any finite number will do.
  std::string range() const;
  // "must be > 0", "must be in (0, 1]", for messages.
  std::string describe() const {
    return (high == kInfinity ? "must be " : "must be in ") + range();
  }
};

inline constexpr Bounds kAnyNumber{};
inline constexpr Bounds kPositive{0.0, false, kInfinity, false};
inline constexpr Bounds kNonNegative{0.0, true, kInfinity, false};
inline constexpr Bounds kAboveAbsoluteZero{kAbsoluteZeroC, false, kInfinity, false};

// Value conversions: each checks the type and range of one node.
double to_number(const Origins& origins, const toml::node& node, const std::string& path,
                 const Bounds& bounds);
std::int64_t to_integer(const Origins& origins, const toml::node& node, const std::string& path,
                        std::int64_t minimum, std::int64_t maximum);
std::string to_string(const Origins& origins, const toml::node& node, const std::string& path);
const toml::array& to_array(const Origins& origins, const toml::node& node, const std::string& path,
                            std::size_t size, std::string_view of);

template <std::size_t N>
std::array<double, N> to_numbers(const Origins& origins, const toml::node& node,
                                 const std::string& path, const Bounds& bounds) {
  const toml::array& array = to_array(origins, node, path, N, "numbers");
  std::array<double, N> numbers{};
  for (std::size_t i = 0; i < N; ++i)
    numbers[i] = to_number(origins, array[i], fmt::format("{}[{}]", path, i), bounds);
  return numbers;
}

// Reads the keys of one table. The constructor rejects keys not in `allowed`;
// `kind` words the list in that message ("here" when empty).
class TableReader {
 public:
  TableReader(const Origins& origins, const toml::table& table, std::string path,
              const std::vector<std::string_view>& allowed, std::string_view kind = "");

  const Origins& origins() const { return origins_; }
  const std::string& path() const { return path_; }
  std::string where() const { return origins_.where(table_); }
  std::string key_path(std::string_view key) const;

  const toml::node* find(std::string_view key) const { return table_.get(key); }
  // A required key; missing, the message points at the enclosing table.
  const toml::node& require(std::string_view key) const;

  double number(std::string_view key, double fallback, const Bounds& bounds) const;
  double required_number(std::string_view key, const Bounds& bounds) const;
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t minimum,
                       std::int64_t maximum) const;
  std::int64_t required_integer(std::string_view key, std::int64_t minimum,
                                std::int64_t maximum) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string required_string(std::string_view key) const;
  // One of a fixed set of words (type = "plane").
  std::string required_choice(std::string_view key, std::vector<std::string_view> choices) const;
  Vec3 vec3(std::string_view key, const Vec3& fallback) const;
  Vec3 required_vec3(std::string_view key) const;
  std::array<double, 2> vec2(std::string_view key, const std::array<double, 2>& fallback) const;

  // An optional sub-table; nullptr when absent.
  const toml::table* subtable(std::string_view key) const;
  const toml::table& required_subtable(std::string_view key) const;
  // The tables of an array of tables ([[key]]); empty when absent.
  std::vector<const toml::table*> array_of_tables(std::string_view key) const;

 private:
  const Origins& origins_;
  const toml::table& table_;
  std::string path_;
};

}  // namespace cryodrill
