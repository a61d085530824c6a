// Each scenario key once: one table per section.
//
// A section's table gives each key's name, unit, field, range and meaning.
// The section's reader (the allowed keys, then each value converted and
// range-checked), its part of the resolved TOML and its table in
// docs/scenario.md all come from it; `ScenarioKeys.DocsTablesAreTheCodes`
// fails when the docs' table and the code's differ.
//
// A plain key is a field of the section's settings struct: read, checked,
// written and documented by the table alone. A key that is not (a unit
// conversion such as °C to K, one of two keys, a list, a sub-table) names its own `read` and
// `write`, and its docs' default and allowed words; a key with neither is
// read and written by the code of its own section (a sub-table's).
#pragma once

#include <fmt/format.h>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "cryodrill/math/vec3.hpp"
#include "cryodrill/scenario/key_doc.hpp"
#include "cryodrill/scenario/toml_reader.hpp"

namespace cryodrill {

// The lines of one section of the resolved TOML, and what decides whether an
// optional line is written.
struct KeyWriter {
  std::string& out;
  bool has_tool = false;    // the scenario drills ([simulation] duration_s is then left out)
  bool with_pacing = true;  // false for the hashed text (output.progress_every_wall_s)

  void line(std::string_view key, const std::string& value) const {
    out += fmt::format("{} = {}\n", key, value);
  }
};

// A value kept in a struct inside the settings (IceSettings::model.coefficient).
template <class S, class T>
using Nested = T& (*)(S&);

// The field of a plain key; std::monostate for a key with its own read and write.
template <class S>
using KeyField = std::variant<std::monostate, double S::*, int S::*, std::uint64_t S::*, bool S::*,
                              Vec3 S::*, std::string S::*, Nested<S, double>, Nested<S, bool>>;

// The value a field names in `settings`. Written keys read it from const
// settings through the non-const accessor, which only forms the reference.
template <class S, class Member>
auto& field_of(Member member, S& settings) {
  if constexpr (std::is_pointer_v<Member>)
    return member(settings);
  else
    return settings.*member;
}

// An integer key's range, both ends allowed.
struct IntegerRange {
  std::int64_t min = 0;
  std::int64_t max = std::numeric_limits<int>::max();
};

template <class S>
struct Key {
  std::string_view name = {};
  std::string_view unit = {};
  // Empty unless given (spelled so: GCC 12 stops with an internal error on `= {}` here).
  KeyField<S> field = KeyField<S>{std::in_place_index<0>};
  Bounds bounds = kAnyNumber;  // a number's
  IntegerRange integers = {};  // an integer's
  // A key that is not a plain field: how it is read and written, and the
  // docs' default and allowed words (plain keys take them from the field).
  void (*read)(const TableReader&, S&) = nullptr;
  void (*write)(const KeyWriter&, const S&) = nullptr;
  std::string_view default_value = {};
  std::string_view allowed = {};
  std::string_view meaning = {};
  // A table with forms ([[wall]]: type = "plane" or "cylinder"): the form
  // the key belongs to; empty: every form.
  std::string_view only_with = {};
};

template <class S>
bool in_form(const Key<S>& key, std::string_view form) {
  return form.empty() || key.only_with.empty() || key.only_with == form;
}

// The names of the keys, of one form's when `form` is given.
template <class S>
std::vector<std::string_view> key_names(const std::vector<Key<S>>& keys,
                                        std::string_view form = {}) {
  std::vector<std::string_view> names;
  for (const Key<S>& key : keys)
    if (in_form(key, form))
      names.push_back(key.name);
  return names;
}

// Reads the table's keys into `settings`, in the table's order; an absent
// plain key keeps the field's value.
template <class S>
void read_keys(const TableReader& reader, const std::vector<Key<S>>& keys, S& settings) {
  for (const Key<S>& key : keys) {
    if (key.read != nullptr) {
      key.read(reader, settings);
      continue;
    }
    const auto read_field = [&](auto member) {
      using Member = decltype(member);
      if constexpr (std::is_same_v<Member, std::monostate>) {
        return;  // read by its own section
      } else {
        auto& value = field_of(member, settings);
        using Value = std::remove_cvref_t<decltype(value)>;
        if constexpr (std::is_same_v<Value, double>) {
          value = reader.number(key.name, value, key.bounds);
        } else if constexpr (std::is_same_v<Value, bool>) {
          value = reader.boolean(key.name, value);
        } else if constexpr (std::is_same_v<Value, Vec3>) {
          value = reader.vec3(key.name, value);
        } else if constexpr (std::is_same_v<Value, std::string>) {
          if (reader.find(key.name) != nullptr)
            value = reader.required_string(key.name);
        } else {
          value = static_cast<Value>(reader.integer(key.name, static_cast<std::int64_t>(value),
                                                    key.integers.min, key.integers.max));
        }
      }
    };
    std::visit(read_field, key.field);
  }
}

// A plain key's value as the resolved TOML writes it.
template <class S>
std::string key_value(const Key<S>& key, const S& settings) {
  const auto text = [&](auto member) -> std::string {
    using Member = decltype(member);
    if constexpr (std::is_same_v<Member, std::monostate>) {
      return {};
    } else {
      const auto& value = field_of(member, const_cast<S&>(settings));
      using Value = std::remove_cvref_t<decltype(value)>;
      if constexpr (std::is_same_v<Value, double>) {
        return format_number(value);
      } else if constexpr (std::is_same_v<Value, bool>) {
        return value ? "true" : "false";
      } else if constexpr (std::is_same_v<Value, Vec3>) {
        return format_vec3(value);
      } else if constexpr (std::is_same_v<Value, std::string>) {
        return quote(value);
      } else {
        return fmt::format("{}", value);
      }
    }
  };
  return std::visit(text, key.field);
}

// Writes the table's keys of `settings` as lines, in the table's order.
template <class S>
void write_keys(const KeyWriter& writer, const std::vector<Key<S>>& keys, const S& settings) {
  for (const Key<S>& key : keys) {
    if (key.write != nullptr)
      key.write(writer, settings);
    else if (!std::holds_alternative<std::monostate>(key.field))
      writer.line(key.name, key_value(key, settings));
  }
}

// The docs' allowed words for a plain key.
template <class S>
std::string key_allowed(const Key<S>& key) {
  const auto words = [&](auto member) -> std::string {
    using Member = decltype(member);
    if constexpr (std::is_same_v<Member, std::monostate>) {
      return {};
    } else {
      using Value = std::remove_cvref_t<decltype(field_of(member, std::declval<S&>()))>;
      if constexpr (std::is_same_v<Value, double>) {
        return key.bounds.range();
      } else if constexpr (std::is_same_v<Value, bool>) {
        return "boolean";
      } else if constexpr (std::is_same_v<Value, Vec3>) {
        return "3 numbers";
      } else if constexpr (std::is_same_v<Value, std::string>) {
        return "a string";
      } else {
        const bool open_above = key.integers.max == std::numeric_limits<int>::max() ||
                                key.integers.max == std::numeric_limits<std::int64_t>::max();
        return open_above ? fmt::format("integer >= {}", key.integers.min)
                          : fmt::format("integer in [{}, {}]", key.integers.min, key.integers.max);
      }
    }
  };
  return std::visit(words, key.field);
}

// The section's table as docs/scenario.md gives it under the heading that
// starts with `section` (one form's rows when `form` is given); `defaults`
// holds the defaults the table shows.
template <class S>
SectionDoc key_docs(std::string section, const std::vector<Key<S>>& keys,
                    std::string_view form = {}, const S& defaults = {}) {
  SectionDoc doc{std::move(section), {}};
  for (const Key<S>& key : keys) {
    if (!in_form(key, form))
      continue;
    KeyDoc row;
    row.name = fmt::format("`{}`", key.name);
    row.unit = key.unit;
    row.default_value = key.default_value.empty() ? fmt::format("`{}`", key_value(key, defaults))
                                                  : std::string(key.default_value);
    row.allowed = key.allowed.empty() ? key_allowed(key) : std::string(key.allowed);
    row.meaning = key.meaning;
    doc.keys.push_back(std::move(row));
  }
  return doc;
}

}  // namespace cryodrill
