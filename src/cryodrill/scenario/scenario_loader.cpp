// Scenario loading with toml++.
//
// The document is parsed once, the overrides are written into it, and then one
// pass reads every table through a TableReader (scenario/toml_reader.hpp),
// which first rejects unknown keys and then converts and range-checks each
// value it is asked for. Messages need the line of each node; nodes that an
// override wrote have no line in the file, so an Origins map remembers which
// override wrote them, and messages about them name the override instead of a
// line.
//
// Each section has a key table (scenario/key_table.hpp), next to the code that
// reads what the table cannot (cross checks, files, materials): the allowed
// keys, the plain keys' reading and checking, the resolved TOML and
// docs/scenario.md's tables all come from it.
//
// resolved_toml() writes numbers in their shortest round-trip form and picks
// each temperature in degrees C so that adding kCelsiusToKelvin gives the stored
// kelvin value back bit for bit; reloading its text gives an equal Scenario.
#include "cryodrill/scenario/scenario_loader.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <unordered_map>

#include "cryodrill/io/numeric_csv.hpp"
#include "cryodrill/io/particle_csv.hpp"
#include "cryodrill/math/units.hpp"
#include "cryodrill/mesh/stl.hpp"
#include "cryodrill/parallel.hpp"
#include "cryodrill/scenario/key_table.hpp"
#include "cryodrill/scenario/toml_reader.hpp"

namespace cryodrill {
namespace {

constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

[[noreturn]] void fail_override(const std::string& override_text, const std::string& what) {
  throw ScenarioError(fmt::format("--set {}: {}", override_text, what));
}

// The drilling keys in the paper's units.
double mm_min_to_m_s(double mm_min) {
  return mm_min * 1e-3 / 60.0;
}
double mm_to_m(double mm) {
  return mm * 1e-3;
}

// A key's place, for cross checks made after reading.
struct Place {
  std::string where;
  std::string path;
};

// Material names appear in particle CSV files, so they are kept simple.
void check_material_name(const TableReader& reader, std::string_view key, const std::string& name) {
  const bool bad_char = std::any_of(name.begin(), name.end(), [](char c) {
    return c == ',' || c == '"' || std::isspace(static_cast<unsigned char>(c)) != 0;
  });
  if (name.empty() || bad_char) {
    fail(reader.origins().where(*reader.find(key)), reader.key_path(key),
         fmt::format("{} is not a material name (non-empty, no commas, quotes or spaces)",
                     quote(name)));
  }
}

// A reference to a declared material.
std::string read_material_reference(const TableReader& reader, std::string_view key,
                                    const std::vector<MaterialSettings>& materials) {
  std::string name = reader.required_string(key);
  const bool declared = std::any_of(materials.begin(), materials.end(),
                                    [&](const MaterialSettings& m) { return m.name == name; });
  if (!declared) {
    fail(reader.origins().where(*reader.find(key)), reader.key_path(key),
         fmt::format("no [[material]] named {}", quote(name)));
  }
  return name;
}

// [simulation.sleep]
const std::vector<Key<SleepSettings>>& sleep_keys() {
  static const std::vector<Key<SleepSettings>> keys = {
      {.name = "enabled",
       .unit = "–",
       .field = &SleepSettings::enabled,
       .default_value = "`true` (with the table)",
       .meaning = "`false` keeps the thresholds but sleeps nothing."},
      {.name = "speed_m_s",
       .unit = "m/s",
       .field = &SleepSettings::speed_m_s,
       .bounds = kPositive,
       .meaning = "At rest: centre speed and surface speed ω r below this ..."},
      {.name = "acceleration_m_s2",
       .unit = "m/s²",
       .field = &SleepSettings::acceleration_m_s2,
       .bounds = kPositive,
       .meaning = "... and unbalanced force / mass below this ..."},
      {.name = "rest_time_s",
       .unit = "s",
       .field = &SleepSettings::rest_time_s,
       .bounds = kPositive,
       .meaning = "... for this long."},
      {.name = "wake_speed_m_s",
       .unit = "m/s",
       .field = &SleepSettings::wake_speed_m_s,
       .bounds = kPositive,
       .meaning = "A neighbour moving faster than this wakes a sleeper."},
      {.name = "tool_margin_m",
       .unit = "m",
       .field = &SleepSettings::tool_margin_m,
       .bounds = kNonNegative,
       .meaning = "Nothing sleeps within the tool's bounding cylinder widened by this."},
  };
  return keys;
}

// [simulation.sleep], when the table is given.
void read_sleep(const TableReader& reader, SimulationSettings& simulation) {
  if (const toml::table* sleep = reader.subtable("sleep")) {
    const auto& keys = sleep_keys();
    const TableReader sleep_reader(reader.origins(), *sleep, "simulation.sleep", key_names(keys));
    simulation.sleep.enabled = true;  // the table asks for it
    read_keys(sleep_reader, keys, simulation.sleep);
  }
}

// A drilling run lasts as long as the drilling: no duration_s.
void write_duration(const KeyWriter& writer, const SimulationSettings& simulation) {
  if (!writer.has_tool)
    writer.line("duration_s", format_number(simulation.duration_s));
}

// Written only when set: a run or checkpoint made before the key existed
// keeps its settings hash (the resolved text is hashed), and reads back the same.
void write_thermal_fraction(const KeyWriter& writer, const SimulationSettings& simulation) {
  if (simulation.thermal_fraction != SimulationSettings{}.thermal_fraction)
    writer.line("thermal_fraction", format_number(simulation.thermal_fraction));
}

// Written only when set, as thermal_fraction: at the default (slabs, what
// every earlier build did) the hashes of before stand.
void write_block_axes(const KeyWriter& writer, const SimulationSettings& simulation) {
  if (simulation.block_axes != SimulationSettings{}.block_axes)
    writer.line("block_axes", std::to_string(simulation.block_axes));
}

// [simulation]
const std::vector<Key<SimulationSettings>>& simulation_keys() {
  static const std::vector<Key<SimulationSettings>> keys = {
      {.name = "duration_s",
       .unit = "s",
       .field = &SimulationSettings::duration_s,
       .bounds = kPositive,
       .write = write_duration,
       .meaning = "Simulated (physical) time of a run without a `[tool]` (a drilling run lasts "
                  "as long as the drilling: an error there)."},
      {.name = "time_step_s",
       .unit = "s",
       .field = &SimulationSettings::time_step_s,
       .bounds = kNonNegative,
       .meaning = "Mechanical time step. `0` means `rayleigh_fraction` × the Rayleigh time of "
                  "the smallest particle."},
      {.name = "rayleigh_fraction",
       .unit = "1",
       .field = &SimulationSettings::rayleigh_fraction,
       .bounds = {0.0, false, 1.0, true},
       .meaning = "Fraction of the Rayleigh time used as the step when `time_step_s = 0`."},
      {.name = "gravity_m_s2",
       .unit = "m/s²",
       .field = &SimulationSettings::gravity_m_s2,
       .meaning = "Gravity vector."},
      {.name = "thermal_every",
       .unit = "steps",
       .field = &SimulationSettings::thermal_every,
       .meaning = "Mechanical steps per thermal update. `0` means derived at every update from "
                  "the thermal stability bound: N dt <= `thermal_fraction` × min(m c / sum H), "
                  "clamped to [1, 1000] (docs/model.md, \"Sub-cycling\")."},
      {.name = "thermal_fraction",
       .unit = "1",
       .field = &SimulationSettings::thermal_fraction,
       .bounds = {0.0, false, 1.0, true},
       .write = write_thermal_fraction,
       .meaning = "Fraction of the stability bound a derived thermal interval takes "
                  "(`thermal_every = 0`). Above 1 the explicit update is unstable; the mechanics "
                  "do not depend on it, the temperatures do (docs/speed.md, \"The heat "
                  "interval\"). Written in the resolved scenario only when not the default. A "
                  "further case of a run (`cryodrill run --field`) may set its own."},
      {.name = "neighbor_skin_m",
       .unit = "m",
       .field = &SimulationSettings::neighbor_skin_m,
       .bounds = kNonNegative,
       .meaning = "Verlet skin of the neighbour list. `0` means 0.4 × the smallest radius."},
      {.name = "block_axes",
       .unit = "1",
       .field = &SimulationSettings::block_axes,
       .integers = {.min = 1, .max = 3},
       .write = write_block_axes,
       .meaning = "How the pair passes share a step between threads: the neighbour list's "
                  "blocks, each at least a cutoff on a side, are rows along the longest axis "
                  "(`1`: slabs), cut into columns along the second (`2`) and into layers along "
                  "the third (`3`). `1` is the fastest up to 4 threads; from 8, `3` (on a paper "
                  "case at 44-58 mm it leaves the pair pass 84-90 % efficient at 16 threads, "
                  "slabs 30-36 %, and costs 19 % more per step on 1 thread; docs/speed.md, "
                  "\"Beyond two cores\"). The results are the same for any thread count either "
                  "way, but differ in their last bits between settings (sums in another order), "
                  "so a sample prepared at one is not another's. Written in the "
                  "resolved scenario only when not `1`."},
      {.name = "threads",
       .unit = "1",
       .field = &SimulationSettings::threads,
       .integers = {.min = 0, .max = kMaxThreads},
       .meaning = "OpenMP threads. `0` means the OpenMP default. The CLI's `--threads` takes "
                  "precedence."},
      {.name = "time_scale",
       .unit = "1",
       .field = &SimulationSettings::time_scale,
       .bounds = {1.0, true, 1.0e4, true},
       .meaning =
           "Time scaling S (DESIGN.md 1.6): the drilling's rpm and feed × S, every heat "
           "capacity (particles, walls' contacts, the rod) / S, the heat source P = M ω / S, "
           "prescribed torque times / S; the thermal history is compressed by S while the flow "
           "stays quasi-static. Every output (CSV times, intervals, energies, `stop_at_s`) is in "
           "physical time. `1` is off. A drilling run reports the flow at the tool in "
           "`summary.json` (`flow_at_tool`: flight speed in the simulation, the inertial number "
           "I = (v_tip / 10 d) d / sqrt(p / ρ) with p the soil's weight above the final depth) "
           "and warns when I > 0.05, where the μ(I) rheology's friction has risen noticeably and "
           "the result depends on S."},
      {.name = "sleep",
       .unit = "table",
       .read = read_sleep,
       .default_value = "none",
       .allowed = "see below",
       .meaning = "Sleeping particles: `[simulation.sleep]`."},
  };
  return keys;
}

SimulationSettings read_simulation(const Origins& origins, const toml::table& table) {
  const auto& keys = simulation_keys();
  const TableReader reader(origins, table, "simulation", key_names(keys));
  SimulationSettings simulation;
  read_keys(reader, keys, simulation);
  return simulation;
}

// Left out of the hashed text: it shapes no result.
void write_progress_every(const KeyWriter& writer, const OutputSettings& output) {
  if (writer.with_pacing)
    writer.line("progress_every_wall_s", format_number(output.progress_every_wall_s));
}

// [output]
const std::vector<Key<OutputSettings>>& output_keys() {
  static const std::vector<Key<OutputSettings>> keys = {
      {.name = "timeseries_every_s",
       .unit = "s",
       .field = &OutputSettings::timeseries_every_s,
       .bounds = kPositive,
       .meaning = "Interval between rows of `timeseries.csv` and the drilling CSVs."},
      {.name = "snapshot_every_s",
       .unit = "s",
       .field = &OutputSettings::snapshot_every_s,
       .bounds = kNonNegative,
       .meaning = "Interval between VTU snapshots. `0` means only the final state."},
      {.name = "checkpoint_every_wall_s",
       .unit = "s (wall clock)",
       .field = &OutputSettings::checkpoint_every_wall_s,
       .bounds = kNonNegative,
       .meaning =
           "Interval of wall-clock time between checkpoints of the run "
           "(`RUN_DIR/checkpoint.ckpt`, replaced atomically); one is also written at a clean "
           "stop (SIGINT, SIGTERM), at a drilling run's last heat update before its feed ends "
           "(none after it, unless the run dwells) and where a run ends at its "
           "`drilling.stop_at_s`. `0`: only those. `cryodrill resume RUN_DIR` continues from "
           "it; `cryodrill resume --depth-mm D RUN_DIR` drills a finished or stopped run on to "
           "`D`, and `--stop-at-s T` runs one that ended at its stop time on to `T` (below)."},
      {.name = "progress_every_wall_s",
       .unit = "s (wall clock)",
       .field = &OutputSettings::progress_every_wall_s,
       .bounds = kNonNegative,
       .write = write_progress_every,
       .meaning =
           "A progress line at least this often in wall-clock time, besides one at each 5 % of "
           "the run: on stderr when it is not a terminal (a terminal gets one line rewritten in "
           "place twice a second instead), and always appended to `RUN_DIR/progress.txt` and "
           "kept, with where the run stands, in `RUN_DIR/status.json` (what `cryodrill status "
           "RUN_DIR` reads). `0`: only at each 5 %. It shapes no result: it is left out of the "
           "settings hashes, so changing it neither refuses a checkpoint nor prepares a cached "
           "sample again."},
  };
  return keys;
}

OutputSettings read_output(const Origins& origins, const toml::table& table) {
  const auto& keys = output_keys();
  const TableReader reader(origins, table, "output", key_names(keys));
  OutputSettings output;
  read_keys(reader, keys, output);
  return output;
}

// heat_capacity_table = [[T_c, c], ...]: at least two rows, T strictly
// ascending, c > 0; returned with T in K.
std::vector<std::pair<double, double>> read_heat_capacity_table(const Origins& origins,
                                                                const toml::node& node,
                                                                const std::string& path) {
  const toml::array* rows = node.as_array();
  if (rows == nullptr) {
    fail(origins.where(node), path,
         "expected an array of [temperature_c, c_j_kgk] rows, got " + type_name(node));
  }
  if (rows->size() < 2) {
    fail(origins.where(node), path,
         fmt::format("needs at least 2 rows [temperature_c, c_j_kgk], got {}", rows->size()));
  }
  std::vector<std::pair<double, double>> table_k;
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const std::string row_path = fmt::format("{}[{}]", path, i);
    const toml::array& row =
        to_array(origins, (*rows)[i], row_path, 2, "numbers [temperature_c, c_j_kgk]");
    const double temperature_c = to_number(origins, row[0], row_path + "[0]", kAboveAbsoluteZero);
    const double heat_capacity = to_number(origins, row[1], row_path + "[1]", kPositive);
    const double temperature_k = temperature_c + kCelsiusToKelvin;
    if (!table_k.empty() && !(temperature_k > table_k.back().first)) {
      fail(origins.where(row[0]), row_path + "[0]",
           "temperatures must be strictly ascending (more than the row before)");
    }
    table_k.emplace_back(temperature_k, heat_capacity);
  }
  return table_k;
}

void read_material_name(const TableReader& reader, MaterialSettings& material) {
  material.name = reader.required_string("name");
  check_material_name(reader, "name", material.name);
}

void write_material_name(const KeyWriter& writer, const MaterialSettings& material) {
  writer.line("name", quote(material.name));
}

// Written only when set, so that the hashes of the scenarios without it stay.
void write_conduction_shear_modulus(const KeyWriter& writer, const MaterialSettings& material) {
  if (material.conduction_shear_modulus_pa > 0.0)
    writer.line("conduction_shear_modulus_pa", format_number(material.conduction_shear_modulus_pa));
}

// Either a constant heat capacity or a table c(T), not both.
void write_heat_capacity(const KeyWriter& writer, const MaterialSettings& material) {
  if (material.heat_capacity_table_k.empty())
    writer.line("heat_capacity_j_kgk", format_number(material.heat_capacity_j_kgk));
}

void read_heat_capacity_rows(const TableReader& reader, MaterialSettings& material) {
  const toml::node* rows = reader.find("heat_capacity_table");
  if (rows == nullptr)
    return;
  if (reader.find("heat_capacity_j_kgk") != nullptr) {
    fail(reader.origins().where(*rows), reader.key_path("heat_capacity_table"),
         "give heat_capacity_j_kgk or heat_capacity_table, not both");
  }
  material.heat_capacity_table_k =
      read_heat_capacity_table(reader.origins(), *rows, reader.key_path("heat_capacity_table"));
}

void write_heat_capacity_rows(const KeyWriter& writer, const MaterialSettings& material) {
  if (material.heat_capacity_table_k.empty())
    return;
  std::string rows;
  for (const auto& [temperature_k, heat_capacity] : material.heat_capacity_table_k) {
    if (!rows.empty())
      rows += ", ";
    rows += format_vec2(kelvin_to_celsius(temperature_k), heat_capacity);
  }
  writer.line("heat_capacity_table", "[" + rows + "]");
}

// [[material]]
const std::vector<Key<MaterialSettings>>& material_keys() {
  static const std::vector<Key<MaterialSettings>> keys = {
      {.name = "name",
       .unit = "–",
       .read = read_material_name,
       .write = write_material_name,
       .default_value = "*required*",
       .allowed = "non-empty; no commas, quotes or whitespace; unique",
       .meaning = "Used by interactions, walls, particle sources and the `material` column of "
                  "particle CSVs."},
      {.name = "density_kg_m3",
       .unit = "kg/m³",
       .field = &MaterialSettings::density_kg_m3,
       .bounds = kPositive,
       .meaning = "Solid density."},
      {.name = "shear_modulus_pa",
       .unit = "Pa",
       .field = &MaterialSettings::shear_modulus_pa,
       .bounds = kPositive,
       .meaning = "Shear modulus G. The Young's modulus is E = 2G(1 + ν)."},
      {.name = "poisson_ratio",
       .unit = "1",
       .field = &MaterialSettings::poisson_ratio,
       .bounds = {-1.0, false, 0.5, false},
       .meaning = "Poisson's ratio ν."},
      {.name = "conductivity_w_mk",
       .unit = "W/(m·K)",
       .field = &MaterialSettings::conductivity_w_mk,
       .bounds = kNonNegative,
       .meaning = "Thermal conductivity of the solid."},
      {.name = "conduction_shear_modulus_pa",
       .unit = "Pa",
       .field = &MaterialSettings::conduction_shear_modulus_pa,
       .bounds = kPositive,
       .write = write_conduction_shear_modulus,
       .default_value = "absent (`shear_modulus_pa`)",
       .meaning = "The shear modulus contacts conduct at: each contact's conductance takes the "
                  "Hertz radius it would have under its force at this modulus, so a material "
                  "softened for a longer step keeps the stiff one's ETC (docs/model.md). Not "
                  "part of the sample's cache key; written to the resolved TOML only when "
                  "given."},
      {.name = "heat_capacity_j_kgk",
       .unit = "J/(kg·K)",
       .field = &MaterialSettings::heat_capacity_j_kgk,
       .bounds = kPositive,
       .write = write_heat_capacity,
       .meaning = "Constant specific heat. Give this or `heat_capacity_table`, not both."},
      {.name = "heat_capacity_table",
       .unit = "[°C, J/(kg·K)]",
       .read = read_heat_capacity_rows,
       .write = write_heat_capacity_rows,
       .default_value = "none",
       .allowed = "see below",
       .meaning = "Specific heat c(T) as rows `[[T_c, c], ...]`."},
  };
  return keys;
}

MaterialSettings read_material(const Origins& origins, const toml::table& table,
                               const std::string& path) {
  const auto& keys = material_keys();
  const TableReader reader(origins, table, path, key_names(keys));
  MaterialSettings material;
  read_keys(reader, keys, material);
  return material;
}

void write_interaction_materials(const KeyWriter& writer, const InteractionSettings& interaction) {
  writer.line("materials", fmt::format("[{}, {}]", quote(interaction.material_a),
                                       quote(interaction.material_b)));
}

// [[interaction]]
const std::vector<Key<InteractionSettings>>& interaction_keys() {
  static const std::vector<Key<InteractionSettings>> keys = {
      // Read by read_interaction, which knows the declared materials.
      {.name = "materials",
       .unit = "–",
       .write = write_interaction_materials,
       .default_value = "*required*",
       .allowed = "2 names of declared materials (the same name twice for a self pair)",
       .meaning = "The pair."},
      {.name = "friction",
       .unit = "1",
       .field = &InteractionSettings::friction,
       .bounds = kNonNegative,
       .meaning = "Coulomb sliding friction coefficient μ."},
      {.name = "restitution",
       .unit = "1",
       .field = &InteractionSettings::restitution,
       .bounds = {0.0, false, 1.0, true},
       .meaning = "Normal coefficient of restitution. It sets the viscous damping of the Hertz "
                  "contact."},
      {.name = "rolling_friction",
       .unit = "1",
       .field = &InteractionSettings::rolling_friction,
       .bounds = kNonNegative,
       .meaning = "Coefficient μ_r of the constant directional rolling-resistance torque."},
  };
  return keys;
}

InteractionSettings read_interaction(const Origins& origins, const toml::table& table,
                                     const std::string& path,
                                     const std::vector<MaterialSettings>& materials) {
  const auto& keys = interaction_keys();
  const TableReader reader(origins, table, path, key_names(keys));
  InteractionSettings interaction;

  // materials = ["a", "b"], both declared.
  const std::string names_path = reader.key_path("materials");
  const toml::array& names =
      to_array(origins, reader.require("materials"), names_path, 2, "material names");
  std::array<std::string, 2> pair;
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string element_path = fmt::format("{}[{}]", names_path, i);
    pair[i] = to_string(origins, names[i], element_path);
    const bool declared = std::any_of(materials.begin(), materials.end(),
                                      [&](const MaterialSettings& m) { return m.name == pair[i]; });
    if (!declared) {
      fail(origins.where(names[i]), element_path,
           fmt::format("no [[material]] named {}", quote(pair[i])));
    }
  }
  interaction.material_a = pair[0];
  interaction.material_b = pair[1];
  read_keys(reader, keys, interaction);
  return interaction;
}

