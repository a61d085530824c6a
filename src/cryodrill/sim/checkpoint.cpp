// Checkpoint file format, version 7 (version 6: without the block grid, read
// as slabs; version 5: without the fields either; versions 1 to 4, refused:
// conductances where version 5 has contact radii; checkpoint.hpp).
//
// Every number is little-endian (the host's order: see the static_assert
// below); "vector<T>" is a u64 element count followed by the raw elements; a
// Vec3 is three f64 (x, y, z).
//
//   header
//     u8[16]   magic "CRYODRILL-CKPT\0\0"
//     u32      version (kCheckpointVersion)
//     u64      settings_hash
//     u64      file_length, the whole file in bytes (here too, not only in the
//              trailer, so that a cut file can say how long it should be)
//     u32      label length, then that many bytes of label
//   payload: SimulationSnapshot, field by field in this order
//     particles    vector<u32> id, vector<i32> material,
//                  vector<f64> radius, mass, inv_mass, inv_inertia,
//                  vector<Vec3> position, velocity, angular_velocity, force, torque,
//                  vector<f64> temperature, heat_flow
//     walls        u64 count, then for each wall:
//                  i32 shape (WallShape), Vec3 point, Vec3 normal, f64 radius,
//                  Vec3 velocity, i32 material,
//                  u8 has_temperature (0 or 1), f64 temperature (0 when none)
//     neighbors    vector<u32> row_start, partner, block_start, block_particles,
//                  vector<Vec3> position_at_build, tangential,
//                  vector<f64> contact_radius, f64 skin, u64 build_count
//     vector<Vec3> wall_tangential, vector<f64> wall_contact_radius,
//     counters     f64 time_s, u64 step_count
//     heat         i32 thermal_every, i32 steps_since_heat, f64 wall_heat_j, tool_heat_j
//     tool         u8 has_tool (0 or 1); when 1, the ToolState:
//                  f64 axis_x_m, axis_y_m, tip_height_m, angle_rad,
//                  angular_velocity_rad_s, feed_velocity_m_s,
//                  vector<Vec3> tangential, normal, vector<f64> contact_radius,
//                  vector<i32> element, vector<f64> element_temperature_k,
//                  element_heat_w, Vec3 force, Vec3 torque
//     sleeping     vector<u8> asleep, vector<u32> rest_steps, empty when off
//     fields       (version 6) u64 count of further thermal fields, then for each:
//                  vector<f64> temperature_k, its heat (as above),
//                  vector<f64> element_temperature_k, element_heat_w
//     block grid   (version 7) u32 × 3: the neighbour list's rows, columns and
//                  layers of blocks (their product is the block count);
//                  before, its blocks were slabs: (count, 1, 1)
//     driver state u64 length, then that many bytes
//                  (CheckpointHeader::driver_state)
//   trailer
//     u64      checksum: FNV-1a 64 of every byte before it
//     u64      file_length (again)
//
// Reading checks, in this order: the magic; the length and the checksum (a cut
// file is "truncated", any other mismatch "damaged"); the version; the
// settings hash; then it parses the payload, refusing any count larger than
// the bytes that remain (so garbage never causes a huge allocation) and any
// bytes left over. The magic, the version field and the trailer keep their
// places in every version, so a file of another version that is intact is
// reported as such rather than as damaged.
#include "cryodrill/sim/checkpoint.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cryodrill/io/atomic_file.hpp"

namespace cryodrill {

static_assert(std::endian::native == std::endian::little,
              "checkpoints are written in the host's byte order, which must be little-endian");
static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_trivially_copyable_v<Vec3>,
              "a Vec3 is stored as three raw doubles");

