#include "cryodrill/sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "cryodrill/sim/stages.hpp"

namespace cryodrill {

double rayleigh_time(double radius_m, double density_kg_m3, double shear_modulus_pa,
                     double poisson_ratio) {
  return std::numbers::pi * radius_m * std::sqrt(density_kg_m3 / shear_modulus_pa) /
         (0.1631 * poisson_ratio + 0.8766);
}

namespace {

// Accumulates wall-clock time of one stage into its slot.
class StageTimer {
 public:
  explicit StageTimer(double& slot) : slot_(slot), start_(omp_get_wtime()) {}
  ~StageTimer() { slot_ += omp_get_wtime() - start_; }

 private:
  double& slot_;
  double start_;
};

}  // namespace

Simulation::Simulation(MaterialTable materials, ParticleStore particles, std::vector<Wall> walls,
                       const SimulationConfig& config) {
  const std::size_t n = particles.size();
  if (n == 0)
    throw std::invalid_argument("a simulation needs at least one particle");
  const SleepSettings& sleep = config.sleep;
  if (sleep.enabled &&
      !(sleep.speed_m_s > 0.0 && sleep.acceleration_m_s2 > 0.0 && sleep.rest_time_s > 0.0 &&
        sleep.wake_speed_m_s > 0.0 && sleep.tool_margin_m >= 0.0))
    throw std::invalid_argument(
        "sleep: speed_m_s, acceleration_m_s2, rest_time_s and wake_speed_m_s must be > 0, "
        "tool_margin_m >= 0");

  // The model. The step: given, or a fraction of the smallest Rayleigh time.
  SimulationModel& model = model_;
  model.materials = std::move(materials);
  model.gravity_m_s2 = config.gravity_m_s2;
  model.fixed_thermal_every = config.thermal_every;
  if (!(config.thermal_fraction > 0.0 && config.thermal_fraction <= 1.0))
    throw std::invalid_argument(
        "thermal_fraction must be in (0, 1]: above 1 the explicit heat update is unstable");
  model.thermal_fraction = config.thermal_fraction;
  model.max_thermal_interval_s = config.max_thermal_interval_s;
  model.sleep = sleep;
  double min_radius = std::numeric_limits<double>::max();
  double rayleigh = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    const Material& m = model.materials[particles.material[i]];
    min_radius = std::min(min_radius, particles.radius[i]);
    model.max_radius_m = std::max(model.max_radius_m, particles.radius[i]);
    rayleigh = std::min(rayleigh, rayleigh_time(particles.radius[i], m.density_kg_m3,
                                                m.shear_modulus_pa, m.poisson_ratio));
  }
  model.time_step_s =
      config.time_step_s > 0.0 ? config.time_step_s : config.rayleigh_fraction * rayleigh;
  model.skin_m = config.neighbor_skin_m > 0.0 ? config.neighbor_skin_m : 0.4 * min_radius;
  if (sleep.enabled)
    model.sleep_after_steps =
        static_cast<std::uint32_t>(std::max(1.0, std::ceil(sleep.rest_time_s / model.time_step_s)));

  // The state, with every particle moving until a floor is set or one falls asleep.
  state_.particles = std::move(particles);
  state_.walls = std::move(walls);
  state_.wall_contacts.reset(n, state_.walls.size());
  if (sleep.enabled) {
    state_.sleep.asleep.assign(n, 0);
    state_.sleep.rest_steps.assign(n, 0);
    scratch_.wake.flag.assign(n, 0);
  }
  scratch_.active.reset(n);
  scratch_.heat.conductance_sum.assign(n, 0.0);
  scratch_.heat.wall_heat_flow.assign(n, 0.0);

  // Forces at t = 0, needed by the first half kick, and the first heat interval.
  state_.neighbors.set_block_axes(config.block_axes);
  rebuild_neighbors(model_, nullptr, state_, scratch_);
  add_wall_contacts(model_, state_, scratch_.active);
  add_pair_contacts(model_, state_, scratch_);
  update_heat(model_, nullptr, state_, scratch_, 0.0);
}

