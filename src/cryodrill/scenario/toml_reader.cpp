// The TOML reading primitives of toml_reader.hpp.
#include "cryodrill/scenario/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>

namespace cryodrill {

[[noreturn]] void fail(const std::string& where, const std::string& key_path,
                       const std::string& what) {
  throw ScenarioError(fmt::format("{}: {}: {}", where, key_path, what));
}

std::string join(const std::vector<std::string_view>& words, std::string_view separator) {
  std::string joined;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0)
      joined += separator;
    joined += words[i];
  }
  return joined;
}

// "a string", "an integer", ... for "expected X, got Y" messages.
std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

// The double a decimal text reads as.
double parse_double(const std::string& text) {
  double value = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

// Shortest text that reads back as the same double, always with a '.' or an
// exponent so that TOML sees a float; large magnitudes in exponent form (4e+07).
std::string format_number(double value) {
  if (std::abs(value) >= 1e6 && std::isfinite(value)) {
    for (int digits = 0; digits <= 17; ++digits) {
      std::string text = fmt::format("{:.{}e}", value, digits);
      if (parse_double(text) == value)
        return text;
    }
  }
  std::string text = fmt::format("{}", value);
  if (text.find_first_of(".eEn") == std::string::npos)
    text += ".0";
  return text;
}

// A TOML basic string.
std::string quote(std::string_view text) {
  std::string quoted = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"') {
      quoted += "\\\"";
    } else if (c == '\\') {
      quoted += "\\\\";
    } else if (byte < 0x20 || byte == 0x7f) {
      quoted += fmt::format("\\u{:04X}", static_cast<unsigned>(byte));
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

std::string format_vec3(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", format_number(v.x), format_number(v.y), format_number(v.z));
}

std::string format_vec2(double x, double y) {
  return fmt::format("[{}, {}]", format_number(x), format_number(y));
}

double celsius_to_kelvin(double celsius) {
  return celsius + kCelsiusToKelvin;
}
double kelvin_to_celsius(double kelvin) {
  return file_value(kelvin, kelvin - kCelsiusToKelvin, celsius_to_kelvin);
}
void Origins::mark(const toml::node& node, const std::string& override_text) {
  by_override_[&node] = override_text;
  if (const toml::table* table = node.as_table()) {
    for (auto&& [key, child] : *table)
      mark(child, override_text);
  } else if (const toml::array* array = node.as_array()) {
    for (const toml::node& child : *array)
      mark(child, override_text);
  }
}

std::string Origins::where(const toml::node& node) const {
  if (const auto it = by_override_.find(&node); it != by_override_.end())
    return "--set " + it->second;
  return fmt::format("{}:{}", file_, std::max<toml::source_index>(node.source().begin.line, 1));
}

std::string Bounds::range() const {
  if (low == -kInfinity && high == kInfinity)
    return "a number";
  if (high == kInfinity)
    return fmt::format("{} {}", low_inclusive ? ">=" : ">", low);
  return fmt::format("{}{}, {}{}", low_inclusive ? "[" : "(", low, high,
                     high_inclusive ? "]" : ")");
}

// Value conversions: each checks the type and range of one node.
double to_number(const Origins& origins, const toml::node& node, const std::string& path,
                 const Bounds& bounds) {
  double value = 0.0;
  if (const auto* integer = node.as_integer()) {
    value = static_cast<double>(integer->get());
  } else if (const auto* floating = node.as_floating_point()) {
    value = floating->get();
  } else {
    fail(origins.where(node), path, "expected a number, got " + type_name(node));
  }
  if (!std::isfinite(value))
    fail(origins.where(node), path, "must be a finite number");
  if (!bounds.contains(value)) {
    fail(origins.where(node), path, fmt::format("{} (got {})", bounds.describe(), value));
  }
  return value;
}

std::int64_t to_integer(const Origins& origins, const toml::node& node, const std::string& path,
                        std::int64_t minimum, std::int64_t maximum) {
  const auto* integer = node.as_integer();
  if (integer == nullptr) {
    fail(origins.where(node), path, "expected an integer, got " + type_name(node));
  }
  const std::int64_t value = integer->get();
  if (value < minimum) {
    fail(origins.where(node), path, fmt::format("must be >= {} (got {})", minimum, value));
  }
  if (value > maximum) {
    fail(origins.where(node), path, fmt::format("must be <= {} (got {})", maximum, value));
  }
  return value;
}

std::string to_string(const Origins& origins, const toml::node& node, const std::string& path) {
  const auto* string = node.as_string();
  if (string == nullptr)
    fail(origins.where(node), path, "expected a string, got " + type_name(node));
  return string->get();
}

const toml::array& to_array(const Origins& origins, const toml::node& node, const std::string& path,
                            std::size_t size, std::string_view of) {
  const toml::array* array = node.as_array();
  if (array == nullptr) {
    fail(origins.where(node), path,
         fmt::format("expected an array of {} {}, got {}", size, of, type_name(node)));
  }
  if (array->size() != size) {
    fail(origins.where(node), path,
         fmt::format("expected an array of {} {}, got {} element{}", size, of, array->size(),
                     array->size() == 1 ? "" : "s"));
  }
  return *array;
}

TableReader::TableReader(const Origins& origins, const toml::table& table, std::string path,
                         const std::vector<std::string_view>& allowed, std::string_view kind)
    : origins_(origins), table_(table), path_(std::move(path)) {
  for (auto&& [key, node] : table_) {
    if (std::find(allowed.begin(), allowed.end(), key.str()) == allowed.end()) {
      const std::string here = kind.empty() ? std::string("here") : std::string(kind);
      fail(origins_.where(node), key_path(key.str()),
           fmt::format("unknown key (allowed {}: {})", here, join(allowed, ", ")));
    }
  }
}

std::string TableReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

const toml::node& TableReader::require(std::string_view key) const {
  const toml::node* node = table_.get(key);
  if (node == nullptr)
    fail(where(), key_path(key), "missing (required)");
  return *node;
}

double TableReader::number(std::string_view key, double fallback, const Bounds& bounds) const {
  const toml::node* node = find(key);
  return node == nullptr ? fallback : to_number(origins_, *node, key_path(key), bounds);
}

double TableReader::required_number(std::string_view key, const Bounds& bounds) const {
  return to_number(origins_, require(key), key_path(key), bounds);
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t fallback, std::int64_t minimum,
                                  std::int64_t maximum) const {
  const toml::node* node = find(key);
  return node == nullptr ? fallback : to_integer(origins_, *node, key_path(key), minimum, maximum);
}

std::int64_t TableReader::required_integer(std::string_view key, std::int64_t minimum,
                                           std::int64_t maximum) const {
  return to_integer(origins_, require(key), key_path(key), minimum, maximum);
}

bool TableReader::boolean(std::string_view key, bool fallback) const {
  const toml::node* node = find(key);
  if (node == nullptr)
    return fallback;
  const auto* value = node->as_boolean();
  if (value == nullptr)
    fail(origins_.where(*node), key_path(key), "expected a boolean, got " + type_name(*node));
  return value->get();
}

std::string TableReader::required_string(std::string_view key) const {
  return to_string(origins_, require(key), key_path(key));
}

std::string TableReader::required_choice(std::string_view key,
                                         std::vector<std::string_view> choices) const {
  std::string value = required_string(key);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    std::vector<std::string> quoted;
    for (const std::string_view choice : choices)
      quoted.push_back(quote(choice));
    std::vector<std::string_view> words(quoted.begin(), quoted.end());
    fail(origins_.where(*find(key)), key_path(key),
         fmt::format("expected {}, got {}", join(words, " or "), quote(value)));
  }
  return value;
}

Vec3 TableReader::vec3(std::string_view key, const Vec3& fallback) const {
  const toml::node* node = find(key);
  if (node == nullptr)
    return fallback;
  const auto xyz = to_numbers<3>(origins_, *node, key_path(key), kAnyNumber);
  return {xyz[0], xyz[1], xyz[2]};
}

Vec3 TableReader::required_vec3(std::string_view key) const {
  require(key);
  return vec3(key, {});
}

std::array<double, 2> TableReader::vec2(std::string_view key,
                                        const std::array<double, 2>& fallback) const {
  const toml::node* node = find(key);
  return node == nullptr ? fallback : to_numbers<2>(origins_, *node, key_path(key), kAnyNumber);
}

const toml::table* TableReader::subtable(std::string_view key) const {
  const toml::node* node = find(key);
  if (node == nullptr)
    return nullptr;
  const toml::table* table = node->as_table();
  if (table == nullptr)
    fail(origins_.where(*node), key_path(key), "expected a table, got " + type_name(*node));
  return table;
}

const toml::table& TableReader::required_subtable(std::string_view key) const {
  require(key);
  return *subtable(key);
}

std::vector<const toml::table*> TableReader::array_of_tables(std::string_view key) const {
  std::vector<const toml::table*> tables;
  const toml::node* node = find(key);
  if (node == nullptr)
    return tables;
  const toml::array* array = node->as_array();
  if (array == nullptr) {
    fail(origins_.where(*node), key_path(key),
         fmt::format("expected an array of tables ([[{}]]), got {}", key, type_name(*node)));
  }
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = (*array)[i];
    if (!element.is_table()) {
      fail(origins_.where(element), fmt::format("{}[{}]", key_path(key), i),
           "expected a table, got " + type_name(element));
    }
    tables.push_back(element.as_table());
  }
  return tables;
}

}  // namespace cryodrill