namespace {

constexpr char kMagic[16] = {'C', 'R', 'Y', 'O', 'D', 'R', 'I',  'L',
                             'L', '-', 'C', 'K', 'P', 'T', '\0', '\0'};
constexpr std::size_t kVersionOffset = 16;
constexpr std::size_t kSettingsHashOffset = 20;
constexpr std::size_t kLengthOffset = 28;
constexpr std::size_t kLabelOffset = 36;  // the label's length field
constexpr std::size_t kTrailerBytes = 16;
// Header with an empty label plus the trailer; the payload adds more.
constexpr std::size_t kMinimumBytes = kLabelOffset + 4 + kTrailerBytes;
// The bytes one wall takes in the payload.
constexpr std::size_t kWallBytes = 4 + 24 + 24 + 8 + 24 + 4 + 1 + 8;

std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

template <class T>
T load(std::string_view bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

// Appends values in the file's byte order (the host's, little-endian).
class Writer {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(values.size());
    out_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  void put_bytes(std::string_view bytes) { out_.append(bytes); }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

// Reads values from the payload, never past its end.
class Reader {
 public:
  Reader(std::string_view payload, const std::string& file) : payload_(payload), file_(file) {}

  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T value = load<T>(payload_, at_);
    at_ += sizeof(T);
    return value;
  }
  template <class T>
  std::vector<T> get_vector(const char* what) {
    const std::uint64_t count = get<std::uint64_t>(what);
    if (count > remaining() / sizeof(T))
      throw CheckpointError(
          fmt::format("{}: the file is damaged: {} holds {} elements, more than the {} bytes left",
                      file_, what, count, remaining()));
    std::vector<T> values(count);
    if (count > 0)
      std::memcpy(values.data(), payload_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
    return values;
  }
  std::string_view get_bytes(std::size_t count, const char* what) {
    need(count, what);
    std::string_view bytes = payload_.substr(at_, count);
    at_ += count;
    return bytes;
  }
  std::size_t remaining() const { return payload_.size() - at_; }
  [[noreturn]] void damaged(const std::string& why) const {
    throw CheckpointError(fmt::format("{}: the file is damaged: {}", file_, why));
  }

 private:
  void need(std::size_t bytes, const char* what) const {
    if (bytes > remaining())
      damaged(fmt::format("{} runs past the end of the payload", what));
  }

  std::string_view payload_;
  std::size_t at_ = 0;
  const std::string& file_;
};

void put_wall(Writer& out, const Wall& wall) {
  out.put(static_cast<std::int32_t>(wall.shape));
  out.put(wall.point);
  out.put(wall.normal);
  out.put(wall.radius);
  out.put(wall.velocity);
  out.put(static_cast<std::int32_t>(wall.material));
  out.put(static_cast<std::uint8_t>(wall.temperature.has_value()));
  out.put(wall.temperature.value_or(0.0));
}

Wall get_wall(Reader& in) {
  Wall wall;
  const auto shape = in.get<std::int32_t>("a wall's shape");
  if (shape != static_cast<std::int32_t>(WallShape::kPlane) &&
      shape != static_cast<std::int32_t>(WallShape::kCylinder))
    in.damaged(fmt::format("unknown wall shape {}", shape));
  wall.shape = static_cast<WallShape>(shape);
  wall.point = in.get<Vec3>("a wall's point");
  wall.normal = in.get<Vec3>("a wall's normal");
  wall.radius = in.get<double>("a wall's radius");
  wall.velocity = in.get<Vec3>("a wall's velocity");
  wall.material = in.get<std::int32_t>("a wall's material");
  const auto has_temperature = in.get<std::uint8_t>("a wall's temperature flag");
  const auto temperature = in.get<double>("a wall's temperature");
  if (has_temperature > 1)
    in.damaged(fmt::format("wall temperature flag {} is neither 0 nor 1", has_temperature));
  if (has_temperature == 1)
    wall.temperature = temperature;
  return wall;
}

void put_particles(Writer& out, const ParticleStore& p) {
  out.put_vector(p.id);
  out.put_vector(p.material);
  out.put_vector(p.radius);
  out.put_vector(p.mass);
  out.put_vector(p.inv_mass);
  out.put_vector(p.inv_inertia);
  out.put_vector(p.position);
  out.put_vector(p.velocity);
  out.put_vector(p.angular_velocity);
  out.put_vector(p.force);
  out.put_vector(p.torque);
  out.put_vector(p.temperature);
  out.put_vector(p.heat_flow);
}

ParticleStore get_particles(Reader& in) {
  ParticleStore p;
  p.id = in.get_vector<std::uint32_t>("particle id");
  p.material = in.get_vector<std::int32_t>("particle material");
  p.radius = in.get_vector<double>("particle radius");
  p.mass = in.get_vector<double>("particle mass");
  p.inv_mass = in.get_vector<double>("particle inv_mass");
  p.inv_inertia = in.get_vector<double>("particle inv_inertia");
  p.position = in.get_vector<Vec3>("particle position");
  p.velocity = in.get_vector<Vec3>("particle velocity");
  p.angular_velocity = in.get_vector<Vec3>("particle angular_velocity");
  p.force = in.get_vector<Vec3>("particle force");
  p.torque = in.get_vector<Vec3>("particle torque");
  p.temperature = in.get_vector<double>("particle temperature");
  p.heat_flow = in.get_vector<double>("particle heat_flow");
  // Every array must have one entry per particle.
  const std::size_t n = p.radius.size();
  for (std::size_t size :
       {p.id.size(), p.material.size(), p.mass.size(), p.inv_mass.size(), p.inv_inertia.size(),
        p.position.size(), p.velocity.size(), p.angular_velocity.size(), p.force.size(),
        p.torque.size(), p.temperature.size(), p.heat_flow.size()}) {
    if (size != n)
      in.damaged(fmt::format("particle arrays of {} and {} entries", n, size));
  }
  return p;
}

void put_neighbors(Writer& out, const NeighborList::Snapshot& s) {
  out.put_vector(s.row_start);
  out.put_vector(s.partner);
  out.put_vector(s.block_start);
  out.put_vector(s.block_particles);
  out.put_vector(s.position_at_build);
  out.put_vector(s.tangential);
  out.put_vector(s.contact_radius);
  out.put(s.skin);
  out.put(s.build_count);
}

NeighborList::Snapshot get_neighbors(Reader& in) {
  NeighborList::Snapshot s;
  s.row_start = in.get_vector<std::uint32_t>("neighbour row_start");
  s.partner = in.get_vector<std::uint32_t>("neighbour partner");
  s.block_start = in.get_vector<std::uint32_t>("neighbour block_start");
  s.block_particles = in.get_vector<std::uint32_t>("neighbour block_particles");
  s.position_at_build = in.get_vector<Vec3>("neighbour position_at_build");
  s.tangential = in.get_vector<Vec3>("neighbour tangential");
  s.contact_radius = in.get_vector<double>("neighbour contact_radius");
  s.skin = in.get<double>("neighbour skin");
  s.build_count = in.get<std::uint64_t>("neighbour build_count");
  return s;
}

void put_wall_contacts(Writer& out, const WallContacts& c) {
  out.put_vector(c.tangential);
  out.put_vector(c.contact_radius);
}

WallContacts get_wall_contacts(Reader& in) {
  WallContacts c;
  c.tangential = in.get_vector<Vec3>("wall_tangential");
  c.contact_radius = in.get_vector<double>("wall_contact_radius");
  return c;
}

void put_counters(Writer& out, const StepCounters& c) {
  out.put(c.time_s);
  out.put(c.step_count);
}

StepCounters get_counters(Reader& in) {
  StepCounters c;
  c.time_s = in.get<double>("time_s");
  c.step_count = in.get<std::uint64_t>("step_count");
  return c;
}

void put_heat(Writer& out, const HeatAccount& h) {
  out.put(static_cast<std::int32_t>(h.thermal_every));
  out.put(static_cast<std::int32_t>(h.steps_since_heat));
  out.put(h.wall_heat_j);
  out.put(h.tool_heat_j);
}

HeatAccount get_heat(Reader& in) {
  HeatAccount h;
  h.thermal_every = in.get<std::int32_t>("thermal_every");
  h.steps_since_heat = in.get<std::int32_t>("steps_since_heat");
  h.wall_heat_j = in.get<double>("wall_heat_j");
  h.tool_heat_j = in.get<double>("tool_heat_j");
  return h;
}

void put_tool(Writer& out, const ToolState& t) {
  out.put(t.pose.axis_x_m);
  out.put(t.pose.axis_y_m);
  out.put(t.pose.tip_height_m);
  out.put(t.pose.angle_rad);
  out.put(t.pose.angular_velocity_rad_s);
  out.put(t.pose.feed_velocity_m_s);
  out.put_vector(t.contacts.tangential);
  out.put_vector(t.contacts.normal);
  out.put_vector(t.contacts.contact_radius);
  out.put_vector(t.contacts.element);
  out.put_vector(t.element_temperature_k);
  out.put_vector(t.element_heat_w);
  out.put(t.contacts.force);
  out.put(t.contacts.torque);
}

ToolState get_tool(Reader& in) {
  ToolState t;
  t.pose.axis_x_m = in.get<double>("the tool's axis_x_m");
  t.pose.axis_y_m = in.get<double>("the tool's axis_y_m");
  t.pose.tip_height_m = in.get<double>("the tool's tip_height_m");
  t.pose.angle_rad = in.get<double>("the tool's angle_rad");
  t.pose.angular_velocity_rad_s = in.get<double>("the tool's angular_velocity_rad_s");
  t.pose.feed_velocity_m_s = in.get<double>("the tool's feed_velocity_m_s");
  ToolContacts& c = t.contacts;
  c.tangential = in.get_vector<Vec3>("tool tangential");
  c.normal = in.get_vector<Vec3>("tool normal");
  c.contact_radius = in.get_vector<double>("tool contact_radius");
  c.element = in.get_vector<std::int32_t>("tool element");
  t.element_temperature_k = in.get_vector<double>("tool element_temperature_k");
  t.element_heat_w = in.get_vector<double>("tool element_heat_w");
  c.force = in.get<Vec3>("the tool's force");
  c.torque = in.get<Vec3>("the tool's torque");
  // The slot arrays have one entry per slot each.
  const std::size_t slots = c.normal.size();
  for (std::size_t size : {c.tangential.size(), c.contact_radius.size(), c.element.size()})
    if (size != slots)
      in.damaged(fmt::format("tool slot arrays of {} and {} entries", slots, size));
  return t;
}

void put_sleep(Writer& out, const SleepState& s) {
  out.put_vector(s.asleep);
  out.put_vector(s.rest_steps);
}

SleepState get_sleep(Reader& in) {
  SleepState s;
  s.asleep = in.get_vector<std::uint8_t>("asleep");
  s.rest_steps = in.get_vector<std::uint32_t>("rest_steps");
  return s;
}

void put_fields(Writer& out, const std::vector<ThermalField>& fields) {
  out.put<std::uint64_t>(fields.size());
  for (const ThermalField& f : fields) {
    out.put_vector(f.temperature_k);
    put_heat(out, f.heat);
    out.put_vector(f.element_temperature_k);
    out.put_vector(f.element_heat_w);
  }
}

std::vector<ThermalField> get_fields(Reader& in) {
  const auto count = in.get<std::uint64_t>("the thermal field count");
  // Each field takes at least its three counts and its account.
  constexpr std::size_t kFieldBytes = 3 * 8 + 2 * 4 + 2 * 8;
  if (count > in.remaining() / kFieldBytes)
    in.damaged(
        fmt::format("{} thermal fields, more than the {} bytes left", count, in.remaining()));
  std::vector<ThermalField> fields(count);
  for (ThermalField& f : fields) {
    f.temperature_k = in.get_vector<double>("a thermal field's temperature_k");
    f.heat = get_heat(in);
    f.element_temperature_k = in.get_vector<double>("a thermal field's element_temperature_k");
    f.element_heat_w = in.get_vector<double>("a thermal field's element_heat_w");
  }
  return fields;
}

// The whole file's bytes, or CheckpointError when it cannot be read.
std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw CheckpointError(fmt::format("{}: cannot open", path.string()));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    throw CheckpointError(fmt::format("{}: cannot read", path.string()));
  return bytes;
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      const SimulationSnapshot& snapshot) {
  if (header.label.size() > std::numeric_limits<std::uint32_t>::max())
    throw CheckpointError(fmt::format("{}: label too long", path.string()));

  // Header; the length is patched in once the payload is known. The version
  // written is always this build's (header.version is what a read found).
  Writer out;
  out.put_bytes(std::string_view(kMagic, sizeof(kMagic)));
  out.put(kCheckpointVersion);
  out.put(header.settings_hash);
  out.put(std::uint64_t{0});
  out.put(static_cast<std::uint32_t>(header.label.size()));
  out.put_bytes(header.label);

  // Payload, in the order documented at the top of this file.
  put_particles(out, snapshot.particles);
  out.put<std::uint64_t>(snapshot.walls.size());
  for (const Wall& wall : snapshot.walls)
    put_wall(out, wall);
  put_neighbors(out, snapshot.neighbors);
  put_wall_contacts(out, snapshot.wall_contacts);
  put_counters(out, snapshot.counters);
  put_heat(out, snapshot.heat);
  out.put(static_cast<std::uint8_t>(snapshot.tool.has_value()));
  if (snapshot.tool)
    put_tool(out, *snapshot.tool);
  put_sleep(out, snapshot.sleep);
  put_fields(out, snapshot.fields);
  for (const std::uint32_t d : snapshot.neighbors.block_dims)
    out.put(d);
  out.put<std::uint64_t>(header.driver_state.size());
  out.put_bytes(header.driver_state);

  // Length (in the header and the trailer) and checksum.
  std::string& bytes = out.bytes();
  const std::uint64_t length = bytes.size() + kTrailerBytes;
  std::memcpy(bytes.data() + kLengthOffset, &length, sizeof(length));
  out.put(fnv1a(bytes));
  out.put(length);

  try {
    write_file_atomically(path, bytes);
  } catch (const std::runtime_error& error) {
    throw CheckpointError(error.what());
  }
}

SimulationSnapshot read_checkpoint(const std::filesystem::path& path,
                                   std::uint64_t expected_settings_hash, CheckpointHeader* header) {
  const std::string file = path.string();
  const std::string contents = read_bytes(path);
  const std::string_view bytes = contents;
  const std::size_t size = bytes.size();

  // Magic (a file shorter than it, if it starts like one, was cut).
  const std::string_view magic(kMagic, sizeof(kMagic));
  if (size < magic.size() && magic.substr(0, size) == bytes)
    throw CheckpointError(
        fmt::format("{}: truncated ({} of at least {} bytes)", file, size, kMinimumBytes));
  if (size < magic.size() || bytes.substr(0, magic.size()) != magic)
    throw CheckpointError(fmt::format("{}: not a cryodrill checkpoint", file));
  if (size < kLabelOffset)
    throw CheckpointError(
        fmt::format("{}: truncated ({} of at least {} bytes)", file, size, kMinimumBytes));

  // Length and checksum: a file shorter than its header says was cut; any
  // other disagreement means damage.
  const auto header_length = load<std::uint64_t>(bytes, kLengthOffset);
  const bool intact = size >= kMinimumBytes && header_length == size &&
                      load<std::uint64_t>(bytes, size - 8) == size &&
                      load<std::uint64_t>(bytes, size - kTrailerBytes) ==
                          fnv1a(bytes.substr(0, size - kTrailerBytes));
  if (!intact && header_length > size)
    throw CheckpointError(fmt::format("{}: truncated ({} of {} bytes)", file, size, header_length));
  if (!intact)
    throw CheckpointError(fmt::format("{}: checksum mismatch: the file is damaged", file));

  // Version and settings.
  const auto version = load<std::uint32_t>(bytes, kVersionOffset);
  if (version >= 1 && version < kOldestCheckpointVersion)
    throw CheckpointError(fmt::format("{}: version {}, this build reads versions {} to {}: {}",
                                      file, version, kOldestCheckpointVersion, kCheckpointVersion,
                                      kOlderCheckpointAdvice));
  if (version < kOldestCheckpointVersion || version > kCheckpointVersion)
    throw CheckpointError(fmt::format("{}: version {}, this build reads versions {} to {}", file,
                                      version, kOldestCheckpointVersion, kCheckpointVersion));
  const auto settings = load<std::uint64_t>(bytes, kSettingsHashOffset);
  if (expected_settings_hash != 0 && settings != expected_settings_hash)
    throw CheckpointError(fmt::format(
        "{}: written for other settings (hash {:016x}, this run's is {:016x}); it belongs to a "
        "different scenario",
        file, settings, expected_settings_hash));

  // Label and payload, in the order documented at the top of this file.
  Reader in(bytes.substr(kLabelOffset, size - kLabelOffset - kTrailerBytes), file);
  const auto label_length = in.get<std::uint32_t>("the label length");
  const std::string_view label = in.get_bytes(label_length, "the label");
  SimulationSnapshot snapshot;
  snapshot.particles = get_particles(in);
  const auto walls = in.get<std::uint64_t>("the wall count");
  if (walls > in.remaining() / kWallBytes)
    in.damaged(fmt::format("{} walls, more than the {} bytes left", walls, in.remaining()));
  snapshot.walls.reserve(walls);
  for (std::uint64_t w = 0; w < walls; ++w)
    snapshot.walls.push_back(get_wall(in));
  snapshot.neighbors = get_neighbors(in);
  snapshot.wall_contacts = get_wall_contacts(in);
  snapshot.counters = get_counters(in);
  snapshot.heat = get_heat(in);
  const auto has_tool = in.get<std::uint8_t>("the tool flag");
  if (has_tool > 1)
    in.damaged(fmt::format("tool flag {} is neither 0 nor 1", has_tool));
  if (has_tool == 1)
    snapshot.tool = get_tool(in);
  snapshot.sleep = get_sleep(in);
  if (version >= 6)
    snapshot.fields = get_fields(in);
  NeighborList::Snapshot& neighbors = snapshot.neighbors;
  const std::uint64_t blocks = neighbors.block_start.empty() ? 0 : neighbors.block_start.size() - 1;
  if (version >= 7) {
    for (std::uint32_t& d : neighbors.block_dims)
      d = in.get<std::uint32_t>("the neighbour block grid");
    const std::uint64_t grid =
        std::uint64_t{neighbors.block_dims[0]} * neighbors.block_dims[1] * neighbors.block_dims[2];
    if (grid != blocks)
      in.damaged(fmt::format("a block grid of {} blocks for {} neighbour blocks", grid, blocks));
  } else {
    neighbors.block_dims = {static_cast<std::uint32_t>(blocks), 1, 1};
  }
  const auto length = in.get<std::uint64_t>("the driver state length");
  if (length > in.remaining())
    in.damaged(
        fmt::format("driver state of {} bytes, more than the {} left", length, in.remaining()));
  const std::string_view driver_state = in.get_bytes(length, "the driver state");
  if (in.remaining() != 0)
    in.damaged(fmt::format("{} bytes after the payload", in.remaining()));

  if (header != nullptr) {
    header->version = version;
    header->settings_hash = settings;
    header->label = std::string(label);
    header->driver_state = std::string(driver_state);
  }
  return snapshot;
}

std::uint64_t settings_hash(const std::string& text) {
  return fnv1a(text);
}

}  // namespace cryodrill
