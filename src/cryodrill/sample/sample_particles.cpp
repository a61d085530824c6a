#include "cryodrill/sample/sample_particles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <stdexcept>

#include "cryodrill/io/atomic_file.hpp"

namespace cryodrill {

namespace {

constexpr const char* kHeader = "id,zone,material,ice_wt_pct";

template <class T>
T parse_field(const std::string& text, const std::string& where, const char* column) {
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw std::runtime_error(fmt::format("{}: {}: \"{}\" is not a number", where, column, text));
  return value;
}

}  // namespace

std::size_t SampleParticleData::row_of(std::uint32_t particle_id) const {
  const auto it = std::lower_bound(id.begin(), id.end(), particle_id);
  if (it == id.end() || *it != particle_id)
    throw std::out_of_range(fmt::format("no particle with id {} in the sample", particle_id));
  return static_cast<std::size_t>(it - id.begin());
}

std::filesystem::path sample_particles_path(const std::filesystem::path& checkpoint) {
  std::filesystem::path path = checkpoint;
  path += ".zones.csv";
  return path;
}

void write_sample_particles(const std::filesystem::path& path, const SampleParticleData& data) {
  std::string text = std::string(kHeader) + "\n";
  for (std::size_t k = 0; k < data.size(); ++k)
    text += fmt::format("{},{},{},{}\n", data.id[k], data.zone[k], data.material[k],
                        data.ice_wt_pct[k]);
  write_file_atomically(path, text);
}

SampleParticleData read_sample_particles(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(
        fmt::format("{}: cannot open (it is written beside the sample's "
                    "checkpoint by cryodrill prepare)",
                    path.string()));
  SampleParticleData data;
  std::string line;
  int line_number = 0;
  if (!std::getline(in, line) || line != kHeader)
    throw std::runtime_error(
        fmt::format("{}:1: expected the header \"{}\"", path.string(), kHeader));
  ++line_number;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty())
      continue;
    const std::string where = fmt::format("{}:{}", path.string(), line_number);
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      fields.push_back(line.substr(start, comma - start));
    fields.push_back(line.substr(start));
    if (fields.size() != 4)
      throw std::runtime_error(fmt::format("{}: expected 4 fields, got {}", where, fields.size()));
    const auto id = parse_field<std::uint32_t>(fields[0], where, "id");
    if (!data.id.empty() && id <= data.id.back())
      throw std::runtime_error(fmt::format("{}: id: ids must be ascending", where));
    data.id.push_back(id);
    data.zone.push_back(parse_field<int>(fields[1], where, "zone"));
    if (fields[2].empty())
      throw std::runtime_error(fmt::format("{}: material: empty", where));
    data.material.push_back(fields[2]);
    data.ice_wt_pct.push_back(parse_field<double>(fields[3], where, "ice_wt_pct"));
  }
  return data;
}

}  // namespace cryodrill
