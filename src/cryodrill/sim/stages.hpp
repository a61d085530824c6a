// The stages of a mechanical step, each a free function over the model
// (read only), the state (sim/simulation_state.hpp) and what the stages keep
// (sim/step_scratch.hpp), in its own file. Simulation::step runs them in
// this order (DESIGN.md section 2):
//
//   apply_domain       stage_domain.cpp        which particles this step moves
//   kick (and drift)   stage_integration.cpp   v += dt/2 F/m, omega += dt/2 T/I, x += dt v
//   update_neighbors   stage_neighbors.cpp     the pair list, when a particle moved > skin/2
//   add_wall_contacts  stage_wall_contacts.cpp F, T from gravity, then the walls
//   add_tool_contacts  stage_tool_contacts.cpp the mesh search, the law, the tool's reaction
//   add_pair_contacts  stage_pair_contacts.cpp each touching pair once, in batches
//   kick               stage_integration.cpp   v += dt/2 F/m, omega += dt/2 T/I
//   update_sleep       stage_domain.cpp        (sleeping on) waking and falling asleep
//   update_heat        stage_heat.cpp          (every N steps) conduction, T += dt_th Q/(m c(T))
//
// Only the integrators and the heat update change positions, velocities and
// temperatures; the contact stages add into the accumulators. Every sum is
// taken in an order fixed by the neighbour list (neighbors/neighbor_list.hpp)
// or by particle index, so results are bit-for-bit the same for any number
// of threads. A stage that takes a `const ToolBody*` does its tool part only
// when it is not null.
#pragma once

#include <cstddef>

#include "cryodrill/sim/simulation_model.hpp"
#include "cryodrill/sim/simulation_state.hpp"
#include "cryodrill/sim/step_scratch.hpp"
#include "cryodrill/tool/tool_body.hpp"

namespace cryodrill {

// Start of a step: the floor and the sleep changes of the last step's end
// decide which particles move (scratch.active); a particle that stops moving
// is brought to rest (zero velocities and accumulators, empty tool slots).
void apply_domain(const ToolBody* tool, SimulationState& state, StepScratch& scratch);

// v += a half_dt and omega += alpha half_dt for every moving particle; with
// drift_dt > 0, then x += v drift_dt in the same pass.
void kick(ParticleStore& particles, const ActiveSet& active, double half_dt, double drift_dt = 0.0);

// Rebuilds the pair list when a moving particle has moved more than half
// the skin since the last build.
void update_neighbors(const SimulationModel& model, const ToolBody* tool, SimulationState& state,
                      StepScratch& scratch);
// Builds the pair list. Beds of kReorderMinParticles or more are first
// sorted in space at every kReorderEveryBuilds-th build, and every
// per-particle group is carried over to the new order (the kept tool
// candidates and the tool watch are forgotten: they hold the old indices).
void rebuild_neighbors(const SimulationModel& model, const ToolBody* tool, SimulationState& state,
                       StepScratch& scratch);

// Each moving particle's accumulators start from gravity, then its wall
// contacts are added (each particle writes only itself).
void add_wall_contacts(const SimulationModel& model, SimulationState& state,
                       const ActiveSet& active);

// Each moving particle's tool contacts are added to its accumulators and
// slots, and the tool's reaction is summed in particle order.
void add_tool_contacts(const SimulationModel& model, const ToolBody& tool, SimulationState& state,
                       StepScratch& scratch);

// Particle-particle contacts, each pair once (the blocks of each colour in turn):
// every pair while all move, else the pairs with a moving particle. A still
// particle acts as an immovable body, and a sleeper within the skin of a
// fast particle is asked to wake (scratch.wake).
void add_pair_contacts(const SimulationModel& model, SimulationState& state, StepScratch& scratch);

// End of a step (sleeping on): sleepers wake on a request of the pair stage,
// near the tool or near a moving wall; each moving particle counts its steps
// at rest and falls asleep after model.sleep_after_steps of them.
void update_sleep(const SimulationModel& model, const ToolBody* tool, SimulationState& state,
                  StepScratch& scratch);

// Conduction over dt_heat (s) on every contact as the last contact stage
// left it (pairs, walls held at a temperature, the tool's rod elements), on
// the conductance H = 2 k* a of its radius; then the explicit temperature
// update, the heat into the walls' and the tool's accounts (state.heat, and
// tool->element_heat_w), and the next interval (state.heat).
void update_heat(const SimulationModel& model, ToolBody* tool, SimulationState& state,
                 StepScratch& scratch, double dt_heat);
// The same for thermal field `field` (1, 2, ...: state.fields[field - 1],
// with model.field_materials[field - 1]), into its own account and rod
// elements.
void update_field_heat(const SimulationModel& model, const ToolBody* tool, SimulationState& state,
                       StepScratch& scratch, std::size_t field, double dt_heat);

}  // namespace cryodrill