void Simulation::step() {
  const double dt = model_.time_step_s;
  ToolBody* tool = mutable_tool();
  if (tool)
    check_field_element_temperatures(*tool);
  auto timer = [this](Stage stage) { return StageTimer(stage_seconds_[static_cast<int>(stage)]); };
  {
    const StageTimer t = timer(Stage::kDomain);
    apply_domain(tool, state_, scratch_);
  }
  {
    const StageTimer t = timer(Stage::kKickDrift);
    kick(state_.particles, scratch_.active, 0.5 * dt, dt);
  }
  {
    const StageTimer t = timer(Stage::kNeighbors);
    update_neighbors(model_, tool, state_, scratch_);
  }
  {
    const StageTimer t = timer(Stage::kContacts);
    add_wall_contacts(model_, state_, scratch_.active);
  }
  if (tool) {
    const StageTimer t = timer(Stage::kToolContacts);
    add_tool_contacts(model_, *tool, state_, scratch_);
  }
  {
    const StageTimer t = timer(Stage::kContacts);
    add_pair_contacts(model_, state_, scratch_);
  }
  {
    const StageTimer t = timer(Stage::kKick);
    kick(state_.particles, scratch_.active, 0.5 * dt);
  }
  StepCounters& counters = state_.counters;
  ++counters.step_count;
  counters.time_s = static_cast<double>(counters.step_count) * dt;
  if (model_.sleep.enabled) {
    const StageTimer t = timer(Stage::kDomain);
    update_sleep(model_, tool, state_, scratch_);
  }
  HeatAccount& heat = state_.heat;
  if (++heat.steps_since_heat >= heat.thermal_every) {
    const StageTimer t = timer(Stage::kHeat);
    update_heat(model_, tool, state_, scratch_, heat.steps_since_heat * dt);
  }
  for (std::size_t f = 1; f < thermal_field_count(); ++f) {
    HeatAccount& field_heat = state_.fields[f - 1].heat;
    if (++field_heat.steps_since_heat >= field_heat.thermal_every) {
      const StageTimer t = timer(Stage::kHeat);
      update_field_heat(model_, tool, state_, scratch_, f, field_heat.steps_since_heat * dt);
    }
  }
}

void Simulation::run_until(double t_s) {
  while (time() < t_s)
    step();
}

void Simulation::set_active_floor(double z_m) {
  if (std::isnan(z_m))
    throw std::invalid_argument("set_active_floor: the floor height is NaN");
  scratch_.active.floor_m = z_m;
}

std::size_t Simulation::asleep_particles() const {
  std::size_t count = 0;
  for (std::uint8_t a : state_.sleep.asleep)
    count += a;
  return count;
}

Diagnostics Simulation::diagnostics(std::size_t f) const {
  const ParticleStore& p = state_.particles;
  const std::span<const double> temperature = field_temperatures(f);
  const MaterialTable& materials = field_materials(f);
  Diagnostics d;
  d.time_s = time();
  d.max_temperature_k = -std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double inertia = 1.0 / p.inv_inertia[i];
    d.kinetic_energy_j +=
        0.5 * p.mass[i] * norm2(p.velocity[i]) + 0.5 * inertia * norm2(p.angular_velocity[i]);
    d.mean_temperature_k += temperature[i];
    d.max_temperature_k = std::max(d.max_temperature_k, temperature[i]);
    d.heat_content_j +=
        p.mass[i] * materials[p.material[i]].heat_capacity.at(temperature[i]) * temperature[i];
  }
  d.mean_temperature_k /= static_cast<double>(p.size());
  for (double a : state_.neighbors.contact_radius)
    d.contacts += a > 0.0 ? 1 : 0;
  const std::vector<Wall>& walls = state_.walls;
  for (std::size_t s = 0; s < state_.wall_contacts.tangential.size(); ++s) {
    const std::size_t i = s / walls.size(), w = s % walls.size();
    d.contacts += touch(walls[w], p.position[i], p.radius[i]).overlap > 0.0 ? 1 : 0;
  }
  for (const Vec3& normal : state_.tool_contacts.normal)
    d.contacts += norm2(normal) > 0.0 ? 1 : 0;
  return d;
}