// [[wall]]: a plane or a vertical cylinder; the type decides which geometry
// keys are allowed.
void write_wall_type(const KeyWriter& writer, const WallSettings& wall) {
  writer.line("type", quote(wall.type == WallType::kPlane ? "plane" : "cylinder"));
}

void write_point(const KeyWriter& writer, const WallSettings& wall) {
  if (wall.type == WallType::kPlane)
    writer.line("point_m", format_vec3(wall.point_m));
}

// Nonzero, normalised here (left as given when it is already of unit length,
// so that reloading changes nothing).
void read_normal(const TableReader& reader, WallSettings& wall) {
  if (wall.type != WallType::kPlane)
    return;
  const Vec3 normal = reader.vec3("normal", wall.normal);
  const double length2 = norm2(normal);
  if (length2 == 0.0)
    fail(reader.origins().where(*reader.find("normal")), reader.key_path("normal"),
         "must be nonzero");
  wall.normal = std::abs(length2 - 1.0) <= 1e-12 ? normal : normal * (1.0 / std::sqrt(length2));
}
void write_normal(const KeyWriter& writer, const WallSettings& wall) {
  if (wall.type == WallType::kPlane)
    writer.line("normal", format_vec3(wall.normal));
}

void read_wall_center(const TableReader& reader, WallSettings& wall) {
  const auto center = reader.vec2("center_m", {wall.center_x_m, wall.center_y_m});
  wall.center_x_m = center[0];
  wall.center_y_m = center[1];
}
void write_wall_center(const KeyWriter& writer, const WallSettings& wall) {
  if (wall.type == WallType::kCylinder)
    writer.line("center_m", format_vec2(wall.center_x_m, wall.center_y_m));
}

void read_wall_radius(const TableReader& reader, WallSettings& wall) {
  if (wall.type == WallType::kCylinder)
    wall.radius_m = reader.required_number("radius_m", kPositive);
}
void write_wall_radius(const KeyWriter& writer, const WallSettings& wall) {
  if (wall.type == WallType::kCylinder)
    writer.line("radius_m", format_number(wall.radius_m));
}

void write_wall_material_name(const KeyWriter& writer, const WallSettings& wall) {
  writer.line("material", quote(wall.material));
}

// Omitted: an adiabatic wall.
void read_wall_temperature(const TableReader& reader, WallSettings& wall) {
  if (reader.find("temperature_c") != nullptr)
    wall.temperature_k = celsius_to_kelvin(reader.number("temperature_c", 0.0, kAboveAbsoluteZero));
}
void write_wall_temperature(const KeyWriter& writer, const WallSettings& wall) {
  if (wall.temperature_k)
    writer.line("temperature_c", format_number(kelvin_to_celsius(*wall.temperature_k)));
}

const std::vector<Key<WallSettings>>& wall_keys() {
  static const std::vector<Key<WallSettings>> keys = {
      // Read by read_wall first: it decides the keys allowed.
      {.name = "type",
       .unit = "–",
       .write = write_wall_type,
       .default_value = "*required*",
       .allowed = "`\"plane\"` or `\"cylinder\"`",
       .meaning = "The kind of wall."},
      {.name = "point_m",
       .unit = "m",
       .field = &WallSettings::point_m,
       .write = write_point,
       .allowed = "3 numbers (plane only)",
       .meaning = "A point on the plane.",
       .only_with = "plane"},
      {.name = "normal",
       .unit = "1",
       .field = &WallSettings::normal,
       .read = read_normal,
       .write = write_normal,
       .allowed = "3 numbers, not all zero (plane only)",
       .meaning = "Normal pointing towards the particles. The loader normalises it (and leaves "
                  "it as given if it is already of unit length to within 1e-12).",
       .only_with = "plane"},
      {.name = "center_m",
       .unit = "m",
       .read = read_wall_center,
       .write = write_wall_center,
       .default_value = "`[0.0, 0.0]`",
       .allowed = "2 numbers `[x, y]` (cylinder only)",
       .meaning = "Position of the cylinder's vertical axis.",
       .only_with = "cylinder"},
      {.name = "radius_m",
       .unit = "m",
       .read = read_wall_radius,
       .write = write_wall_radius,
       .default_value = "*required* (cylinder only)",
       .allowed = "> 0",
       .meaning = "Cylinder radius. The particles are kept inside it.",
       .only_with = "cylinder"},
      // Read by read_wall, which knows the materials.
      {.name = "material",
       .unit = "–",
       .write = write_wall_material_name,
       .default_value = "*required*",
       .allowed = "a declared material",
       .meaning = "The wall's material."},
      {.name = "temperature_c",
       .unit = "°C",
       .read = read_wall_temperature,
       .write = write_wall_temperature,
       .default_value = "none (adiabatic)",
       .allowed = "> -273.15",
       .meaning = "Fixed wall temperature. Omit it for a wall that exchanges no heat."},
  };
  return keys;
}

WallSettings read_wall(const Origins& origins, const toml::table& table, const std::string& path,
                       const std::vector<MaterialSettings>& materials) {
  const auto& keys = wall_keys();
  const TableReader type_reader(origins, table, path, key_names(keys));
  const std::string type = type_reader.required_choice("type", {"plane", "cylinder"});
  WallSettings wall;
  wall.type = type == "plane" ? WallType::kPlane : WallType::kCylinder;
  const TableReader reader(origins, table, path, key_names(keys, type),
                           fmt::format("for type = \"{}\"", type));
  read_keys(reader, keys, wall);
  wall.material = read_material_reference(reader, "material", materials);
  return wall;
}

// A [particles.generate] region: a vertical cylinder between two heights,
// or an axis-aligned box. Written as an inline table by write_region.
void read_region_center(const TableReader& reader, RegionSettings& region) {
  const auto center = reader.vec2("center_m", {region.center_x_m, region.center_y_m});
  region.center_x_m = center[0];
  region.center_y_m = center[1];
}

void read_cylinder_extent(const TableReader& reader, RegionSettings& region) {
  region.radius_m = reader.required_number("radius_m", kPositive);
  region.min_m.z = reader.required_number("z_min_m", kAnyNumber);
  region.max_m.z = reader.required_number("z_max_m", kAnyNumber);
  if (!(region.max_m.z > region.min_m.z))
    fail(reader.origins().where(*reader.find("z_max_m")), reader.key_path("z_max_m"),
         fmt::format("must be > z_min_m ({})", region.min_m.z));
}

// max_m > min_m in every component.
void read_box(const TableReader& reader, RegionSettings& region) {
  region.min_m = reader.required_vec3("min_m");
  region.max_m = reader.required_vec3("max_m");
  const std::array<double, 3> low = {region.min_m.x, region.min_m.y, region.min_m.z};
  const std::array<double, 3> high = {region.max_m.x, region.max_m.y, region.max_m.z};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(high[i] > low[i]))
      fail(reader.origins().where(*reader.find("max_m")),
           fmt::format("{}[{}]", reader.key_path("max_m"), i),
           fmt::format("must be > min_m[{}] ({})", i, low[i]));
  }
}

const std::vector<Key<RegionSettings>>& region_keys() {
  static const std::vector<Key<RegionSettings>> keys = {
      // Read by read_region first: it decides the keys allowed.
      {.name = "type",
       .unit = "–",
       .default_value = "*required*",
       .allowed = "`\"cylinder\"` or `\"box\"`",
       .meaning = "The kind of region."},
      {.name = "center_m",
       .unit = "m",
       .read = read_region_center,
       .default_value = "`[0.0, 0.0]`",
       .allowed = "2 numbers `[x, y]`",
       .meaning = "Axis position.",
       .only_with = "cylinder"},
      // radius_m, z_min_m and z_max_m, read together (z_max_m above z_min_m).
      {.name = "radius_m",
       .unit = "m",
       .read = read_cylinder_extent,
       .default_value = "*required*",
       .allowed = "> 0",
       .meaning = "Radius.",
       .only_with = "cylinder"},
      {.name = "z_min_m",
       .unit = "m",
       .default_value = "*required*",
       .allowed = "a number",
       .meaning = "Bottom height.",
       .only_with = "cylinder"},
      {.name = "z_max_m",
       .unit = "m",
       .default_value = "*required*",
       .allowed = "> `z_min_m`",
       .meaning = "Top height.",
       .only_with = "cylinder"},
      // min_m and max_m, read together.
      {.name = "min_m",
       .unit = "m",
       .read = read_box,
       .default_value = "*required*",
       .allowed = "3 numbers",
       .meaning = "Lower corner.",
       .only_with = "box"},
      {.name = "max_m",
       .unit = "m",
       .default_value = "*required*",
       .allowed = "each component > that of `min_m`",
       .meaning = "Upper corner.",
       .only_with = "box"},
  };
  return keys;
}