std::uint64_t Simulation::state_hash() const {
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](const void* data, std::size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) {
      hash ^= b[k];
      hash *= 1099511628211ull;
    }
  };
  const ParticleStore& p = state_.particles;
  mix(p.position.data(), p.position.size() * sizeof(Vec3));
  mix(p.velocity.data(), p.velocity.size() * sizeof(Vec3));
  mix(p.angular_velocity.data(), p.angular_velocity.size() * sizeof(Vec3));
  mix(p.temperature.data(), p.temperature.size() * sizeof(double));
  for (const ThermalField& field : state_.fields)
    mix(field.temperature_k.data(), field.temperature_k.size() * sizeof(double));
  return hash;
}

SimulationSnapshot Simulation::snapshot() const {
  SimulationSnapshot s;
  s.particles = state_.particles;
  s.walls = state_.walls;
  s.neighbors = state_.neighbors.snapshot();
  s.wall_contacts = state_.wall_contacts;
  s.counters = state_.counters;
  s.heat = state_.heat;
  if (tool_)
    s.tool = ToolState{.pose = tool_->pose,
                       .contacts = state_.tool_contacts,
                       .element_temperature_k = tool_->element_temperature_k,
                       .element_heat_w = tool_->element_heat_w};
  s.sleep = state_.sleep;
  s.fields = state_.fields;
  return s;
}

void Simulation::restore(SimulationSnapshot s) {
  const std::size_t n = s.particles.size();
  const std::size_t walls = state_.walls.size();
  const std::size_t pairs = s.neighbors.partner.size();
  if (n == 0 || s.walls.size() != walls || s.wall_contacts.tangential.size() != n * walls ||
      s.wall_contacts.contact_radius.size() != n * walls || s.neighbors.row_start.size() != n + 1 ||
      s.neighbors.tangential.size() != pairs || s.neighbors.contact_radius.size() != pairs ||
      s.neighbors.position_at_build.size() != n ||
      (!s.sleep.asleep.empty() && s.sleep.asleep.size() != n) ||
      (!s.sleep.rest_steps.empty() && s.sleep.rest_steps.size() != n))
    throw std::invalid_argument("the snapshot does not match this simulation's layout");
  if (s.fields.size() != state_.fields.size())
    throw std::invalid_argument("the snapshot has " + std::to_string(s.fields.size() + 1) +
                                " thermal fields, this simulation " +
                                std::to_string(state_.fields.size() + 1));
  for (const ThermalField& field : s.fields)
    if (field.temperature_k.size() != n)
      throw std::invalid_argument("a thermal field of the snapshot does not match its particles");
  if (s.tool) {
    const ToolState& t = *s.tool;
    const ToolContacts& c = t.contacts;
    const std::size_t slots = n * kToolSlots;
    if (!tool_)
      throw std::invalid_argument("the snapshot has a tool, this simulation has none");
    const std::size_t elements = tool_->element_count();
    if (c.tangential.size() != slots || c.normal.size() != slots ||
        c.contact_radius.size() != slots || c.element.size() != slots ||
        t.element_heat_w.size() != elements ||
        (!t.element_temperature_k.empty() && t.element_temperature_k.size() != elements) ||
        std::any_of(c.element.begin(), c.element.end(), [elements](std::int32_t e) {
          return e < 0 || static_cast<std::size_t>(e) >= elements;
        }))
      throw std::invalid_argument(
          "the snapshot's tool state does not match this simulation's tool");
    for (const ThermalField& field : s.fields)
      if (field.element_heat_w.size() != elements ||
          (!field.element_temperature_k.empty() && field.element_temperature_k.size() != elements))
        throw std::invalid_argument(
            "a thermal field's rod elements in the snapshot do not match this simulation's tool");
  }
  state_.particles = std::move(s.particles);
  state_.walls = std::move(s.walls);
  state_.neighbors.restore(std::move(s.neighbors));
  state_.wall_contacts = std::move(s.wall_contacts);
  state_.counters = s.counters;
  state_.heat = s.heat;
  state_.fields = std::move(s.fields);
  scratch_.heat.conductance_sum.assign(n, 0.0);
  scratch_.heat.wall_heat_flow.assign(n, 0.0);
  if (!state_.fields.empty())
    scratch_.heat.field_heat_flow.assign(n, 0.0);
  model_.max_radius_m =
      *std::max_element(state_.particles.radius.begin(), state_.particles.radius.end());

  // Sleep state as saved (none saved: all awake; sleeping off: ignored).
  // Nothing is frozen until the next step applies the floor (as if it had
  // just been set): a particle that does not move is at rest in the snapshot
  // already, so freezing it again changes nothing, and the step continues
  // exactly as the saved run did.
  if (model_.sleep.enabled) {
    SleepState& sleep = state_.sleep;
    sleep.asleep =
        s.sleep.asleep.empty() ? std::vector<std::uint8_t>(n, 0) : std::move(s.sleep.asleep);
    sleep.rest_steps = s.sleep.rest_steps.empty() ? std::vector<std::uint32_t>(n, 0)
                                                  : std::move(s.sleep.rest_steps);
    scratch_.wake.flag.assign(n, 0);
  }
  ActiveSet& active = scratch_.active;
  active.reset(n);
  for (std::size_t i = 0; i < n; ++i)
    active.moving[i] = is_asleep(i) ? 0 : 1;
  active.refresh(state_.neighbors);
  scratch_.watch.forget();
  for (std::vector<std::uint32_t>& requests : scratch_.wake.by_thread)
    requests.clear();

  if (tool_) {
    if (s.tool) {
      ToolState& t = *s.tool;
      scratch_.tool.reset(n);
      tool_->pose = t.pose;
      state_.tool_contacts = std::move(t.contacts);
      tool_->element_temperature_k = std::move(t.element_temperature_k);
      tool_->element_heat_w = std::move(t.element_heat_w);
    } else {
      start_tool_contacts();
    }
  }
}