RegionSettings read_region(const Origins& origins, const toml::table& table,
                           const std::string& path) {
  const auto& keys = region_keys();
  const TableReader type_reader(origins, table, path, key_names(keys));
  const std::string type = type_reader.required_choice("type", {"cylinder", "box"});
  const TableReader reader(origins, table, path, key_names(keys, type),
                           fmt::format("for type = \"{}\"", type));
  RegionSettings region;
  region.type = type == "cylinder" ? RegionType::kCylinder : RegionType::kBox;
  for (const Key<RegionSettings>& key : keys)
    if (key.read != nullptr && in_form(key, type))
      key.read(reader, region);
  return region;
}

// [particles.generate]
void read_count(const TableReader& reader, GenerateSettings& generate) {
  generate.count = static_cast<int>(reader.required_integer("count", 1, kIntMax));
}
void read_generate_temperature(const TableReader& reader, GenerateSettings& generate) {
  generate.temperature_k =
      reader.number("temperature_c", -196.0, kAboveAbsoluteZero) + kCelsiusToKelvin;
}
void write_generate_temperature(const KeyWriter& writer, const GenerateSettings& generate) {
  writer.line("temperature_c", format_number(kelvin_to_celsius(generate.temperature_k)));
}
void write_generate_material(const KeyWriter& writer, const GenerateSettings& generate) {
  writer.line("material", quote(generate.material));
}
void write_region(const KeyWriter& writer, const GenerateSettings& generate) {
  const RegionSettings& region = generate.region;
  if (region.type == RegionType::kCylinder)
    writer.line("region", fmt::format("{{ type = \"cylinder\", center_m = {}, radius_m = {}, "
                                      "z_min_m = {}, z_max_m = {} }}",
                                      format_vec2(region.center_x_m, region.center_y_m),
                                      format_number(region.radius_m), format_number(region.min_m.z),
                                      format_number(region.max_m.z)));
  else
    writer.line("region", fmt::format("{{ type = \"box\", min_m = {}, max_m = {} }}",
                                      format_vec3(region.min_m), format_vec3(region.max_m)));
}

const std::vector<Key<GenerateSettings>>& generate_keys() {
  static const std::vector<Key<GenerateSettings>> keys = {
      {.name = "count",
       .unit = "1",
       .field = &GenerateSettings::count,
       .integers = {.min = 1, .max = kIntMax},
       .read = read_count,
       .default_value = "*required*",
       .meaning = "Number of particles."},
      {.name = "diameter_m",
       .unit = "m",
       .field = &GenerateSettings::diameter_m,
       .bounds = kPositive,
       .meaning = "Particle diameter."},
      // Read by read_generate, which knows the materials.
      {.name = "material",
       .unit = "–",
       .write = write_generate_material,
       .default_value = "*required*",
       .allowed = "a declared material",
       .meaning = "The particles' material."},
      {.name = "temperature_c",
       .unit = "°C",
       .read = read_generate_temperature,
       .write = write_generate_temperature,
       .default_value = "`-196.0`",
       .allowed = "> -273.15",
       .meaning = "Initial temperature."},
      {.name = "seed",
       .unit = "1",
       .field = &GenerateSettings::seed,
       .integers = {.min = 0, .max = kInt64Max},
       .meaning = "Random seed for placement. The same seed gives the same bed."},
      // Read by read_generate.
      {.name = "region",
       .unit = "table",
       .write = write_region,
       .default_value = "*required*",
       .allowed = "see below",
       .meaning = "Where the particles are placed. It can be an inline table or "
                  "`[particles.generate.region]`."},
  };
  return keys;
}

GenerateSettings read_generate(const Origins& origins, const toml::table& table,
                               const std::string& path,
                               const std::vector<MaterialSettings>& materials) {
  const auto& keys = generate_keys();
  const TableReader reader(origins, table, path, key_names(keys));
  GenerateSettings generate;
  read_keys(reader, keys, generate);
  generate.material = read_material_reference(reader, "material", materials);
  generate.region =
      read_region(origins, reader.required_subtable("region"), reader.key_path("region"));
  return generate;
}

// [particles]: both keys read by read_particles.
void write_csv(const KeyWriter& writer, const ParticleSourceSettings& particles) {
  if (!particles.generate)
    writer.line("csv", quote(particles.csv.string()));
}

const std::vector<Key<ParticleSourceSettings>>& particles_keys() {
  static const std::vector<Key<ParticleSourceSettings>> keys = {
      {.name = "csv",
       .unit = "path",
       .write = write_csv,
       .default_value = "none",
       .allowed = "an existing file",
       .meaning =
           "A particle CSV, relative to the scenario file's folder (stored as an absolute "
           "path). It needs a header row with the columns "
           "`x_m,y_m,z_m,radius_m,temperature_c,material`, and may add "
           "`vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s`; see "
           "`src/cryodrill/io/particle_csv.hpp`. Read and checked at load: every value finite, "
           "coordinates within 1000 m, radius in (0, 1] m, speeds up to 50 m/s, spins up to 1e6 "
           "rad/s, every material declared, and no two particles overlapping by more than 50 % "
           "of the smaller radius (a duplicated row)."},
      {.name = "generate",
       .unit = "table",
       .default_value = "none",
       .allowed = "see below",
       .meaning = "Particles placed at random in a region."},
  };
  return keys;
}

void write_particles(const KeyWriter& writer, const ParticleSourceSettings& particles) {
  writer.out += "\n[particles]\n";
  if (particles.generate) {
    writer.out += "\n[particles.generate]\n";
    write_keys(writer, generate_keys(), *particles.generate);
  }
  write_keys(writer, particles_keys(), particles);
}

// [particles]: exactly one of csv = "path" and [particles.generate].
ParticleSourceSettings read_particles(const TableReader& reader,
                                      const std::filesystem::path& base_dir,
                                      const std::vector<MaterialSettings>& materials,
                                      Place& source_place) {
  const Origins& origins = reader.origins();
  const toml::node* csv = reader.find("csv");
  const toml::node* generate = reader.find("generate");
  if (csv != nullptr && generate != nullptr) {
    fail(reader.where(), reader.path(),
         "give either csv = \"...\" or [particles.generate], not both");
  }
  if (csv == nullptr && generate == nullptr) {
    fail(reader.where(), reader.path(),
         "missing a particle source: csv = \"...\" or [particles.generate]");
  }

  ParticleSourceSettings particles;
  if (csv != nullptr) {
    // The CSV path is relative to the scenario file's directory, and must exist.
    const std::string text = to_string(origins, *csv, reader.key_path("csv"));
    if (text.empty())
      fail(origins.where(*csv), reader.key_path("csv"), "must not be empty");
    std::error_code error;
    std::filesystem::path path = std::filesystem::path(text);
    if (path.is_relative())
      path = base_dir / path;
    path = std::filesystem::absolute(path, error).lexically_normal();
    if (error || !std::filesystem::is_regular_file(path, error)) {
      fail(origins.where(*csv), reader.key_path("csv"),
           fmt::format("file not found: {}", path.string()));
    }
    particles.csv = path;
    source_place = {origins.where(*csv), reader.key_path("csv")};
  } else {
    const toml::table& generate_table = reader.required_subtable("generate");
    particles.generate =
        read_generate(origins, generate_table, reader.key_path("generate"), materials);
    source_place = {origins.where(*generate_table.get("material")),
                    reader.key_path("generate.material")};
  }
  return particles;
}

// Rows of numbers [[a, b, ...], ...]: at least `min_rows`, each of `width`
// numbers; `describe` names the columns for messages ("[height_m, temperature_c]").
const toml::array& to_rows(const Origins& origins, const toml::node& node, const std::string& path,
                           std::size_t min_rows, std::string_view describe) {
  const toml::array* rows = node.as_array();
  if (rows == nullptr)
    fail(origins.where(node), path,
         fmt::format("expected an array of {} rows, got {}", describe, type_name(node)));
  if (rows->size() < min_rows)
    fail(origins.where(node), path,
         fmt::format("needs at least {} row{} {}, got {}", min_rows, min_rows == 1 ? "" : "s",
                     describe, rows->size()));
  return *rows;
}

// temperature_profile = [[height_m, temperature_c], ...]: at least two rows,
// heights strictly ascending; returned with temperatures in K.
std::vector<std::pair<double, double>> read_temperature_profile(const Origins& origins,
                                                                const toml::node& node,
                                                                const std::string& path) {
  const toml::array& rows = to_rows(origins, node, path, 2, "[height_m, temperature_c]");
  std::vector<std::pair<double, double>> profile_k;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string row_path = fmt::format("{}[{}]", path, i);
    const toml::array& row =
        to_array(origins, rows[i], row_path, 2, "numbers [height_m, temperature_c]");
    const double height = to_number(origins, row[0], row_path + "[0]", kAnyNumber);
    const double temperature_c = to_number(origins, row[1], row_path + "[1]", kAboveAbsoluteZero);
    if (!profile_k.empty() && !(height > profile_k.back().first)) {
      fail(origins.where(row[0]), row_path + "[0]",
           "heights must be strictly ascending (more than the row before)");
    }
    profile_k.emplace_back(height, temperature_c + kCelsiusToKelvin);
  }
  return profile_k;
}

// size_distribution = [[d_min_m, d_max_m, mass_fraction], ...]: diameters > 0,
// d_max_m >= d_min_m, fractions in (0, 1] summing to 1.
std::vector<SizeBin> read_size_distribution(const Origins& origins, const toml::node& node,
                                            const std::string& path) {
  const toml::array& rows = to_rows(origins, node, path, 1, "[d_min_m, d_max_m, mass_fraction]");
  std::vector<SizeBin> bins;
  double sum = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string row_path = fmt::format("{}[{}]", path, i);
    const toml::array& row =
        to_array(origins, rows[i], row_path, 3, "numbers [d_min_m, d_max_m, mass_fraction]");
    SizeBin bin;
    bin.d_min_m = to_number(origins, row[0], row_path + "[0]", kPositive);
    bin.d_max_m = to_number(origins, row[1], row_path + "[1]", kPositive);
    if (bin.d_max_m < bin.d_min_m)
      fail(origins.where(row[1]), row_path + "[1]",
           fmt::format("must be >= d_min_m ({})", bin.d_min_m));
    bin.mass_fraction = to_number(origins, row[2], row_path + "[2]", {0.0, false, 1.0, true});
    sum += bin.mass_fraction;
    bins.push_back(bin);
  }
  if (std::abs(sum - 1.0) > 1e-6)
    fail(
        origins.where(node), path,
        fmt::format("the mass fractions must sum to 1 (got {}); give fractions, not percent", sum));
  return bins;
}

// [sample] with `from`: a prepared sample, and the ice of its zones.
void read_zone_ice(const TableReader& reader, SampleSettings& sample) {
  const toml::node* ice = reader.find("zone_ice_wt_pct");
  if (ice == nullptr)
    return;
  const toml::array* array = ice->as_array();
  if (array == nullptr || array->empty())
    fail(reader.origins().where(*ice), "sample.zone_ice_wt_pct",
         "expected a non-empty array of numbers, got " + type_name(*ice));
  for (std::size_t i = 0; i < array->size(); ++i)
    sample.zone_ice_wt_pct.push_back(to_number(reader.origins(), (*array)[i],
                                               fmt::format("sample.zone_ice_wt_pct[{}]", i),
                                               {0.0, true, 100.0, false}));
}
void write_zone_ice(const KeyWriter& writer, const SampleSettings& sample) {
  if (sample.zone_ice_wt_pct.empty())
    return;
  std::string values;
  for (const double ice : sample.zone_ice_wt_pct)
    values += (values.empty() ? "" : ", ") + format_number(ice);
  writer.line("zone_ice_wt_pct", "[" + values + "]");
}
void write_from(const KeyWriter& writer, const SampleSettings& sample) {
  writer.line("from", quote(sample.from.string()));
}

const std::vector<Key<SampleSettings>>& sample_from_keys() {
  static const std::vector<Key<SampleSettings>> keys = {
      // Read by read_sample, which knows the scenario's folder.
      {.name = "from",
       .unit = "path",
       .write = write_from,
       .default_value = "none",
       .allowed = "an existing file; no other `[sample]` key beside it but `zone_ice_wt_pct`",
       .meaning = "A checkpoint written by `cryodrill prepare`, relative to the scenario file's "
                  "folder (stored as an absolute path). Its `.zones.csv` must lie beside it."},
      {.name = "zone_ice_wt_pct",
       .unit = "wt%",
       .read = read_zone_ice,
       .write = write_zone_ice,
       .default_value = "the `.zones.csv`'s",
       .allowed = "non-empty array, each in [0, 100); one value for each zone of the sample "
                  "(counted from 0, as in its `.zones.csv`)",
       .meaning = "The ice content of each zone's particles, in place of the one the sample was "
                  "prepared with. A scenario prepared on the fly (below) writes it from its own "
                  "`[sample]`, so cases that differ in ice content share one cached sample. A "
                  "zone the list does not reach is refused when the run starts."},
  };
  return keys;
}

// [sample] without `from`: a sample to prepare.
void write_wall_material(const KeyWriter& writer, const SampleSettings& sample) {
  writer.line("wall_material", quote(sample.wall_material));
}

// Uniform or a profile over height, not both.
void read_sample_temperature(const TableReader& reader, SampleSettings& sample) {
  if (const toml::node* profile = reader.find("temperature_profile")) {
    if (reader.find("temperature_c") != nullptr)
      fail(reader.origins().where(*profile), "sample.temperature_profile",
           "give temperature_c or temperature_profile, not both");
    sample.temperature_profile_k =
        read_temperature_profile(reader.origins(), *profile, "sample.temperature_profile");
  } else {
    sample.temperature_k =
        reader.number("temperature_c", -196.0, kAboveAbsoluteZero) + kCelsiusToKelvin;
  }
}
void write_sample_temperature(const KeyWriter& writer, const SampleSettings& sample) {
  if (sample.temperature_profile_k.empty())
    writer.line("temperature_c", format_number(kelvin_to_celsius(sample.temperature_k)));
}
void write_sample_temperature_profile(const KeyWriter& writer, const SampleSettings& sample) {
  if (sample.temperature_profile_k.empty())
    return;
  std::string rows;
  for (const auto& [height, temperature_k] : sample.temperature_profile_k) {
    if (!rows.empty())
      rows += ", ";
    rows += format_vec2(height, kelvin_to_celsius(temperature_k));
  }
  writer.line("temperature_profile", "[" + rows + "]");
}

// Not below relax_min_s, read before it.
void read_relax_max(const TableReader& reader, SampleSettings& sample) {
  sample.relax_max_s = reader.number("relax_max_s", sample.relax_max_s, kPositive);
  if (sample.relax_max_s < sample.relax_min_s) {
    const toml::node* node = reader.find("relax_max_s");
    fail(node ? reader.origins().where(*node) : reader.where(), "sample.relax_max_s",
         fmt::format("must be >= relax_min_s ({})", sample.relax_min_s));
  }
}

// Absent: the simulation's.
void read_sample_rayleigh_fraction(const TableReader& reader, SampleSettings& sample) {
  if (reader.find("rayleigh_fraction") != nullptr)
    sample.rayleigh_fraction = reader.number("rayleigh_fraction", 0.0, {0.0, false, 1.0, true});
}
void write_sample_rayleigh_fraction(const KeyWriter& writer, const SampleSettings& sample) {
  if (sample.rayleigh_fraction)
    writer.line("rayleigh_fraction", format_number(*sample.rayleigh_fraction));
}

const std::vector<Key<SampleSettings>>& sample_keys() {
  static const std::vector<Key<SampleSettings>> keys = {
      {.name = "container_radius_m",
       .unit = "m",
       .field = &SampleSettings::container_radius_m,
       .bounds = kPositive,
       .meaning = "Radius of the cylindrical sample and its container."},
      {.name = "height_m",
       .unit = "m",
       .field = &SampleSettings::height_m,
       .bounds = kPositive,
       .meaning = "Nominal height of the prepared bed. It sizes derived zone counts and depth "
                  "bands; the measured surface height is reported."},
      // Read by read_sample, which knows the materials.
      {.name = "wall_material",
       .unit = "–",
       .write = write_wall_material,
       .default_value = "*required*",
       .allowed = "a declared material",
       .meaning = "Material of the floor and the cylinder."},
      {.name = "temperature_c",
       .unit = "°C",
       .read = read_sample_temperature,
       .write = write_sample_temperature,
       .default_value = "`-196.0`",
       .allowed = "> -273.15",
       .meaning = "Uniform initial temperature. Give this or `temperature_profile`, not both."},
      {.name = "temperature_profile",
       .unit = "[m, °C]",
       .write = write_sample_temperature_profile,
       .default_value = "none",
       .allowed = "≥ 2 rows `[height_m, temperature_c]`, heights strictly ascending",
       .meaning = "Initial temperature over height (z from the floor), linear between rows and "
                  "constant beyond the ends, set at each particle's final height."},
      {.name = "ice_wt_pct",
       .unit = "wt%",
       .field = &SampleSettings::ice_wt_pct,
       .bounds = {0.0, true, 100.0, false},
       .meaning = "Ice content of every zone that gives none, carried per particle for the "
                  "sublimation estimate."},
      {.name = "seed",
       .unit = "1",
       .field = &SampleSettings::seed,
       .integers = {.min = 0, .max = kInt64Max},
       .meaning = "Random seed of sizes, insertion and deposition. The same seed gives the same "
                  "sample."},
      {.name = "solid_fraction_estimate",
       .unit = "1",
       .field = &SampleSettings::solid_fraction_estimate,
       .bounds = {0.0, false, 0.74, true},
       .meaning = "The solid fraction assumed to derive the count of a zone whose `count` is 0: "
                  "count = this × zone volume / mean particle volume."},
      {.name = "insertion_solid_fraction",
       .unit = "1",
       .field = &SampleSettings::insertion_solid_fraction,
       .bounds = {0.0, false, 0.38, true},
       .meaning = "Solid fraction of the random sequential insertion (it saturates near 0.38); "
                  "the insertion column is as tall as this needs."},
      {.name = "deposition",
       .unit = "–",
       .field = &SampleSettings::deposition,
       .meaning = "Deposit the inserted spheres geometrically before settling (sample.md). "
                  "`false`: the DEM settles the insertion column."},
      {.name = "confine_zones",
       .unit = "–",
       .field = &SampleSettings::confine_zones,
       .meaning = "Zone membranes while the bed settles: each zone's particle centres stay in "
                  "its band of radii (sample.md)."},
      {.name = "local_damping",
       .unit = "1",
       .field = &SampleSettings::local_damping,
       .bounds = {0.0, true, 1.0, false},
       .meaning = "Cundall's local damping while the bed settles and is compacted (not while it "
                  "relaxes); `0` turns it off."},
      {.name = "settle_energy_ratio",
       .unit = "1",
       .field = &SampleSettings::settle_energy_ratio,
       .bounds = kPositive,
       .meaning = "Settled and relaxed below this kinetic energy ratio: the mean over particles "
                  "of ½ m v² / (m g d)."},
      {.name = "settle_force_ratio",
       .unit = "1",
       .field = &SampleSettings::settle_force_ratio,
       .bounds = kPositive,
       .meaning = "Relaxed below this unbalanced force ratio as well: mean net force / mean "
                  "contact force."},
      {.name = "settle_max_s",
       .unit = "s",
       .field = &SampleSettings::settle_max_s,
       .bounds = kPositive,
       .meaning = "Simulated time after which settling stops even if it has not converged (the "
                  "report says so)."},
      {.name = "relax_min_s",
       .unit = "s",
       .field = &SampleSettings::relax_min_s,
       .bounds = kNonNegative,
       .meaning = "Shortest relaxation after the piston is removed."},
      {.name = "relax_max_s",
       .unit = "s",
       .field = &SampleSettings::relax_max_s,
       .bounds = kPositive,
       .read = read_relax_max,
       .allowed = ">= `relax_min_s`",
       .meaning = "Longest relaxation (the report says if it did not converge)."},
      {.name = "rayleigh_fraction",
       .unit = "1",
       .read = read_sample_rayleigh_fraction,
       .write = write_sample_rayleigh_fraction,
       .default_value = "`[simulation]`'s",
       .allowed = "(0, 1]",
       .meaning = "The preparation's step as a fraction of the Rayleigh time (when "
                  "`time_step_s = 0`). A run on the sample steps at `[simulation]`'s, so a "
                  "sample can be prepared at one step and drilled at another; the sample cache "
                  "keys on the preparation's step, whichever key gives it."},
      // Read and written by their own sections.
      {.name = "zone",
       .unit = "tables",
       .default_value = "*required*",
       .allowed = "at least one; see below",
       .meaning = "The bands of the sample: `[[sample.zone]]`."},
      {.name = "compaction",
       .unit = "table",
       .default_value = "the defaults below",
       .allowed = "see below",
       .meaning = "How the sample is pressed: `[sample.compaction]`."},
  };
  return keys;
}

// [sample.compaction]: the target is a pressure or a bulk density, not both.
void read_compaction_target(const TableReader& reader, CompactionSettings& compaction) {
  const toml::node* density = reader.find("bulk_density_kg_m3");
  if (density != nullptr) {
    if (reader.find("pressure_pa") != nullptr)
      fail(reader.origins().where(*density), reader.key_path("bulk_density_kg_m3"),
           "give pressure_pa or bulk_density_kg_m3, not both");
    compaction.target = CompactionTarget::kBulkDensity;
    compaction.bulk_density_kg_m3 = reader.required_number("bulk_density_kg_m3", kPositive);
  } else {
    compaction.pressure_pa = reader.number("pressure_pa", compaction.pressure_pa, kPositive);
  }
}
void write_pressure(const KeyWriter& writer, const CompactionSettings& compaction) {
  if (compaction.target == CompactionTarget::kPressure)
    writer.line("pressure_pa", format_number(compaction.pressure_pa));
}
void write_bulk_density(const KeyWriter& writer, const CompactionSettings& compaction) {
  if (compaction.target == CompactionTarget::kBulkDensity)
    writer.line("bulk_density_kg_m3", format_number(compaction.bulk_density_kg_m3));
}

// Above the pressure target, read before it.
void read_max_pressure(const TableReader& reader, CompactionSettings& compaction) {
  compaction.max_pressure_pa =
      reader.number("max_pressure_pa", compaction.max_pressure_pa, kPositive);
  if (compaction.target == CompactionTarget::kPressure &&
      !(compaction.pressure_pa < compaction.max_pressure_pa)) {
    const toml::node* node = reader.find("pressure_pa");
    fail(node ? reader.origins().where(*node) : reader.where(), reader.key_path("pressure_pa"),
         fmt::format("must be < max_pressure_pa ({})", compaction.max_pressure_pa));
  }
}
void write_piston_material(const KeyWriter& writer, const CompactionSettings& compaction) {
  writer.line("piston_material", quote(compaction.piston_material));
}

const std::vector<Key<CompactionSettings>>& compaction_keys() {
  static const std::vector<Key<CompactionSettings>> keys = {
      {.name = "cycles",
       .unit = "1",
       .field = &CompactionSettings::cycles,
       .meaning = "Times the piston is pressed (the lab pressed five times); `0`: no "
                  "compaction."},
      {.name = "pressure_pa",
       .unit = "Pa",
       .field = &CompactionSettings::pressure_pa,
       .bounds = kPositive,
       .read = read_compaction_target,
       .write = write_pressure,
       .allowed = "> 0, < `max_pressure_pa`",
       .meaning = "Target mean pressure on the piston (the paper gives none; 20 kPa is 77 N on a "
                  "70 mm piston). Give this or `bulk_density_kg_m3`, not both."},
      {.name = "bulk_density_kg_m3",
       .unit = "kg/m³",
       .write = write_bulk_density,
       .default_value = "none",
       .allowed = "> 0",
       .meaning = "Target bulk density under the piston: total mass / (π R² × piston height)."},
      {.name = "piston_speed_m_s",
       .unit = "m/s",
       .field = &CompactionSettings::piston_speed_m_s,
       .bounds = kPositive,
       .meaning = "Approach speed, servo speed limit and retreat speed of all cycles but the "
                  "last."},
      {.name = "unload_speed_m_s",
       .unit = "m/s",
       .field = &CompactionSettings::unload_speed_m_s,
       .bounds = kPositive,
       .meaning = "Retreat speed of the last cycle (a slow retreat leaves the surface at rest)."},
      {.name = "hold_s",
       .unit = "s",
       .field = &CompactionSettings::hold_s,
       .bounds = kNonNegative,
       .meaning = "Time held at the target in each cycle."},
      {.name = "max_pressure_pa",
       .unit = "Pa",
       .field = &CompactionSettings::max_pressure_pa,
       .bounds = kPositive,
       .read = read_max_pressure,
       .meaning = "Every load stops at this pressure (the report marks the cycle `capped`)."},
      // Read by read_compaction, which knows the materials.
      {.name = "piston_material",
       .unit = "–",
       .write = write_piston_material,
       .default_value = "`wall_material`",
       .allowed = "a declared material",
       .meaning = "Material of the piston."},
  };
  return keys;
}

void write_zone_name(const KeyWriter& writer, const SampleZoneSettings& zone) {
  writer.line("name", quote(zone.name));
}
void write_zone_diameter(const KeyWriter& writer, const SampleZoneSettings& zone) {
  if (zone.size_distribution.empty())
    writer.line("diameter_m", format_number(zone.diameter_m));
}
void write_size_distribution(const KeyWriter& writer, const SampleZoneSettings& zone) {
  if (zone.size_distribution.empty())
    return;
  std::string rows;
  for (const SizeBin& bin : zone.size_distribution) {
    if (!rows.empty())
      rows += ", ";
    rows += fmt::format("[{}, {}, {}]", format_number(bin.d_min_m), format_number(bin.d_max_m),
                        format_number(bin.mass_fraction));
  }
  writer.line("size_distribution", "[" + rows + "]");
}
void write_zone_material(const KeyWriter& writer, const SampleZoneSettings& zone) {
  writer.line("material", quote(zone.material));
}

// [[sample.zone]]. Its keys are read by read_sample_zone, not by read_keys:
// their ranges and defaults depend on the [sample] around them. The table
// gives their names, their docs and how they are written.
const std::vector<Key<SampleZoneSettings>>& zone_keys() {
  static const std::vector<Key<SampleZoneSettings>> keys = {
      {.name = "name",
       .unit = "–",
       .write = write_zone_name,
       .default_value = "`zone<N>` (N from 0)",
       .allowed = "non-empty; no commas, quotes or whitespace; unique",
       .meaning = "Used in reports."},
      {.name = "radius_min_m",
       .unit = "m",
       .field = &SampleZoneSettings::radius_min_m,
       .bounds = kNonNegative,
       .meaning = "Inner radius of the band."},
      {.name = "radius_max_m",
       .unit = "m",
       .field = &SampleZoneSettings::radius_max_m,
       .default_value = "*required*",
       .allowed = "> `radius_min_m`, <= `container_radius_m`",
       .meaning = "Outer radius of the band (the outermost zone's spheres also stay inside the "
                  "container)."},
      {.name = "depth_min_m",
       .unit = "m",
       .field = &SampleZoneSettings::depth_min_m,
       .bounds = kNonNegative,
       .meaning = "Top of the band, below the nominal top."},
      {.name = "depth_max_m",
       .unit = "m",
       .field = &SampleZoneSettings::depth_max_m,
       .default_value = "`height_m`",
       .allowed = "> `depth_min_m`, <= `height_m`",
       .meaning = "Bottom of the band."},
      {.name = "diameter_m",
       .unit = "m",
       .write = write_zone_diameter,
       .default_value = "*required* unless `size_distribution`",
       .allowed = "> 0; fits between `radius_min_m` and the container, and in `height_m`",
       .meaning = "Equal spheres."},
      {.name = "size_distribution",
       .unit = "[m, m, 1]",
       .write = write_size_distribution,
       .default_value = "none",
       .allowed = "≥ 1 row `[d_min_m, d_max_m, mass_fraction]`, 0 < d_min_m <= d_max_m, "
                  "fractions in (0, 1] summing to 1 (within 1e-6)",
       .meaning = "Mass fractions of diameter ranges, as in the paper's Table 1; diameters "
                  "uniform within a range. Give this or `diameter_m`, not both."},
      {.name = "material",
       .unit = "–",
       .write = write_zone_material,
       .default_value = "*required*",
       .allowed = "a declared material",
       .meaning = "The zone's particles."},
      {.name = "count",
       .unit = "1",
       .field = &SampleZoneSettings::count,
       .meaning = "Number of particles; `0` derives it from `solid_fraction_estimate`."},
      {.name = "ice_wt_pct",
       .unit = "wt%",
       .field = &SampleZoneSettings::ice_wt_pct,
       .bounds = {0.0, true, 100.0, false},
       .default_value = "`[sample] ice_wt_pct`",
       .meaning = "Ice content of the zone's particles."},
  };
  return keys;
}