void Simulation::set_tool(ToolBody tool) {
  if (tool_)
    throw std::logic_error("set_tool: this simulation has a tool already");
  const MaterialTable& materials = model_.materials;
  const ParticleStore& particles = state_.particles;
  if (tool.material() < 0 || tool.material() >= materials.size())
    throw std::invalid_argument("the tool's material " + std::to_string(tool.material()) +
                                " is not in the material table");
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (!materials.pair(particles.material[i], tool.material()).declared)
      throw std::invalid_argument("no interaction declared between materials '" +
                                  materials[particles.material[i]].name + "' and '" +
                                  materials[tool.material()].name + "' (the tool)");
  check_element_temperatures(tool);
  tool_.emplace(std::move(tool));
  start_tool_contacts();
}

namespace {

// Throws std::invalid_argument unless `temperatures` (whose: "the tool's",
// "thermal field 1's") is empty or has one entry per rod element.
void check_element_count(const std::vector<double>& temperatures, std::size_t elements,
                         const std::string& whose) {
  if (!temperatures.empty() && temperatures.size() != elements)
    throw std::invalid_argument(whose + " element_temperature_k has " +
                                std::to_string(temperatures.size()) + " entries for " +
                                std::to_string(elements) + " rod elements");
}

}  // namespace

void Simulation::check_field_element_temperatures(const ToolBody& tool) const {
  check_element_temperatures(tool);
  for (std::size_t f = 1; f < thermal_field_count(); ++f)
    check_element_count(state_.fields[f - 1].element_temperature_k, tool.element_count(),
                        "thermal field " + std::to_string(f) + "'s");
}

void Simulation::check_element_temperatures(const ToolBody& tool) {
  check_element_count(tool.element_temperature_k, tool.element_count(), "the tool's");
}

void Simulation::set_tool_pose(const ToolPose& pose) {
  if (!tool_)
    throw std::logic_error("set_tool_pose: this simulation has no tool");
  tool_->pose = pose;
}

namespace {

// Whether two material tables give the same mechanics: the same materials'
// density, moduli and Poisson ratio, and the same pair constants but for
// conduction.
bool same_mechanics(const MaterialTable& a, const MaterialTable& b) {
  if (a.size() != b.size())
    return false;
  for (int m = 0; m < a.size(); ++m)
    if (a[m].density_kg_m3 != b[m].density_kg_m3 ||
        a[m].shear_modulus_pa != b[m].shear_modulus_pa || a[m].poisson_ratio != b[m].poisson_ratio)
      return false;
  for (int i = 0; i < a.size(); ++i)
    for (int j = 0; j < a.size(); ++j) {
      const PairConstants& x = a.pair(i, j);
      const PairConstants& y = b.pair(i, j);
      if (x.declared != y.declared || x.effective_youngs_pa != y.effective_youngs_pa ||
          x.effective_shear_pa != y.effective_shear_pa ||
          x.stiffness_ratio_sqrt != y.stiffness_ratio_sqrt || x.friction != y.friction ||
          x.damping_beta != y.damping_beta || x.rolling_friction != y.rolling_friction)
        return false;
    }
  return true;
}

}  // namespace