SampleZoneSettings read_sample_zone(const Origins& origins, const toml::table& table,
                                    const std::string& path, const SampleSettings& sample,
                                    std::size_t index,
                                    const std::vector<MaterialSettings>& materials) {
  const TableReader reader(origins, table, path, key_names(zone_keys()));
  SampleZoneSettings zone;
  if (reader.find("name") != nullptr) {
    // Zone names appear in reports and CSV files, so they are kept simple too.
    zone.name = reader.required_string("name");
    const bool bad_char = std::any_of(zone.name.begin(), zone.name.end(), [](char c) {
      return c == ',' || c == '"' || std::isspace(static_cast<unsigned char>(c)) != 0;
    });
    if (zone.name.empty() || bad_char)
      fail(origins.where(*reader.find("name")), reader.key_path("name"),
           fmt::format("{} is not a zone name (non-empty, no commas, quotes or spaces)",
                       quote(zone.name)));
  } else {
    zone.name = fmt::format("zone{}", index);
  }

  // The band: centres between two radii and two depths below the nominal top.
  zone.radius_min_m = reader.number("radius_min_m", 0.0, kNonNegative);
  zone.radius_max_m = reader.required_number("radius_max_m", kPositive);
  if (!(zone.radius_max_m > zone.radius_min_m))
    fail(origins.where(*reader.find("radius_max_m")), reader.key_path("radius_max_m"),
         fmt::format("must be > radius_min_m ({})", zone.radius_min_m));
  if (zone.radius_max_m > sample.container_radius_m)
    fail(origins.where(*reader.find("radius_max_m")), reader.key_path("radius_max_m"),
         fmt::format("must be <= sample.container_radius_m ({})", sample.container_radius_m));
  zone.depth_min_m = reader.number("depth_min_m", 0.0, kNonNegative);
  zone.depth_max_m = reader.number("depth_max_m", sample.height_m, kPositive);
  const toml::node* depth_max = reader.find("depth_max_m");
  const std::string depth_where = depth_max ? origins.where(*depth_max) : reader.where();
  if (!(zone.depth_max_m > zone.depth_min_m))
    fail(depth_where, reader.key_path("depth_max_m"),
         fmt::format("must be > depth_min_m ({})", zone.depth_min_m));
  if (zone.depth_max_m > sample.height_m)
    fail(depth_where, reader.key_path("depth_max_m"),
         fmt::format("must be <= sample.height_m ({})", sample.height_m));

  // The sizes: one diameter or a distribution, not both.
  const toml::node* distribution = reader.find("size_distribution");
  if (distribution != nullptr) {
    if (reader.find("diameter_m") != nullptr)
      fail(origins.where(*distribution), reader.key_path("size_distribution"),
           "give diameter_m or size_distribution, not both");
    zone.size_distribution =
        read_size_distribution(origins, *distribution, reader.key_path("size_distribution"));
  } else {
    if (reader.find("diameter_m") == nullptr)
      fail(reader.where(), reader.key_path("diameter_m"),
           "missing (required unless size_distribution is given)");
    zone.diameter_m = reader.required_number("diameter_m", kPositive);
  }

  // Every sphere must fit: inside the container at the band's inner radius,
  // and below the nominal height.
  double largest = zone.diameter_m;
  for (const SizeBin& bin : zone.size_distribution)
    largest = std::max(largest, bin.d_max_m);
  const std::string size_key = distribution ? "size_distribution" : "diameter_m";
  const std::string size_where = origins.where(*reader.find(size_key));
  if (zone.radius_min_m + 0.5 * largest > sample.container_radius_m)
    fail(size_where, reader.key_path(size_key),
         fmt::format("a sphere of {} m does not fit between radius_min_m and the container",
                     largest));
  if (largest > sample.height_m)
    fail(size_where, reader.key_path(size_key),
         fmt::format("a sphere of {} m is taller than sample.height_m", largest));

  zone.material = read_material_reference(reader, "material", materials);
  zone.count = static_cast<int>(reader.integer("count", 0, 0, kIntMax));
  zone.ice_wt_pct = reader.number("ice_wt_pct", sample.ice_wt_pct, {0.0, true, 100.0, false});
  return zone;
}

CompactionSettings read_compaction(const Origins& origins, const toml::table& table,
                                   const std::string& path, const SampleSettings& sample,
                                   const std::vector<MaterialSettings>& materials) {
  const auto& keys = compaction_keys();
  const TableReader reader(origins, table, path, key_names(keys));
  CompactionSettings compaction;
  read_keys(reader, keys, compaction);
  compaction.piston_material = reader.find("piston_material") != nullptr
                                   ? read_material_reference(reader, "piston_material", materials)
                                   : sample.wall_material;
  return compaction;
}

// [sample]: `from = "SAMPLE.ckpt"` alone, or the description of a sample to prepare.
SampleSettings read_sample(const Origins& origins, const toml::table& table,
                           const std::filesystem::path& base_dir,
                           const std::vector<MaterialSettings>& materials) {
  static const toml::table kEmptyTable;
  SampleSettings sample;
  if (const toml::node* from = table.get("from")) {
    // A prepared sample: the checkpoint must exist (it is read when the
    // simulation is built, which checks it against the materials).
    const auto& keys = sample_from_keys();
    const TableReader reader(origins, table, "sample", key_names(keys), "with from");
    const std::string text = to_string(origins, *from, "sample.from");
    if (text.empty())
      fail(origins.where(*from), "sample.from", "must not be empty");
    std::error_code error;
    std::filesystem::path path = std::filesystem::path(text);
    if (path.is_relative())
      path = base_dir / path;
    path = std::filesystem::absolute(path, error).lexically_normal();
    if (error || !std::filesystem::is_regular_file(path, error))
      fail(origins.where(*from), "sample.from", fmt::format("file not found: {}", path.string()));
    sample.from = path;
    read_keys(reader, keys, sample);  // zone_ice_wt_pct
    return sample;
  }

  // `from` is absent here; it stays allowed so that the message for another
  // key names every key of a sample to prepare.
  const auto& keys = sample_keys();
  std::vector<std::string_view> allowed = key_names(keys);
  allowed.insert(allowed.begin(), "from");
  const TableReader reader(origins, table, "sample", allowed);
  read_keys(reader, keys, sample);
  sample.wall_material = read_material_reference(reader, "wall_material", materials);

  // [[sample.zone]]: at least one, names unique, bands disjoint.
  const std::vector<const toml::table*> zones = reader.array_of_tables("zone");
  if (zones.empty())
    fail(reader.where(), "sample.zone", "at least one [[sample.zone]] is required");
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const std::string path = fmt::format("sample.zone[{}]", i);
    SampleZoneSettings zone = read_sample_zone(origins, *zones[i], path, sample, i, materials);
    for (std::size_t j = 0; j < sample.zones.size(); ++j) {
      const SampleZoneSettings& other = sample.zones[j];
      if (other.name == zone.name)
        fail(origins.where(*zones[i]), path + ".name",
             fmt::format("duplicate zone name {} (also sample.zone[{}])", quote(zone.name), j));
      const bool radii_overlap =
          zone.radius_min_m < other.radius_max_m && other.radius_min_m < zone.radius_max_m;
      const bool depths_overlap =
          zone.depth_min_m < other.depth_max_m && other.depth_min_m < zone.depth_max_m;
      if (radii_overlap && depths_overlap)
        fail(origins.where(*zones[i]), path,
             fmt::format("overlaps sample.zone[{}] ({}): zones must be disjoint bands", j,
                         quote(other.name)));
    }
    sample.zones.push_back(std::move(zone));
  }

  const toml::table* compaction = reader.subtable("compaction");
  sample.compaction = read_compaction(origins, compaction ? *compaction : kEmptyTable,
                                      "sample.compaction", sample, materials);
  return sample;
}

// A rod temperature: a constant (`constant_key`, degrees C) or a profile
// (`profile_key` = [[height_m, temperature_c], ...]), returned in K.
// A rod temperature given as a constant (°C) or as a profile against height:
// read, and written back in the form it was given.
TemperatureProfile read_rod_temperature(const TableReader& reader, std::string_view constant_key,
                                        std::string_view profile_key, double default_c) {
  TemperatureProfile profile;
  if (const toml::node* rows = reader.find(profile_key)) {
    if (reader.find(constant_key) != nullptr)
      fail(reader.origins().where(*rows), reader.key_path(profile_key),
           fmt::format("give {} or {}, not both", constant_key, profile_key));
    for (const auto& [height, temperature_k] :
         read_temperature_profile(reader.origins(), *rows, reader.key_path(profile_key)))
      profile.points.push_back({height, temperature_k});
  } else {
    profile.points.push_back(
        {0.0, celsius_to_kelvin(reader.number(constant_key, default_c, kAboveAbsoluteZero))});
  }
  return profile;
}

std::string format_profile(const TemperatureProfile& profile) {
  std::string rows;
  for (const TemperatureProfile::Point& point : profile.points) {
    if (!rows.empty())
      rows += ", ";
    rows += format_vec2(point.height_m, kelvin_to_celsius(point.temperature_k));
  }
  return "[" + rows + "]";
}

void write_rod_temperature(const KeyWriter& writer, std::string_view constant_key,
                           std::string_view profile_key, const TemperatureProfile& profile) {
  if (profile.points.size() == 1)
    writer.line(constant_key, format_number(kelvin_to_celsius(profile.points[0].temperature_k)));
  else
    writer.line(profile_key, format_profile(profile));
}

void read_ambient(const TableReader& reader, ToolRodSettings& rod) {
  rod.ambient_temperature =
      read_rod_temperature(reader, "ambient_temperature_c", "ambient_profile", 20.0);
}
void write_ambient(const KeyWriter& writer, const ToolRodSettings& rod) {
  write_rod_temperature(writer, "ambient_temperature_c", "ambient_profile",
                        rod.ambient_temperature);
}
void read_initial(const TableReader& reader, ToolRodSettings& rod) {
  rod.initial_temperature =
      read_rod_temperature(reader, "initial_temperature_c", "initial_profile", 20.0);
}
void write_initial(const KeyWriter& writer, const ToolRodSettings& rod) {
  write_rod_temperature(writer, "initial_temperature_c", "initial_profile",
                        rod.initial_temperature);
}

// Within half the outer diameter, read before it.
void read_wall_thickness(const TableReader& reader, ToolRodSettings& rod) {
  rod.wall_thickness_m = reader.number("wall_thickness_m", rod.wall_thickness_m,
                                       {0.0, false, 0.5 * rod.outer_diameter_m, true});
}

void read_environment(const TableReader& reader, ToolRodSettings& rod) {
  if (reader.find("environment") != nullptr)
    rod.environment =
        reader.required_choice("environment", {"convection", "radiation"}) == "radiation"
            ? RodEnvironment::kRadiation
            : RodEnvironment::kConvection;
}
void write_environment(const KeyWriter& writer, const ToolRodSettings& rod) {
  writer.line("environment",
              quote(rod.environment == RodEnvironment::kRadiation ? "radiation" : "convection"));
}

// [tool.rod]: the drill string's 1-D heat model.
const std::vector<Key<ToolRodSettings>>& rod_keys() {
  static const std::vector<Key<ToolRodSettings>> keys = {
      {.name = "element_count",
       .unit = "1",
       .field = &ToolRodSettings::element_count,
       .integers = {.min = 1, .max = 1000000},
       .meaning = "Elements of the 1-D rod (paper sec. 4.1: 200)."},
      {.name = "element_length_m",
       .unit = "m",
       .field = &ToolRodSettings::element_length_m,
       .bounds = kPositive,
       .meaning = "Element length (paper sec. 4.1: 5 mm)."},
      {.name = "outer_diameter_m",
       .unit = "m",
       .field = &ToolRodSettings::outer_diameter_m,
       .bounds = kPositive,
       .meaning = "Sets the exchange area π D L; the default is the envelope (paper sec. 3)."},
      {.name = "wall_thickness_m",
       .unit = "m",
       .field = &ToolRodSettings::wall_thickness_m,
       .read = read_wall_thickness,
       .allowed = "(0, D/2]",
       .meaning = "Pipe wall; sets the conducting section (paper: 2–3 mm)."},
      {.name = "conductivity_w_mk",
       .unit = "W/(m·K)",
       .field = &ToolRodSettings::conductivity_w_mk,
       .bounds = kPositive,
       .meaning = "Tool steel (paper Table 3)."},
      {.name = "heat_capacity_j_kgk",
       .unit = "J/(kg·K)",
       .field = &ToolRodSettings::heat_capacity_j_kgk,
       .bounds = kPositive,
       .meaning = "Specific heat of the tool steel (paper Table 3)."},
      {.name = "density_kg_m3",
       .unit = "kg/m³",
       .field = &ToolRodSettings::density_kg_m3,
       .bounds = kPositive,
       .meaning = "Density of the tool steel (paper Table 3)."},
      {.name = "environment",
       .unit = "–",
       .read = read_environment,
       .write = write_environment,
       .default_value = "`\"convection\"`",
       .allowed = "`\"convection\"`, `\"radiation\"`",
       .meaning = "In air, h (T_amb − T); in vacuum, ε σ (T_amb⁴ − T⁴)."},
      {.name = "convection_w_m2k",
       .unit = "W/(m²·K)",
       .field = &ToolRodSettings::convection_w_m2k,
       .bounds = kNonNegative,
       .meaning = "h (DESIGN.md 1.3)."},
      {.name = "emissivity",
       .unit = "1",
       .field = &ToolRodSettings::emissivity,
       .bounds = {0.0, true, 1.0, true},
       .meaning = "ε (paper sec. 5.1)."},
      {.name = "ambient_temperature_c",
       .unit = "°C",
       .read = read_ambient,
       .write = write_ambient,
       .default_value = "`20.0`",
       .allowed = "> -273.15",
       .meaning = "Uniform ambient temperature."},
      {.name = "ambient_profile",
       .unit = "[m, °C]",
       .default_value = "none",
       .allowed = ">= 2 rows, heights ascending",
       .meaning = "Ambient temperature against world height z, linear, held beyond its ends. "
                  "Not with `ambient_temperature_c`."},
      {.name = "initial_temperature_c",
       .unit = "°C",
       .read = read_initial,
       .write = write_initial,
       .default_value = "`20.0`",
       .allowed = "> -273.15",
       .meaning = "Uniform initial tool temperature."},
      {.name = "initial_profile",
       .unit = "[m, °C]",
       .default_value = "none",
       .allowed = "as `ambient_profile`",
       .meaning = "Initial tool temperature against world height at the start pose."},
  };
  return keys;
}

ToolRodSettings read_rod(const Origins& origins, const toml::table& table) {
  const auto& keys = rod_keys();
  const TableReader reader(origins, table, "tool.rod", key_names(keys));
  ToolRodSettings rod;
  read_keys(reader, keys, rod);
  return rod;
}

// [tool.auger]: the built-in mesh (docs/tool.md, "The built-in auger").
const std::vector<Key<AugerSettings>>& auger_keys() {
  static const std::vector<Key<AugerSettings>> keys = {
      {.name = "envelope_diameter_m",
       .unit = "m",
       .field = &AugerSettings::envelope_diameter_m,
       .bounds = kPositive,
       .meaning = "Outer diameter of the flights and the bit (paper: 20 mm)."},
      {.name = "pipe_outer_diameter_m",
       .unit = "m",
       .field = &AugerSettings::pipe_outer_diameter_m,
       .bounds = kPositive,
       .meaning = "Pipe outer diameter."},
      {.name = "pipe_inner_diameter_m",
       .unit = "m",
       .field = &AugerSettings::pipe_inner_diameter_m,
       .bounds = kPositive,
       .meaning = "The bore; the default wall is 2 mm (paper: 2–3 mm)."},
      {.name = "flight_starts",
       .unit = "1",
       .field = &AugerSettings::flight_starts,
       .integers = {.min = 1, .max = 64},
       .meaning = "Number of helices (1: single start; 2: two flights half a turn apart)."},
      {.name = "flight_pitch_m",
       .unit = "m",
       .field = &AugerSettings::flight_pitch_m,
       .bounds = kPositive,
       .meaning = "Axial distance between neighbouring flights; one flight advances starts × "
                  "pitch per turn."},
      {.name = "flight_thickness_m",
       .unit = "m",
       .field = &AugerSettings::flight_thickness_m,
       .bounds = kPositive,
       .meaning = "Axial thickness of a flight."},
      {.name = "flight_length_m",
       .unit = "m",
       .field = &AugerSettings::flight_length_m,
       .bounds = kPositive,
       .meaning = "Axial extent of the flights from the bit's top face."},
      {.name = "sampling_length_m",
       .unit = "m",
       .field = &AugerSettings::sampling_length_m,
       .bounds = kPositive,
       .meaning = "The flights nearest the bit that hold the sample (paper: 33.5 mm): the "
                  "sampled region (DESIGN.md 1.7); not meshed differently."},
      {.name = "meshed_length_m",
       .unit = "m",
       .field = &AugerSettings::meshed_length_m,
       .bounds = kPositive,
       .meaning = "Tip to the top of the mesh (paper: about 150 mm shown)."},
      {.name = "bit_length_m",
       .unit = "m",
       .field = &AugerSettings::bit_length_m,
       .bounds = kPositive,
       .meaning = "The bit: a solid cylinder of the envelope diameter."},
      {.name = "tooth_count",
       .unit = "1",
       .field = &AugerSettings::tooth_count,
       .integers = {.min = 0, .max = 64},
       .meaning = "Cutting teeth below the bit (0: the bit's face is the tip)."},
      {.name = "tooth_height_m",
       .unit = "m",
       .field = &AugerSettings::tooth_height_m,
       .bounds = kPositive,
       .meaning = "Height of the teeth; their cutting edges are the tip, z = 0."},
      {.name = "tooth_width_m",
       .unit = "m",
       .field = &AugerSettings::tooth_width_m,
       .bounds = kPositive,
       .meaning = "Tangential width of a tooth at the bit."},
      {.name = "tooth_inner_radius_m",
       .unit = "m",
       .field = &AugerSettings::tooth_inner_radius_m,
       .bounds = kPositive,
       .meaning = "The teeth run radially from here to the envelope."},
      {.name = "segments_per_turn",
       .unit = "1",
       .field = &AugerSettings::segments_per_turn,
       .integers = {.min = 8, .max = 4096},
       .meaning = "Facets per turn of every circle; axial rings as far apart as a pipe facet "
                  "is wide."},
  };
  return keys;
}

// Cross checks (pipe inside the envelope, pitch above the flight thickness,
// teeth that fit) by validate(AugerSettings).
AugerSettings read_auger(const Origins& origins, const toml::table& table) {
  const auto& keys = auger_keys();
  const TableReader reader(origins, table, "tool.auger", key_names(keys));
  AugerSettings auger;
  read_keys(reader, keys, auger);
  try {
    validate(auger);
  } catch (const MeshError& error) {
    std::string_view what = error.what();  // "auger: flight_pitch_m (...) must ..."
    if (what.starts_with("auger: "))
      what.remove_prefix(7);
    fail(reader.where(), "tool.auger", std::string(what));
  }
  return auger;
}

// The [drilling] keys in the paper's units, and those that come in pairs.
void read_feed(const TableReader& reader, ToolSettings& tool) {
  tool.drive.feed_m_s = mm_min_to_m_s(reader.number("feed_mm_min", 50.0, kPositive));
}
void write_feed(const KeyWriter& writer, const ToolSettings& tool) {
  const double feed_m_s = tool.drive.feed_m_s;
  writer.line("feed_mm_min", format_number(file_value(feed_m_s, feed_m_s * 6e4, mm_min_to_m_s)));
}

void read_start_tip_height(const TableReader& reader, ToolSettings& tool) {
  if (reader.find("start_tip_height_m") != nullptr) {
    tool.start_tip_height_given = true;
    tool.drive.start_tip_height_m = reader.number("start_tip_height_m", 0.0, kAnyNumber);
  }
}
void write_start_tip_height(const KeyWriter& writer, const ToolSettings& tool) {
  if (tool.start_tip_height_given)
    writer.line("start_tip_height_m", format_number(tool.drive.start_tip_height_m));
}

void read_depth(const TableReader& reader, ToolSettings& tool) {
  if (reader.find("final_tip_height_m") == nullptr)  // else read_final_tip_height
    tool.drive.final_depth_m = mm_to_m(reader.number("depth_mm", 100.0, kNonNegative));
}
void write_depth(const KeyWriter& writer, const ToolSettings& tool) {
  const double depth_m = tool.drive.final_depth_m;
  if (!tool.drive.final_tip_height_m)
    writer.line("depth_mm", format_number(file_value(depth_m, depth_m * 1e3, mm_to_m)));
}

void read_final_tip_height(const TableReader& reader, ToolSettings& tool) {
  const toml::node* final_tip = reader.find("final_tip_height_m");
  if (final_tip == nullptr)
    return;
  const std::string where = reader.origins().where(*final_tip);
  if (reader.find("depth_mm") != nullptr)
    fail(where, "drilling.final_tip_height_m", "give depth_mm or final_tip_height_m, not both");
  DrillingSettings& drive = tool.drive;
  drive.final_tip_height_m = reader.number("final_tip_height_m", 0.0, kAnyNumber);
  if (tool.start_tip_height_given && *drive.final_tip_height_m > drive.start_tip_height_m)
    fail(where, "drilling.final_tip_height_m",
         fmt::format("must not be above start_tip_height_m ({})", drive.start_tip_height_m));
}
void write_final_tip_height(const KeyWriter& writer, const ToolSettings& tool) {
  if (tool.drive.final_tip_height_m)
    writer.line("final_tip_height_m", format_number(*tool.drive.final_tip_height_m));
}

void read_axis(const TableReader& reader, ToolSettings& tool) {
  DrillingSettings& drive = tool.drive;
  const std::array<double, 2> axis = reader.vec2("axis_m", {drive.axis_x_m, drive.axis_y_m});
  drive.axis_x_m = axis[0];
  drive.axis_y_m = axis[1];
}
void write_axis(const KeyWriter& writer, const ToolSettings& tool) {
  writer.line("axis_m", format_vec2(tool.drive.axis_x_m, tool.drive.axis_y_m));
}

// The torque of the heat source: the DEM's, a constant or a history
// (torque_csv: read_drilling, which knows the scenario's folder).
void read_torque(const TableReader& reader, ToolSettings& tool) {
  if (reader.find("torque_nm") != nullptr) {
    tool.drive.torque_source = TorqueSource::kConstant;
    tool.drive.prescribed_torque_nm = reader.number("torque_nm", 0.0, kAnyNumber);
  }
}
void write_torque(const KeyWriter& writer, const ToolSettings& tool) {
  if (tool.drive.torque_source == TorqueSource::kConstant)
    writer.line("torque_nm", format_number(tool.drive.prescribed_torque_nm));
}
void write_torque_csv(const KeyWriter& writer, const ToolSettings& tool) {
  if (tool.drive.torque_source == TorqueSource::kTimeSeries)
    writer.line("torque_csv", quote(tool.torque_csv.string()));
}

// [drilling]: into tool.drive (SI) and the tool's start and stop.
const std::vector<Key<ToolSettings>>& drilling_keys() {
  static const std::vector<Key<ToolSettings>> keys = {
      {.name = "rotation_rpm",
       .unit = "rpm",
       .field = +[](ToolSettings& tool) -> double& { return tool.drive.rotation_rpm; },
       .bounds = kNonNegative,
       .meaning = "Paper Table 3."},
      {.name = "clockwise_seen_from_above",
       .unit = "–",
       .field = +[](ToolSettings& tool) -> bool& { return tool.drive.clockwise_seen_from_above; },
       .meaning = "The sense that makes the built-in flights convey the soil up."},
      {.name = "feed_mm_min",
       .unit = "mm/min",
       .read = read_feed,
       .write = write_feed,
       .default_value = "`50.0`",
       .allowed = "> 0",
       .meaning = "Feed rate (paper Table 2: 50, 98.4, 58.3, 25.0)."},
      {.name = "start_tip_height_m",
       .unit = "m",
       .read = read_start_tip_height,
       .write = write_start_tip_height,
       .default_value = "none",
       .allowed = "a number",
       .meaning = "World height of the tip at the start. Omitted: `start_clearance_m` above the "
                  "highest particle within the tool's radius plus `surface_margin_m` of the "
                  "axis."},
      {.name = "start_clearance_m",
       .unit = "m",
       .field = &ToolSettings::start_clearance_m,
       .bounds = kNonNegative,
       .meaning = "See `start_tip_height_m`."},
      {.name = "depth_mm",
       .unit = "mm",
       .read = read_depth,
       .write = write_depth,
       .default_value = "`100.0`",
       .allowed = ">= 0",
       .meaning = "How far the tip feeds below its start."},
      {.name = "final_tip_height_m",
       .unit = "m",
       .read = read_final_tip_height,
       .write = write_final_tip_height,
       .default_value = "none",
       .allowed = "not above the start",
       .meaning = "Where the feed stops, as a world height, instead of `depth_mm`."},
      {.name = "keep_going_s",
       .unit = "s",
       .field = +[](ToolSettings& tool) -> double& { return tool.drive.keep_going_s; },
       .bounds = kNonNegative,
       .meaning = "Turning on at the final depth after the feed stops."},
      {.name = "axis_m",
       .unit = "m",
       .read = read_axis,
       .write = write_axis,
       .default_value = "`[0.0, 0.0]`",
       .allowed = "2 numbers",
       .meaning = "Where the tool axis crosses the xy plane."},
      {.name = "torque_nm",
       .unit = "N·m",
       .read = read_torque,
       .write = write_torque,
       .default_value = "none",
       .allowed = "a number",
       .meaning = "A prescribed drilling torque for the heat source P = M ω. Omitted (and no "
                  "`torque_csv`): M is the DEM reaction torque."},
      {.name = "torque_csv",
       .unit = "–",
       .write = write_torque_csv,
       .default_value = "none",
       .allowed = "a file with `time_s,torque_nm`",
       .meaning = "A prescribed torque history (run time s, N·m), times strictly increasing, "
                  "linear between rows, held beyond its ends. Not with `torque_nm`."},
      {.name = "surface_margin_m",
       .unit = "m",
       .field = +[](ToolSettings& tool) -> double& { return tool.drive.surface_margin_m; },
       .bounds = kNonNegative,
       .meaning = "The buried rule's reach beyond the tool radius (docs/tool.md)."},
      {.name = "stop_at_s",
       .unit = "s",
       .field = &ToolSettings::stop_at_s,
       .bounds = kNonNegative,
       .meaning = "Stop the run at this run time (at the next heat update), with a checkpoint "
                  "there (`cryodrill resume --stop-at-s T` runs it on to `T`). `0`: at the end "
                  "of the drilling."},
      {.name = "domain_below_bit_m",
       .unit = "m",
       .field = +[](ToolSettings& tool) -> double& { return tool.drive.domain_below_tip_m; },
       .bounds = kNonNegative,
       .meaning = "The dynamic computational domain (paper sec. 4.1: 15 mm): only particles "
                  "above the plane this far below the tip move; those below are frozen (they "
                  "still conduct heat, docs/model.md). The plane follows the tip. `0`: off."},
  };
  return keys;
}

// [drilling], with the prescribed torque history read from its CSV file.
void read_drilling(const Origins& origins, const toml::table& table,
                   const std::filesystem::path& base_dir, ToolSettings& tool) {
  const auto& keys = drilling_keys();
  const TableReader reader(origins, table, "drilling", key_names(keys));
  read_keys(reader, keys, tool);

  const toml::node* csv = reader.find("torque_csv");
  if (csv == nullptr)
    return;
  if (reader.find("torque_nm") != nullptr)
    fail(origins.where(*csv), "drilling.torque_csv", "give torque_nm or torque_csv, not both");
  DrillingSettings& d = tool.drive;
  d.torque_source = TorqueSource::kTimeSeries;
  tool.torque_csv = (base_dir / to_string(origins, *csv, "drilling.torque_csv")).lexically_normal();
  try {
    const NumericCsv series = read_numeric_csv(tool.torque_csv);
    const std::vector<double> times = series.values("time_s");
    const std::vector<double> torques = series.values("torque_nm");
    if (times.empty())
      throw CsvError(
          fmt::format("{}: no rows (expected time_s,torque_nm)", tool.torque_csv.string()));
    for (std::size_t r = 0; r < times.size(); ++r) {
      if (r > 0 && !(times[r] > times[r - 1]))
        throw CsvError(fmt::format("{}:{}: time_s must increase strictly", tool.torque_csv.string(),
                                   series.lines[r]));
      d.torque_series.push_back({times[r], torques[r]});
    }
  } catch (const CsvError& error) {
    fail(origins.where(*csv), "drilling.torque_csv", error.what());
  }
}

void write_tool_material(const KeyWriter& writer, const ToolSettings& tool) {
  writer.line("material", quote(tool.material));
}
void write_stl(const KeyWriter& writer, const ToolSettings& tool) {
  if (!tool.stl.empty())
    writer.line("stl", quote(tool.stl.string()));
}
void write_measurement_elements(const KeyWriter& writer, const ToolSettings& tool) {
  std::string elements;
  for (const std::size_t e : tool.drive.measurement_elements)
    elements += fmt::format("{}{}", elements.empty() ? "" : ", ", e + 1);
  writer.line("measurement_elements", "[" + elements + "]");
}

// [tool]; read_tool reads the keys that need the materials, the scenario's
// folder or the rod.
const std::vector<Key<ToolSettings>>& tool_keys() {
  static const std::vector<Key<ToolSettings>> keys = {
      {.name = "material",
       .unit = "–",
       .write = write_tool_material,
       .default_value = "*required*",
       .allowed = "a declared material",
       .meaning = "Contact material of the mesh (Hertz–Mindlin and eq. 2 against the "
                  "particles). Every particle material needs an `[[interaction]]` with it."},
      {.name = "stl",
       .unit = "–",
       .write = write_stl,
       .default_value = "none",
       .allowed = "an existing, closed STL",
       .meaning = "An STL mesh (ASCII or binary) in the tool's frame: axis +z, tip at z = 0. "
                  "Read and checked at load (and so by `cryodrill check`): a damaged file, one "
                  "with no triangle, or an open mesh (an edge without a triangle on each side) "
                  "is refused. Omitted: the built-in auger of `[tool.auger]`. Not together with "
                  "`[tool.auger]`."},
      {.name = "stl_scale_m",
       .unit = "m",
       .field = &ToolSettings::stl_scale_m,
       .bounds = kPositive,
       .meaning = "m per STL unit (`1.0e-3` for a file in mm)."},
      {.name = "auger",
       .unit = "table",
       .default_value = "the built-in auger",
       .allowed = "see below",
       .meaning = "The built-in auger: `[tool.auger]`."},
      {.name = "rod",
       .unit = "table",
       .default_value = "the paper's rod",
       .allowed = "see below",
       .meaning = "The drill string's heat model: `[tool.rod]`."},
      {.name = "measurement_elements",
       .unit = "1",
       .write = write_measurement_elements,
       .default_value = "`[2, 6, 14, 21]`",
       .allowed = "integers in [1, element_count]",
       .meaning = "The rod elements recorded in `tool_thermal.csv` (`tmp_e2_c`, ...), counted "
                  "from 1 at the bit as the paper does: its TMPs."},
  };
  return keys;
}