std::size_t Simulation::add_thermal_field(MaterialTable materials,
                                          std::vector<double> temperature_k,
                                          double thermal_fraction) {
  const std::size_t n = state_.particles.size();
  if (temperature_k.size() != n)
    throw std::invalid_argument("a thermal field needs one temperature per particle (" +
                                std::to_string(temperature_k.size()) + " for " + std::to_string(n) +
                                ")");
  if (!same_mechanics(materials, model_.materials))
    throw std::invalid_argument(
        "a thermal field's materials must have the simulation's mechanical constants (density, "
        "shear modulus, Poisson ratio, friction, restitution): only k and c may differ");
  if (!(thermal_fraction > 0.0 && thermal_fraction <= 1.0))
    throw std::invalid_argument("a thermal field's thermal_fraction must be in (0, 1]");
  model_.field_materials.push_back(std::move(materials));
  model_.field_thermal_fraction.push_back(thermal_fraction);
  ThermalField& field = state_.fields.emplace_back();
  field.temperature_k = std::move(temperature_k);
  if (tool_)
    field.element_heat_w.assign(tool_->element_count(), 0.0);
  scratch_.heat.field_heat_flow.assign(n, 0.0);
  // Its first interval, as the constructor finds field 0's.
  const std::size_t f = state_.fields.size();
  update_field_heat(model_, tool(), state_, scratch_, f, 0.0);
  return f;
}

std::span<const double> Simulation::field_temperatures(std::size_t f) const {
  return f == 0 ? std::span<const double>(state_.particles.temperature)
                : std::span<const double>(thermal_field(f).temperature_k);
}

const MaterialTable& Simulation::field_materials(std::size_t f) const {
  return f == 0 ? model_.materials : model_.field_materials.at(f - 1);
}

const HeatAccount& Simulation::field_heat(std::size_t f) const {
  return f == 0 ? state_.heat : thermal_field(f).heat;
}

std::span<const double> Simulation::field_element_temperatures(std::size_t f) const {
  if (f > 0)
    return thermal_field(f).element_temperature_k;
  if (!tool_)
    return {};
  return tool_->element_temperature_k;
}

std::span<double> Simulation::mutable_field_element_temperatures(std::size_t f) {
  if (f > 0)
    return mutable_thermal_field(f).element_temperature_k;
  if (!tool_)
    return {};
  return tool_->element_temperature_k;
}

std::span<const double> Simulation::field_element_heat_w(std::size_t f) const {
  if (f > 0)
    return thermal_field(f).element_heat_w;
  if (!tool_)
    return {};
  return tool_->element_heat_w;
}

std::size_t Simulation::add_thermal_field(const Simulation& other) {
  const ParticleStore& a = state_.particles;
  const ParticleStore& b = other.state_.particles;
  const bool same_state = a.size() == b.size() && a.id == b.id && a.position == b.position &&
                          a.velocity == b.velocity && a.angular_velocity == b.angular_velocity &&
                          time() == other.time() && tool_.has_value() == other.tool_.has_value();
  if (!same_state)
    throw std::invalid_argument(
        "a thermal field's simulation must be at this one's mechanical state (particles, time, "
        "tool)");
  const std::size_t f =
      add_thermal_field(other.model_.materials, b.temperature, other.model_.thermal_fraction);
  ThermalField& field = state_.fields[f - 1];
  field.heat = other.state_.heat;
  if (other.tool_) {
    field.element_temperature_k = other.tool_->element_temperature_k;
    field.element_heat_w = other.tool_->element_heat_w;
  }
  return f;
}

void Simulation::start_tool_contacts() {
  const std::size_t n = state_.particles.size();
  state_.tool_contacts.reset(n);
  state_.heat.tool_heat_j = 0.0;
  scratch_.tool.reset(n);
  tool_->element_heat_w.assign(tool_->element_count(), 0.0);
  for (ThermalField& field : state_.fields)
    field.element_heat_w.assign(tool_->element_count(), 0.0);
  add_tool_contacts(model_, *tool_, state_, scratch_);
}

}  // namespace cryodrill