// [ice]: every key optional; the sublimation model's keys are IceSettings::model's.
const std::vector<Key<IceSettings>>& ice_keys() {
  static const std::vector<Key<IceSettings>> keys = {
      {.name = "ice_wt_pct",
       .unit = "% of the particle's mass",
       .field = &IceSettings::ice_wt_pct,
       .bounds = {0.0, true, 100.0, false},
       .meaning = "Ice content of particles from `[particles]`."},
      {.name = "coefficient",
       .unit = "1",
       .field = +[](IceSettings& ice) -> double& { return ice.model.coefficient; },
       .bounds = {0.0, false, 1.0, true},
       .meaning = "Sublimation coefficient α of the Hertz–Knudsen flux."},
      {.name = "exposed_area_per_volume_m2_m3",
       .unit = "m²/m³",
       .field =
           +[](IceSettings& ice) -> double& { return ice.model.exposed_area_per_volume_m2_m3; },
       .bounds = kNonNegative,
       .meaning = "Effective exposed ice area per particle volume (the pores' diffusion "
                  "barrier), fitted to the paper's -100 °C figure."},
      {.name = "ice_density_kg_m3",
       .unit = "kg/m³",
       .field = +[](IceSettings& ice) -> double& { return ice.model.ice_density_kg_m3; },
       .bounds = kPositive,
       .meaning = "For wt% ↔ vol%."},
      {.name = "grain_density_kg_m3",
       .unit = "kg/m³",
       .field = +[](IceSettings& ice) -> double& { return ice.model.grain_density_kg_m3; },
       .bounds = kPositive,
       .meaning = "For wt% ↔ vol%."},
      {.name = "verdict_threshold_pct",
       .unit = "% of the ice",
       .field = &IceSettings::verdict_threshold_pct,
       .bounds = {0.0, false, 100.0, true},
       .meaning = "summary.json's verdict: the ice survives while the sample and its worst "
                  "particle lose no more than this."},
  };
  return keys;
}

IceSettings read_ice(const Origins& origins, const toml::table& table) {
  const auto& keys = ice_keys();
  const TableReader reader(origins, table, "ice", key_names(keys));
  IceSettings ice;
  read_keys(reader, keys, ice);
  try {
    validate(ice.model);
  } catch (const std::invalid_argument& error) {
    fail(reader.where(), "ice", error.what());
  }
  return ice;
}

// [tool] and [drilling], which come together.
ToolSettings read_tool(const Origins& origins, const toml::table& table,
                       const toml::table* drilling, const std::filesystem::path& base_dir,
                       const std::vector<MaterialSettings>& materials,
                       const OutputSettings& output) {
  static const toml::table kEmptyTable;
  const auto& keys = tool_keys();
  const TableReader reader(origins, table, "tool", key_names(keys));
  if (drilling == nullptr)
    fail(reader.where(), "drilling", "a [tool] needs a [drilling] table (how it is driven)");
  ToolSettings tool;
  tool.material = read_material_reference(reader, "material", materials);
  if (const toml::node* stl = reader.find("stl")) {
    if (reader.find("auger") != nullptr)
      fail(origins.where(*stl), "tool.stl", "give stl or [tool.auger], not both");
    tool.stl = (base_dir / to_string(origins, *stl, "tool.stl")).lexically_normal();
    std::error_code error;
    if (!std::filesystem::is_regular_file(tool.stl, error))
      fail(origins.where(*stl), "tool.stl", fmt::format("file not found: {}", tool.stl.string()));
  }
  read_keys(reader, keys, tool);  // stl_scale_m
  // The mesh is read here, as the particle CSV is, so that a damaged or open
  // one is refused at load (and by `cryodrill check`) with the key.
  if (const toml::node* stl = reader.find("stl")) {
    try {
      StlReadOptions options;
      options.scale = tool.stl_scale_m;
      require_tool_surface(read_stl(tool.stl, options), tool.stl);
    } catch (const MeshError& error) {
      fail(origins.where(*stl), "tool.stl", error.what());
    }
  }
  const toml::table* auger = reader.subtable("auger");
  tool.auger = read_auger(origins, auger ? *auger : kEmptyTable);
  const toml::table* rod = reader.subtable("rod");
  tool.drive.rod = read_rod(origins, rod ? *rod : kEmptyTable);

  // Measurement points: 1-based element numbers, as the paper and the CSV
  // columns (tmp_e2_c) count them; stored 0-based.
  tool.drive.measurement_elements.clear();
  if (const toml::node* node = reader.find("measurement_elements")) {
    const toml::array* elements = node->as_array();
    if (elements == nullptr || elements->empty())
      fail(origins.where(*node), "tool.measurement_elements",
           "expected a non-empty array of element numbers (1 = the bit)");
    for (std::size_t i = 0; i < elements->size(); ++i) {
      const std::int64_t element =
          to_integer(origins, (*elements)[i], fmt::format("tool.measurement_elements[{}]", i), 1,
                     tool.drive.rod.element_count);
      tool.drive.measurement_elements.push_back(static_cast<std::size_t>(element - 1));
    }
  } else {
    for (const std::size_t e : kPaperMeasurementElements)
      if (e < static_cast<std::size_t>(tool.drive.rod.element_count))
        tool.drive.measurement_elements.push_back(e);
  }

  read_drilling(origins, *drilling, base_dir, tool);
  tool.drive.output_interval_s = output.timeseries_every_s;
  tool.drive.element_interval_s = output.snapshot_every_s;

  // The remaining cross checks; before the run is built, an omitted start
  // height stands in as one above the final height.
  DrillingSettings check = tool.drive;
  if (!tool.start_tip_height_given)
    check.start_tip_height_m = check.final_tip_height_m.value_or(0.0) + 1.0;
  try {
    validate(check);
  } catch (const std::exception& error) {
    fail(origins.where(*drilling), "drilling", error.what());
  }
  return tool;
}

// Two particles of a CSV may overlap by at most this fraction of the smaller
// radius: a settled bed's contacts overlap by well under 1 % (a test lattice
// by 10 %), Hertz contact holds for small overlaps only, and two particles at
// one centre have no contact normal (the first step made them NaN).
constexpr double kMaxCsvOverlapFraction = 0.5;

// Bounds of a CSV particle, beyond which no bed lies and which would overflow
// the neighbour grid or the first step (1e300 did): coordinates (m, each
// axis), the radius (m), each velocity component (m/s: the run's own limit of
// a stable flow, sim/run.cpp) and each angular velocity component (rad/s).
constexpr double kMaxCsvCoordinateM = 1.0e3;
constexpr double kMaxCsvRadiusM = 1.0;
constexpr double kMaxCsvSpeedMS = 50.0;
constexpr double kMaxCsvSpinRadS = 1.0e6;

// "" if `row` is within the bounds above, else "<column>: <problem>".
std::string csv_row_problem(const ParticleRow& row) {
  const auto check = [](const Vec3& v, const std::array<const char*, 3>& columns, double bound,
                        const char* unit) -> std::string {
    const double values[3] = {v.x, v.y, v.z};
    for (int a = 0; a < 3; ++a)
      if (std::abs(values[a]) > bound)
        return fmt::format("{}: {} {} is beyond {} {}", columns[a], values[a], unit, bound, unit);
    return "";
  };
  if (std::string p = check(row.position_m, {"x_m", "y_m", "z_m"}, kMaxCsvCoordinateM, "m");
      !p.empty())
    return p + " of the origin";
  if (row.radius_m > kMaxCsvRadiusM)
    return fmt::format("radius_m: {} m is above {} m", row.radius_m, kMaxCsvRadiusM);
  if (std::string p =
          check(row.velocity_m_s, {"vx_m_s", "vy_m_s", "vz_m_s"}, kMaxCsvSpeedMS, "m/s");
      !p.empty())
    return p + " (a run stops as unstable above it)";
  return check(row.angular_velocity_rad_s, {"wx_rad_s", "wy_rad_s", "wz_rad_s"}, kMaxCsvSpinRadS,
               "rad/s");
}

// The first pair of rows that overlap by more than kMaxCsvOverlapFraction,
// found on a grid of cells twice the largest radius wide.
std::optional<std::pair<std::size_t, std::size_t>> overlapping_rows(
    const std::vector<ParticleRow>& rows) {
  double max_radius = 0.0;
  for (const ParticleRow& row : rows)
    max_radius = std::max(max_radius, row.radius_m);
  // Coordinates are within kMaxCsvCoordinateM, so cell indices fit.
  const double cell = std::max(2.0 * max_radius, 1e-6);
  using Cell = std::array<std::int64_t, 3>;
  const auto cell_of = [&](const Vec3& x) {
    return Cell{static_cast<std::int64_t>(std::floor(x.x / cell)),
                static_cast<std::int64_t>(std::floor(x.y / cell)),
                static_cast<std::int64_t>(std::floor(x.z / cell))};
  };
  std::map<Cell, std::vector<std::size_t>> cells;
  for (std::size_t i = 0; i < rows.size(); ++i)
    cells[cell_of(rows[i].position_m)].push_back(i);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Cell c = cell_of(rows[i].position_m);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto found = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (found == cells.end())
            continue;
          for (const std::size_t j : found->second) {
            if (j <= i)
              continue;
            const double overlap =
                rows[i].radius_m + rows[j].radius_m - norm(rows[i].position_m - rows[j].position_m);
            if (overlap > kMaxCsvOverlapFraction * std::min(rows[i].radius_m, rows[j].radius_m))
              return std::pair{i, j};
          }
        }
  }
  return std::nullopt;
}

// The materials of a CSV's particles, in order of first appearance. The file
// is read whole, so a bad row is refused here, at load, with its file:line
// (and the scenario's csv key); so is a material no [[material]] declares,
// and two particles that overlap by more than kMaxCsvOverlapFraction.
std::vector<std::string> csv_materials(const Scenario& scenario, const Place& particle_place) {
  std::vector<ParticleRow> rows;
  try {
    rows = read_particle_csv(scenario.particles.csv);
  } catch (const CsvError& error) {
    fail(particle_place.where, particle_place.path, error.what());
  }
  for (const ParticleRow& row : rows)
    if (const std::string problem = csv_row_problem(row); !problem.empty())
      fail(particle_place.where, particle_place.path,
           fmt::format("{}:{}: {}", scenario.particles.csv.string(), row.line, problem));
  if (const auto pair = overlapping_rows(rows)) {
    const ParticleRow& a = rows[pair->first];
    const ParticleRow& b = rows[pair->second];
    const double distance = norm(a.position_m - b.position_m);
    fail(
        particle_place.where, particle_place.path,
        fmt::format("{}:{}: the particles of lines {} and {} overlap by {:.3g} % of the smaller "
                    "radius (centres {:.6g} m apart, radii {:.6g} and {:.6g} m); at most {} % is "
                    "allowed (a duplicated or misplaced row?)",
                    scenario.particles.csv.string(), b.line, a.line, b.line,
                    100.0 * (a.radius_m + b.radius_m - distance) / std::min(a.radius_m, b.radius_m),
                    distance, a.radius_m, b.radius_m, 100.0 * kMaxCsvOverlapFraction));
  }
  std::vector<std::string> materials;
  for (const ParticleRow& row : rows) {
    if (std::find(materials.begin(), materials.end(), row.material) != materials.end())
      continue;
    const bool declared = std::any_of(
        scenario.materials.begin(), scenario.materials.end(),
        [&](const MaterialSettings& material) { return material.name == row.material; });
    if (!declared)
      fail(particle_place.where, particle_place.path,
           fmt::format("{}:{}: material: {} is not declared in [[material]]",
                       scenario.particles.csv.string(), row.line, quote(row.material)));
    materials.push_back(row.material);
  }
  if (materials.empty())
    fail(particle_place.where, particle_place.path,
         fmt::format("{}: no particles (only a header)", scenario.particles.csv.string()));
  return materials;
}

// Every pair of materials that can touch needs an [[interaction]]: the
// particles' materials (generate.material, or those the CSV holds) with each
// other, with every wall's and with the tool's.
void check_touching_pairs(const Scenario& scenario, const Place& particle_place,
                          const std::vector<Place>& wall_places, const Place& tool_place) {
  std::set<std::pair<std::string, std::string>> declared;
  for (const InteractionSettings& interaction : scenario.interactions) {
    declared.insert(std::minmax(interaction.material_a, interaction.material_b));
  }
  const auto has = [&](const std::string& a, const std::string& b) {
    return declared.count(std::minmax(a, b)) > 0;
  };

  const std::vector<std::string> particle_materials =
      scenario.particles.generate ? std::vector<std::string>{scenario.particles.generate->material}
                                  : csv_materials(scenario, particle_place);

  for (std::size_t i = 0; i < particle_materials.size(); ++i) {
    for (std::size_t j = i; j < particle_materials.size(); ++j) {
      if (!has(particle_materials[i], particle_materials[j])) {
        fail(particle_place.where, particle_place.path,
             fmt::format("particles of {} and {} touch, but no [[interaction]] has materials = "
                         "[{}, {}]",
                         quote(particle_materials[i]), quote(particle_materials[j]),
                         quote(particle_materials[i]), quote(particle_materials[j])));
      }
    }
  }
  for (std::size_t w = 0; w < scenario.walls.size(); ++w) {
    const std::string& wall_material = scenario.walls[w].material;
    for (const std::string& particle_material : particle_materials) {
      if (!has(particle_material, wall_material)) {
        fail(wall_places[w].where, wall_places[w].path,
             fmt::format("particles of {} touch this wall, but no [[interaction]] has "
                         "materials = [{}, {}]",
                         quote(particle_material), quote(particle_material), quote(wall_material)));
      }
    }
  }
  if (scenario.tool) {
    for (const std::string& particle_material : particle_materials) {
      if (!has(particle_material, scenario.tool->material))
        fail(tool_place.where, tool_place.path,
             fmt::format("particles of {} touch the tool, but no [[interaction]] has "
                         "materials = [{}, {}]",
                         quote(particle_material), quote(particle_material),
                         quote(scenario.tool->material)));
    }
  }
}

// The pairs a sample being prepared needs: zone materials with each other,
// and with the container's and the piston's materials.
void check_sample_pairs(const Scenario& scenario, const std::vector<Place>& zone_places,
                        const Place& wall_place, const Place& piston_place) {
  std::set<std::pair<std::string, std::string>> declared;
  for (const InteractionSettings& interaction : scenario.interactions)
    declared.insert(std::minmax(interaction.material_a, interaction.material_b));
  const auto require = [&](const std::string& a, const std::string& b, const Place& place,
                           std::string_view what) {
    if (declared.count(std::minmax(a, b)) == 0)
      fail(place.where, place.path,
           fmt::format("{}, but no [[interaction]] has materials = [{}, {}]", what, quote(a),
                       quote(b)));
  };
  const SampleSettings& sample = *scenario.sample;
  for (std::size_t i = 0; i < sample.zones.size(); ++i) {
    const std::string& material = sample.zones[i].material;
    for (std::size_t j = 0; j <= i; ++j)
      require(material, sample.zones[j].material, zone_places[i],
              fmt::format("particles of zones {} and {} touch", quote(sample.zones[j].name),
                          quote(sample.zones[i].name)));
    require(material, sample.wall_material, wall_place,
            fmt::format("particles of zone {} touch the container", quote(sample.zones[i].name)));
    require(material, sample.compaction.piston_material, piston_place,
            fmt::format("particles of zone {} touch the piston", quote(sample.zones[i].name)));
  }
}

Scenario read_scenario(const Origins& origins, const toml::table& root,
                       const std::filesystem::path& base_dir) {
  static const toml::table kEmptyTable;
  const TableReader reader(origins, root, "",
                           {"simulation", "output", "material", "interaction", "wall", "particles",
                            "sample", "tool", "drilling", "ice"},
                           "at the top level");
  Scenario scenario;

  // [simulation] and [output]: every key optional.
  const toml::table* simulation = reader.subtable("simulation");
  scenario.simulation = read_simulation(origins, simulation ? *simulation : kEmptyTable);
  const toml::table* output = reader.subtable("output");
  scenario.output = read_output(origins, output ? *output : kEmptyTable);

  // [[material]]: at least one, names unique.
  const std::vector<const toml::table*> materials = reader.array_of_tables("material");
  if (materials.empty())
    fail(reader.where(), "material", "at least one [[material]] is required");
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const std::string path = fmt::format("material[{}]", i);
    MaterialSettings material = read_material(origins, *materials[i], path);
    for (std::size_t j = 0; j < scenario.materials.size(); ++j) {
      if (scenario.materials[j].name == material.name) {
        fail(
            origins.where(*materials[i]->get("name")), path + ".name",
            fmt::format("duplicate material name {} (also material[{}])", quote(material.name), j));
      }
    }
    scenario.materials.push_back(std::move(material));
  }

  // [[interaction]]: declared materials, at most one per pair (in either order).
  const std::vector<const toml::table*> interactions = reader.array_of_tables("interaction");
  for (std::size_t i = 0; i < interactions.size(); ++i) {
    const std::string path = fmt::format("interaction[{}]", i);
    InteractionSettings interaction =
        read_interaction(origins, *interactions[i], path, scenario.materials);
    const auto pair = std::minmax(interaction.material_a, interaction.material_b);
    for (std::size_t j = 0; j < scenario.interactions.size(); ++j) {
      const InteractionSettings& other = scenario.interactions[j];
      if (std::minmax(other.material_a, other.material_b) == pair) {
        fail(origins.where(*interactions[i]->get("materials")), path + ".materials",
             fmt::format("duplicate interaction for {} and {} (also interaction[{}])",
                         quote(pair.first), quote(pair.second), j));
      }
    }
    scenario.interactions.push_back(std::move(interaction));
  }

  // [[wall]].
  const std::vector<const toml::table*> walls = reader.array_of_tables("wall");
  std::vector<Place> wall_places;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const std::string path = fmt::format("wall[{}]", i);
    scenario.walls.push_back(read_wall(origins, *walls[i], path, scenario.materials));
    wall_places.push_back({origins.where(*walls[i]->get("material")), path + ".material"});
  }

  const toml::table* ice = reader.subtable("ice");
  scenario.ice = read_ice(origins, ice ? *ice : kEmptyTable);

  // [tool] and [drilling]: a drilling run, which lasts as long as the drilling.
  Place tool_place;
  if (const toml::table* tool = reader.subtable("tool")) {
    const toml::node* material = tool->get("material");
    tool_place = {origins.where(material ? *material : *tool), "tool.material"};
    scenario.tool = read_tool(origins, *tool, reader.subtable("drilling"), base_dir,
                              scenario.materials, scenario.output);
    if (const toml::node* duration = simulation ? simulation->get("duration_s") : nullptr)
      fail(origins.where(*duration), "simulation.duration_s",
           "a drilling run lasts until the drilling ends (the feed, then drilling.keep_going_s); "
           "stop it earlier with drilling.stop_at_s");
  } else if (const toml::table* drilling = reader.subtable("drilling")) {
    fail(origins.where(*drilling), "tool", "[drilling] needs a [tool] table (the drill)");
  }

  // The particles: [particles] or [sample], exactly one.
  const toml::table* sample = reader.subtable("sample");
  if (sample != nullptr && reader.find("particles") != nullptr)
    fail(origins.where(*sample), "sample", "give either [particles] or [sample], not both");
  if (sample == nullptr && reader.find("particles") == nullptr)
    fail(reader.where(), "particles",
         "missing a particle source: [particles] or [sample] (docs/scenario.md)");
  if (sample != nullptr) {
    scenario.sample = read_sample(origins, *sample, base_dir, scenario.materials);
    if (!scenario.sample->from.empty())
      return scenario;  // the pairs are checked against the sample's materials when it is loaded

    // A sample to prepare brings its own container.
    if (!walls.empty())
      fail(origins.where(*walls.front()), "wall",
           "a scenario that prepares a [sample] gets its walls from [sample] (a floor at z = 0 "
           "and a cylinder of container_radius_m); remove [[wall]], or start from a prepared "
           "sample with [sample] from");
    std::vector<Place> zone_places;
    const toml::array& zone_nodes = *sample->get("zone")->as_array();
    for (std::size_t i = 0; i < zone_nodes.size(); ++i)
      zone_places.push_back({origins.where(*zone_nodes[i].as_table()->get("material")),
                             fmt::format("sample.zone[{}].material", i)});
    const Place wall_place{origins.where(*sample->get("wall_material")), "sample.wall_material"};
    const toml::node* piston = sample->at_path("compaction.piston_material").node();
    const Place piston_place =
        piston ? Place{origins.where(*piston), "sample.compaction.piston_material"} : wall_place;
    check_sample_pairs(scenario, zone_places, wall_place, piston_place);
    return scenario;
  }

  // [particles], then the pairs that touch.
  const TableReader particles(origins, reader.required_subtable("particles"), "particles",
                              key_names(particles_keys()));
  Place particle_place;
  scenario.particles = read_particles(particles, base_dir, scenario.materials, particle_place);
  check_touching_pairs(scenario, particle_place, wall_places, tool_place);
  return scenario;
}

bool is_index(std::string_view part) {
  return !part.empty() && part.size() <= 9 &&
         std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos)
    return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

// Writes one "KEY=VALUE" override into the document, creating missing tables
// (and arrays of tables where the next part of KEY is a number).
void apply_override(toml::table& root, const std::string& text, Origins& origins) {
  const auto equals = text.find('=');
  if (equals == std::string::npos)
    fail_override(text, "expected KEY=VALUE");
  const std::string_view key = trim(std::string_view(text).substr(0, equals));
  const std::string_view value_text = trim(std::string_view(text).substr(equals + 1));
  if (key.empty())
    fail_override(text, "KEY is empty");
  if (value_text.empty())
    fail_override(text, "VALUE is empty");

  // KEY: dotted parts, none empty.
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.emplace_back(trim(key.substr(start, dot == std::string_view::npos ? dot : dot - start)));
    if (parts.back().empty())
      fail_override(text, fmt::format("KEY {} has an empty part", key));
    if (dot == std::string_view::npos)
      break;
    start = dot + 1;
  }

  // VALUE: one TOML value, as it would follow "v = " in a file.
  toml::table parsed;
  try {
    parsed = toml::parse(fmt::format("v = {}", value_text), std::string_view("--set"));
  } catch (const toml::parse_error& error) {
    fail_override(text, fmt::format("VALUE {} is not a TOML value ({}); strings need quotes, "
                                    "e.g. material.0.name=\"soil\"",
                                    value_text, error.description()));
  }
  if (parsed.size() != 1 || parsed.get("v") == nullptr) {
    fail_override(text, "VALUE must be a single TOML value");
  }
  toml::node& value = *parsed.get("v");

  // Walk to the parent of the last part, creating what is missing.
  toml::node* current = &root;
  std::string shown;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool next_is_index = is_index(parts[i + 1]);
    if (toml::table* table = current->as_table()) {
      if (is_index(part)) {
        fail_override(text, fmt::format("{} is a table, not an array; {} is not a key",
                                        shown.empty() ? "the top level" : shown, part));
      }
      shown = shown.empty() ? part : shown + "." + part;
      toml::node* child = table->get(part);
      if (child == nullptr) {
        if (next_is_index) {
          table->insert_or_assign(part, toml::array{});
        } else {
          table->insert_or_assign(part, toml::table{});
        }
        child = table->get(part);
        origins.mark(*child, text);
      }
      current = child;
    } else if (toml::array* array = current->as_array()) {
      if (!is_index(part)) {
        fail_override(text, fmt::format("{} is an array; the next part of KEY must be an "
                                        "element number (0, 1, ...), not {}",
                                        shown, part));
      }
      const std::size_t index = std::stoul(part);
      shown += fmt::format("[{}]", index);
      if (index > array->size()) {
        fail_override(text, fmt::format("{}: index out of range (there are {} elements)", shown,
                                        array->size()));
      }
      if (index == array->size()) {
        if (next_is_index) {
          array->push_back(toml::array{});
        } else {
          array->push_back(toml::table{});
        }
        origins.mark(array->back(), text);
      }
      current = &(*array)[index];
    } else {
      fail_override(text, fmt::format("{} is {}, not a table", shown, type_name(*current)));
    }
  }

  // Set the last part: a key of a table, or an element of an array.
  const std::string& last = parts.back();
  if (toml::table* table = current->as_table()) {
    if (is_index(last)) {
      fail_override(text, fmt::format("{} is a table, not an array; {} is not a key",
                                      shown.empty() ? "the top level" : shown, last));
    }
    value.visit([&](auto& concrete) { table->insert_or_assign(last, std::move(concrete)); });
    origins.mark(*table->get(last), text);
  } else if (toml::array* array = current->as_array()) {
    if (!is_index(last)) {
      fail_override(text, fmt::format("{} is an array; the last part of KEY must be an "
                                      "element number (0, 1, ...), not {}",
                                      shown, last));
    }
    const std::size_t index = std::stoul(last);
    if (index > array->size()) {
      fail_override(text, fmt::format("{}[{}]: index out of range (there are {} elements)", shown,
                                      index, array->size()));
    }
    if (index == array->size()) {
      value.visit([&](auto& concrete) { array->push_back(std::move(concrete)); });
    } else {
      value.visit([&](auto& concrete) {
        array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(index), std::move(concrete));
      });
    }
    origins.mark((*array)[index], text);
  } else {
    fail_override(text, fmt::format("{} is {}, not a table", shown, type_name(*current)));
  }
}

// [tool], [tool.auger], [tool.rod] and [drilling] with every key, in the
// file's units.
void write_tool(const KeyWriter& writer, const ToolSettings& tool) {
  writer.out += "\n[tool]\n";
  write_keys(writer, tool_keys(), tool);
  if (tool.stl.empty()) {
    writer.out += "\n[tool.auger]\n";
    write_keys(writer, auger_keys(), tool.auger);
  }
  writer.out += "\n[tool.rod]\n";
  write_keys(writer, rod_keys(), tool.drive.rod);
  writer.out += "\n[drilling]\n";
  write_keys(writer, drilling_keys(), tool);
}

// [sample] with every key, in the file's units.
void write_sample(const KeyWriter& writer, const SampleSettings& sample) {
  writer.out += "\n[sample]\n";
  if (!sample.from.empty()) {
    write_keys(writer, sample_from_keys(), sample);
    return;
  }
  write_keys(writer, sample_keys(), sample);
  writer.out += "\n[sample.compaction]\n";
  write_keys(writer, compaction_keys(), sample.compaction);
  for (const SampleZoneSettings& zone : sample.zones) {
    writer.out += "\n[[sample.zone]]\n";
    write_keys(writer, zone_keys(), zone);
  }
}

}  // namespace

Scenario load_scenario_string(std::string_view text, const std::string& name,
                              const std::filesystem::path& base_dir,
                              const std::vector<std::string>& overrides) {
  Origins origins(name);

  // Parse; a syntax error names toml++'s line.
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(name));
  } catch (const toml::parse_error& error) {
    throw ScenarioError(fmt::format("{}:{}: TOML syntax error: {}", name,
                                    std::max<toml::source_index>(error.source().begin.line, 1),
                                    error.description()));
  }

  // Overrides go into the document, then everything is checked together.
  for (const std::string& override_text : overrides)
    apply_override(root, override_text, origins);
  Scenario scenario = read_scenario(origins, root, base_dir);
  scenario.source = name;
  return scenario;
}

Scenario load_scenario_file(const std::filesystem::path& path,
                            const std::vector<std::string>& overrides) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw ScenarioError(fmt::format("{}: scenario file not found", path.string()));
  }
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  if (!stream || stream.bad()) {
    throw ScenarioError(fmt::format("{}: cannot read the scenario file", path.string()));
  }
  const std::filesystem::path absolute = std::filesystem::absolute(path, error).lexically_normal();
  Scenario scenario =
      load_scenario_string(text.str(), path.string(), absolute.parent_path(), overrides);
  scenario.source = absolute;
  return scenario;
}

namespace {

std::string resolved_toml_text(const Scenario& scenario, bool with_pacing) {
  std::string out;

  // A comment naming the source, with control characters made harmless.
  std::string source = scenario.source.string();
  std::replace_if(
      source.begin(), source.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; },
      '?');
  out += "# Fully resolved scenario: every key, defaults included (temperatures in degrees C).\n";
  out += fmt::format("# Source: {}\n", source);

  const KeyWriter writer{out, scenario.tool.has_value(), with_pacing};
  out += "\n[simulation]\n";
  write_keys(writer, simulation_keys(), scenario.simulation);
  out += "\n[simulation.sleep]\n";
  write_keys(writer, sleep_keys(), scenario.simulation.sleep);
  out += "\n[output]\n";
  write_keys(writer, output_keys(), scenario.output);

  for (const MaterialSettings& material : scenario.materials) {
    out += "\n[[material]]\n";
    write_keys(writer, material_keys(), material);
  }

  for (const InteractionSettings& interaction : scenario.interactions) {
    out += "\n[[interaction]]\n";
    write_keys(writer, interaction_keys(), interaction);
  }

  for (const WallSettings& wall : scenario.walls) {
    out += "\n[[wall]]\n";
    write_keys(writer, wall_keys(), wall);
  }

  out += "\n[ice]\n";
  write_keys(writer, ice_keys(), scenario.ice);

  if (scenario.tool)
    write_tool(writer, *scenario.tool);

  if (scenario.sample) {
    write_sample(writer, *scenario.sample);
    return out;
  }

  write_particles(writer, scenario.particles);
  return out;
}

}  // namespace

std::string resolved_toml(const Scenario& scenario) {
  return resolved_toml_text(scenario, true);
}

std::string hashed_toml(const Scenario& scenario) {
  return resolved_toml_text(scenario, false);
}

std::vector<SectionDoc> scenario_key_docs() {
  return {
      key_docs("`[simulation]`", simulation_keys()),
      key_docs("`[simulation.sleep]`", sleep_keys()),
      key_docs("`[output]`", output_keys()),
      key_docs("`[[material]]`", material_keys()),
      key_docs("`[[interaction]]`", interaction_keys()),
      key_docs("`[tool]`", tool_keys()),
      key_docs("`[tool.auger]`", auger_keys()),
      key_docs("`[tool.rod]`", rod_keys()),
      key_docs("`[drilling]`", drilling_keys()),
      key_docs("`[ice]`", ice_keys()),
      key_docs("`[sample]` with `from`", sample_from_keys()),
      key_docs("`[sample]` without `from`", sample_keys()),
      key_docs("`[[sample.zone]]`", zone_keys()),
      key_docs("`[sample.compaction]`", compaction_keys()),
      key_docs("`[[wall]]`", wall_keys()),
      key_docs("`[particles]`", particles_keys()),
      key_docs("`[particles.generate]`", generate_keys()),
      key_docs("`[particles.generate.region]` with `type = \"cylinder\"`", region_keys(),
               "cylinder"),
      key_docs("`[particles.generate.region]` with `type = \"box\"`", region_keys(), "box"),
  };
}

}  // namespace cryodrill
