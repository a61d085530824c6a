// Particle-tool contacts in the Simulation: a flat tool presses like a plane
// wall, whether the sphere sits on a face, a shared edge or a shared vertex; a
// spinning disc drags a resting sphere with kinetic friction and reports the
// opposite torque; a sphere on a tool held at a temperature relaxes with the
// eq. 2 conductance, and the tool's heat account closes; the slot rule
// matches contacts by their tool-frame normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cryodrill/tool/tool_body.hpp"
#include "cryodrill/tool/tool_contact_slots.hpp"
#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

constexpr double kRadius = 0.5e-3;
constexpr double kGravity = 9.81;

// A horizontal square [-half, half]^2 at height `z` (tool frame), split along
// its diagonal from (-half, -half) to (half, half) into two triangles; normal +z.
TriangleMesh flat_square(double half, double z = 0.0) {
  TriangleMesh mesh;
  mesh.vertices = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

// The same square as four triangles meeting at its centre vertex.
TriangleMesh flat_square_fan(double half, double z = 0.0) {
  TriangleMesh mesh;
  mesh.vertices = {
      {-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}, {0.0, 0.0, z}};
  mesh.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return mesh;
}

// A horizontal disc about the axis, `segments` triangles around its centre.
TriangleMesh flat_disc(double radius, int segments, double z = 0.0) {
  TriangleMesh mesh;
  mesh.vertices.push_back({0.0, 0.0, z});
  for (int k = 0; k < segments; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / segments;
    mesh.vertices.push_back({radius * std::cos(angle), radius * std::sin(angle), z});
  }
  for (int k = 0; k < segments; ++k)
    mesh.triangles.push_back(
        {0, static_cast<std::uint32_t>(1 + k), static_cast<std::uint32_t>(1 + (k + 1) % segments)});
  return mesh;
}

// A horizontal annulus about the axis between `inner` and `outer`, `segments`
// quads of two triangles around it; normal +z. Its triangles are small, so a
// sphere on it has a few candidates, not every wedge of a disc.
TriangleMesh flat_annulus(double inner, double outer, int segments, double z = 0.0) {
  TriangleMesh mesh;
  for (int k = 0; k < segments; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / segments;
    mesh.vertices.push_back({inner * std::cos(angle), inner * std::sin(angle), z});
    mesh.vertices.push_back({outer * std::cos(angle), outer * std::sin(angle), z});
  }
  for (int k = 0; k < segments; ++k) {
    const auto a = static_cast<std::uint32_t>(2 * k), b = a + 1;
    const auto c = static_cast<std::uint32_t>(2 * ((k + 1) % segments)), d = c + 1;
    mesh.triangles.push_back({a, b, d});
    mesh.triangles.push_back({a, d, c});
  }
  return mesh;
}

// The overlap at which the Hertz force of a sphere on steel equals its weight.
double static_overlap(const MaterialTable& materials, double mass) {
  const double e_star = effective_youngs_modulus(materials[0], materials[1]);
  return std::pow(mass * kGravity / (4.0 / 3.0 * e_star * std::sqrt(kRadius)), 2.0 / 3.0);
}

// One sphere of soil at rest at `center`, with gravity.
Simulation one_sphere(MaterialTable materials, const Vec3& center, std::vector<Wall> walls,
                      double temperature_k = 100.0, int thermal_every = 0) {
  ParticleStore p;
  p.add(materials, 0, kRadius, center, temperature_k);
  SimulationConfig config;
  config.gravity_m_s2 = {0.0, 0.0, -kGravity};
  config.thermal_every = thermal_every;
  return Simulation(std::move(materials), std::move(p), std::move(walls), config);
}

// The contact force on particle 0: its accumulated force less its weight.
Vec3 contact_force(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  return p.force[0] - p.mass[0] * Vec3{0.0, 0.0, -kGravity};
}

// Where the sphere sits on the flat tool, and the tool's pose.
struct FlatCase {
  const char* name;
  TriangleMesh mesh;
  ToolPose pose;
  Vec3 tool_frame_xy;  // the sphere's centre above this tool-frame point
};

TEST(ToolContact, FlatToolPressesLikeAPlaneWall) {
  const double half = 2.0e-3, floor_height = 0.004;
  ToolPose shifted;
  shifted.axis_x_m = 0.002;
  shifted.axis_y_m = -0.001;
  shifted.tip_height_m = floor_height;
  shifted.angle_rad = 0.3;
  ToolPose level;
  level.tip_height_m = floor_height;
  const FlatCase cases[] = {
      {"face, turned and shifted tool", flat_square(half), shifted, {0.7e-3, -0.4e-3, 0.0}},
      {"shared edge (the diagonal)", flat_square(half), level, {0.3e-3, 0.3e-3, 0.0}},
      {"shared vertex (a corner of both triangles)", flat_square(half), level, {half, half, 0.0}},
      {"shared vertex of four triangles", flat_square_fan(half), level, {0.0, 0.0, 0.0}},
  };
  for (const FlatCase& c : cases) {
    SCOPED_TRACE(c.name);
    MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
    // The centre in the world: the tool-frame point rotated and shifted by the pose.
    const ToolFrame frame(c.pose);
    const Vec3 xy = frame.direction_to_world(c.tool_frame_xy) + frame.origin;
    ParticleStore probe;
    probe.add(materials, 0, kRadius, {}, 100.0);
    // Start 1.5 static overlaps deep, so that the sphere bounces and settles.
    const Vec3 center = {xy.x, xy.y,
                         floor_height + kRadius - 1.5 * static_overlap(materials, probe.mass[0])};

    Simulation on_wall = one_sphere(materials, center, {test::floor_wall(1, 200.0, floor_height)});
    Simulation on_tool = one_sphere(materials, center, {});
    ToolBody tool(c.mesh, 1);
    tool.element_temperature_k.assign(tool.element_count(), 200.0);
    tool.pose = c.pose;
    on_tool.set_tool(std::move(tool));
    for (int s = 0; s < 400; ++s) {
      on_wall.step();
      on_tool.step();
    }

    // Same formula on the same overlap, so the two bounces coincide: equal to
    // round-off (1e-12; bit-equal in practice). One contact, in slot 0.
    const Vec3 wall_force = contact_force(on_wall);
    const Vec3 tool_force = contact_force(on_tool);
    EXPECT_TRUE(test::near_relative(tool_force.z, wall_force.z, 1e-12));
    EXPECT_TRUE(test::near_relative(-on_tool.tool_force().z, wall_force.z, 1e-12));
    EXPECT_LE(std::abs(tool_force.x) + std::abs(tool_force.y), 1e-12 * wall_force.z);
    EXPECT_TRUE(test::near_relative(on_tool.particles().position[0].z,
                                    on_wall.particles().position[0].z, 1e-12));
    EXPECT_EQ(on_tool.diagnostics().contacts, 1u);
    // The contact radius of the same pair.
    const SimulationSnapshot wall_state = on_wall.snapshot();
    const SimulationSnapshot tool_state = on_tool.snapshot();
    ASSERT_TRUE(tool_state.tool.has_value());
    EXPECT_GT(wall_state.wall_contacts.contact_radius[0], 0.0);
    EXPECT_TRUE(test::near_relative(tool_state.tool->contacts.contact_radius[0],
                                    wall_state.wall_contacts.contact_radius[0], 1e-12));
    // Settled (e = 0.5): the contact carries the weight.
    EXPECT_TRUE(test::near_relative(wall_force.z, on_wall.particles().mass[0] * kGravity, 1e-3));
  }
}

TEST(ToolContact, SpinningDiscDragsARestingSphereWithKineticFriction) {
  // A disc spinning at omega about the axis under a sphere at rest at radius
  // R: the surface slides under it at U = omega R along +y. While it slips
  // (until t* = U / (7/2 mu g), when the sphere rolls with the surface) the
  // sphere receives mu F_n along +y, and the tool the opposite force at the
  // contact point: torque -(R x F) about the axis, -R mu F_n along z.
  const double mu = 0.5, omega = 10.0, lever = 5.0e-3;
  MaterialTable materials = test::soil_and_steel({mu, 0.5, 0.0});
  ParticleStore probe;
  probe.add(materials, 0, kRadius, {}, 100.0);
  const double mass = probe.mass[0];
  const Vec3 start = {lever, 0.0, kRadius - static_overlap(materials, mass)};
  Simulation sim = one_sphere(std::move(materials), start, {});
  sim.set_tool(ToolBody(flat_disc(0.010, 64), 1));

  const double slip_time = omega * lever / (3.5 * mu * kGravity);
  ToolPose pose;
  pose.angular_velocity_rad_s = omega;
  while (sim.time() < 0.5 * slip_time) {
    pose.angle_rad = omega * (sim.time() + sim.time_step());
    sim.set_tool_pose(pose);
    sim.step();
  }
  ASSERT_GT(sim.time(), 100 * sim.time_step());

  // The particle: kinetic friction mu F_n along the surface velocity (1 %:
  // the sphere has moved ~20 um of 5 mm, turning the surface velocity by
  // ~0.2 %). F_n is the weight (the sphere started at its static overlap).
  const Vec3 force = contact_force(sim);
  EXPECT_TRUE(test::near_relative(force.z, mass * kGravity, 1e-3));
  EXPECT_TRUE(test::near_relative(force.y, mu * force.z, 0.01));
  EXPECT_LT(std::abs(force.x), 0.01 * force.y);
  EXPECT_GT(sim.particles().velocity[0].y, 0.0);

  // The tool: the opposite force, and its moment about the axis point at tip
  // height (sign and magnitude): z = -R mu F_n, against the rotation.
  const Vec3& center = sim.particles().position[0];
  const Vec3 point = {center.x, center.y, 0.0};
  const Vec3 expected_torque = -cross(point, force);
  EXPECT_TRUE(test::near_relative(sim.tool_force().y, -force.y, 1e-9));
  EXPECT_TRUE(test::near_relative(sim.tool_torque().z, -lever * mu * mass * kGravity, 0.01));
  EXPECT_TRUE(test::near_relative(sim.tool_torque().z, expected_torque.z, 1e-9));
  EXPECT_TRUE(test::near_relative(sim.tool_torque().y, expected_torque.y, 1e-9));
  EXPECT_LT(sim.tool_torque().z, 0.0);
}

TEST(ToolContact, KeptCandidatesFollowASphereAcrossATurningTool) {
  // A frictionless sphere rests on an annulus turning at 200 rad/s under it:
  // in the tool frame it crosses the triangles at 1 m/s, a full turn (all
  // 256) in 10,600 steps. Each particle keeps its candidate triangles for
  // some steps (Simulation::ToolCandidates: here about 30); kept too long,
  // they would miss the triangle under the sphere and it would fall. At every
  // step the sphere must feel what it feels on a plane wall at that height:
  // the same law on the same overlap. 1e-9: the overlap (0.1 um) is a
  // difference of coordinates near 5 mm taken in a frame turned anew each
  // step, whose round-off (1e-18 m) is 1e-11 of it; a missed triangle would
  // be all of it.
  const double lever = 5.0e-3, omega = 200.0, floor_height = 0.004;
  MaterialTable materials = test::soil_and_steel({0.0, 0.5, 0.0});
  ParticleStore probe;
  probe.add(materials, 0, kRadius, {}, 100.0);
  const Vec3 center = {lever, 0.0,
                       floor_height + kRadius - 1.5 * static_overlap(materials, probe.mass[0])};
  Simulation on_wall = one_sphere(materials, center, {test::floor_wall(1, 200.0, floor_height)});
  Simulation on_tool = one_sphere(materials, center, {});
  ToolPose pose;
  pose.tip_height_m = floor_height;
  pose.angular_velocity_rad_s = omega;
  ToolBody tool(flat_annulus(3.0e-3, 7.0e-3, 128), 1);
  tool.pose = pose;
  on_tool.set_tool(std::move(tool));
  const int steps = static_cast<int>(2.0 * std::numbers::pi / omega / on_tool.time_step()) + 1;
  ASSERT_GT(steps, 5000);
  for (int s = 0; s < steps; ++s) {
    pose.angle_rad = omega * (on_tool.time() + on_tool.time_step());
    on_tool.set_tool_pose(pose);
    on_wall.step();
    on_tool.step();
    ASSERT_TRUE(test::near_relative(contact_force(on_tool).z, contact_force(on_wall).z, 1e-9))
        << "step " << s;
    ASSERT_EQ(on_tool.diagnostics().contacts, 1u) << "step " << s;
  }
  EXPECT_TRUE(test::near_relative(on_tool.particles().position[0].z,
                                  on_wall.particles().position[0].z, 1e-12));
}

TEST(ToolContact, TurningHalfAnnulusMeetsAFloatingSphereWhenItsEdgeReachesIt) {
  // Half an annulus (tool-frame angles 0 to pi) turns at 200 rad/s under a
  // sphere floating without gravity, its centre 0.95 radii above the plane:
  // the sphere's section in the plane is a disc of radius rho = 0.31 radii.
  // It starts over the missing half (at -pi/2 in the tool frame), with no
  // triangle near: the contact stage keeps no candidate for it and measures
  // an unbounded clearance, which holds only while the centre stays near
  // where the candidates were found (sim/step_scratch.hpp, ToolCandidates).
  // The edge at angle pi reaches the disc when the sphere's tool-frame angle
  // is pi + asin(rho / lever), at t = (pi / 2 - asin(rho / lever)) / omega
  // (2,600 steps). The first force must come at that step, within one step
  // (the crossing falls between two steps); a clearance kept too long, or
  // too large, would let the edge pass into the sphere unfelt.
  const double lever = 5.0e-3, omega = 200.0, plane_height = 0.004;
  MaterialTable materials = test::soil_and_steel({0.0, 0.5, 0.0});
  ParticleStore p;
  const double height = 0.95 * kRadius;
  p.add(materials, 0, kRadius, {0.0, -lever, plane_height + height}, 100.0);
  SimulationConfig config;
  config.gravity_m_s2 = {};
  Simulation sim(materials, std::move(p), {}, config);
  TriangleMesh half_annulus = flat_annulus(3.0e-3, 7.0e-3, 128);
  half_annulus.triangles.resize(128);  // segments 0 to 63: angles 0 to pi
  ToolPose pose;
  pose.tip_height_m = plane_height;
  pose.angular_velocity_rad_s = omega;
  ToolBody tool(std::move(half_annulus), 1);
  tool.pose = pose;
  sim.set_tool(std::move(tool));

  const double rho = std::sqrt(kRadius * kRadius - height * height);
  const double contact_time = (0.5 * std::numbers::pi - std::asin(rho / lever)) / omega;
  const double expected_step = contact_time / sim.time_step();
  ASSERT_GT(expected_step, 1000.0);
  int first_touch = -1;
  for (int s = 1; first_touch < 0 && s < 2 * static_cast<int>(expected_step); ++s) {
    pose.angle_rad = omega * (sim.time() + sim.time_step());
    sim.set_tool_pose(pose);
    sim.step();
    if (norm2(sim.particles().force[0]) > 0.0)
      first_touch = s;
  }
  EXPECT_NEAR(first_touch, expected_step, 1.0);
}

TEST(ToolContact, ToolRaisedInSmallStepsMeetsAFloatingSphereAsAWallDoes) {
  // A sphere floats without gravity 1 mm above a flat tool, which rises at
  // 0.05 m/s, and beside it a plane wall rising the same way. The sphere
  // never moves before the tool reaches it, so the pair list is never built
  // again: the contact stage must notice that the tool itself came near
  // (it skips particles far from the tool until it has moved half a skin;
  // sim/step_scratch.hpp, ToolNearList). Then the tool lifts the sphere as
  // the wall does: the same law on the same overlap, equal to round-off
  // (1e-12) at every step; a missed contact would let the tool pass through.
  const double speed = 0.05, start_height = 0.0, gap = 1.0e-3;
  MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  const Vec3 center = {0.3e-3, -0.2e-3, start_height + kRadius + gap};
  const auto floating_sphere = [&](std::vector<Wall> walls) {
    ParticleStore p;
    p.add(materials, 0, kRadius, center, 100.0);
    SimulationConfig config;
    config.gravity_m_s2 = {};
    return Simulation(materials, std::move(p), std::move(walls), config);
  };
  Wall rising = test::floor_wall(1, std::nullopt, start_height);
  rising.velocity = {0.0, 0.0, speed};
  Simulation on_wall = floating_sphere({rising});
  Simulation on_tool = floating_sphere({});
  ToolPose pose;
  pose.tip_height_m = start_height;
  pose.feed_velocity_m_s = speed;
  ToolBody tool(flat_square(2.0e-3), 1);
  tool.pose = pose;
  on_tool.set_tool(std::move(tool));
  ASSERT_GT(gap, 4.0 * on_tool.skin());  // the sphere starts outside the near list
  ASSERT_LT(speed * on_tool.time_step(), 0.01 * on_tool.skin());

  const double contact_time = gap / speed;
  int touching_steps = 0;
  while (on_tool.time() < contact_time + 0.002) {
    const double height = start_height + speed * (on_tool.time() + on_tool.time_step());
    pose.tip_height_m = height;
    on_tool.set_tool_pose(pose);
    on_wall.mutable_walls()[0].point.z = height;
    on_wall.step();
    on_tool.step();
    const double wall_force = on_wall.particles().force[0].z;
    ASSERT_LE(std::abs(on_tool.particles().force[0].z - wall_force), 1e-12 * std::abs(wall_force))
        << "t = " << on_tool.time();
    touching_steps += wall_force > 0.0 ? 1 : 0;
  }
  EXPECT_GT(touching_steps, 10);
  EXPECT_GT(on_tool.particles().velocity[0].z, speed);  // lifted, and thrown (e = 0.5)
  EXPECT_TRUE(test::near_relative(on_tool.particles().velocity[0].z,
                                  on_wall.particles().velocity[0].z, 1e-12));
}

TEST(ToolContact, ContactHistoryFollowsTheParticleThroughReordering) {
  // The sphere of the spinning-disc test, run past the end of slipping (so a
  // static spring holds it), alone and beside 2,100 spheres that fly as one
  // block far from the tool and from each other (all at one velocity): they force neighbour
  // rebuilds, at which the store (and the tool slots with it) is sorted in
  // space and the sphere changes index. Nothing else touches it, so its state
  // must be the same bits as alone, which holds only if its spring followed it.
  const double omega = 5.0, lever = 5.0e-3, mu = 0.5;
  MaterialTable materials = test::soil_and_steel({mu, 0.5, 0.0});
  ParticleStore probe;
  probe.add(materials, 0, kRadius, {}, 100.0);
  const Vec3 start = {lever, 0.0, kRadius - static_overlap(materials, probe.mass[0])};
  SimulationConfig config;
  config.gravity_m_s2 = {0.0, 0.0, -kGravity};
  ParticleStore alone;
  alone.add(materials, 0, kRadius, start, 100.0);
  ParticleStore crowd = alone;
  // A tall block beside the tool falling past the sphere's height: the sort
  // runs along z first, so the sphere's place in it moves at every rebuild.
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 43; ++k)
        crowd.add(materials, 0, kRadius,
                  {0.020 + 0.003 * i, -0.009 + 0.003 * j, -0.063 + 0.003 * k}, 100.0,
                  {0.0, 0.0, -1.0});
  ASSERT_GE(crowd.size(), kReorderMinParticles);
  Simulation lone(materials, std::move(alone), {}, config);
  Simulation crowded(std::move(materials), std::move(crowd), {}, config);
  ASSERT_EQ(lone.time_step(), crowded.time_step());
  lone.set_tool(ToolBody(flat_disc(0.010, 64), 1));
  crowded.set_tool(ToolBody(flat_disc(0.010, 64), 1));
  const auto index_of_first = [](const Simulation& sim) {
    const auto& id = sim.particles().id;
    return std::find(id.begin(), id.end(), 0u) - id.begin();
  };
  const auto first_index = index_of_first(crowded);

  const double slip_time = omega * lever / (3.5 * mu * kGravity);
  ToolPose pose;
  pose.angular_velocity_rad_s = omega;
  while (lone.time() < 2.0 * slip_time) {
    pose.angle_rad = omega * (lone.time() + lone.time_step());
    lone.set_tool_pose(pose);
    crowded.set_tool_pose(pose);
    lone.step();
    crowded.step();
  }
  const auto k = index_of_first(crowded);
  EXPECT_NE(k, first_index);
  EXPECT_GT(crowded.neighbors().build_count(), 10u);
  EXPECT_EQ(crowded.particles().position[k], lone.particles().position[0]);
  EXPECT_EQ(crowded.particles().velocity[k], lone.particles().velocity[0]);
  EXPECT_EQ(crowded.particles().angular_velocity[k], lone.particles().angular_velocity[0]);
  EXPECT_EQ(crowded.tool_torque(), lone.tool_torque());
  // Guard: the contact sticks now (the force is below the Coulomb cap).
  const Vec3 force = contact_force(lone);
  EXPECT_LT(std::hypot(force.x, force.y), 0.9 * mu * force.z);
}

TEST(ToolContact, SphereOnHeldToolRelaxesWithTheEq2Conductance) {
  // A sphere resting on a flat tool whose element under it is held at
  // T_tool: m c dT/dt = H (T_tool - T), H = 2 k* a, k* = 2 k_s k_t/(k_s + k_t),
  // a = sqrt(r_s d) (paper eq. 2), so T - T_tool decays as exp(-H t/(m c)).
  // c = 0.2 J/kgK (1/1000 of the soil's) makes the time constant ~12 ms; the
  // law does not depend on it. The square lies 7 mm above the tip, in element
  // 1 (5 mm elements); every other element is at 0 K, so a wrong mapping shows.
  const double temperature_tool = 300.0, temperature_start = 100.0, height = 0.007;
  MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0}, test::soil(2.1, 0.2));
  ParticleStore probe;
  probe.add(materials, 0, kRadius, {}, temperature_start);
  const double mass = probe.mass[0];
  const double overlap = static_overlap(materials, mass);
  const double k_star =
      harmonic_mean(materials[0].conductivity_w_mk, materials[1].conductivity_w_mk);
  const double conductance = 2.0 * k_star * std::sqrt(kRadius * overlap);
  const double heat_capacity = mass * 0.2;
  const double time_constant = heat_capacity / conductance;
  Simulation sim = one_sphere(std::move(materials), {0.3e-3, 0.2e-3, height + kRadius - overlap},
                              {}, temperature_start, 10);
  ToolBody tool(flat_square(2.0e-3, height), 1);
  tool.element_temperature_k.assign(tool.element_count(), 0.0);
  tool.element_temperature_k[1] = temperature_tool;
  sim.set_tool(std::move(tool));

  // Run to one time constant, ending on a heat update.
  while (sim.time() < time_constant || sim.steps_since_heat() != 0)
    sim.step();
  const double temperature = sim.particles().temperature[0];

  // 1 %: explicit updates every 10 steps (2.6e-3 of the time constant) err by
  // ~0.1 % at t = tau; the overlap stays at its static value.
  const double excess = (temperature - temperature_tool) / (temperature_start - temperature_tool);
  EXPECT_TRUE(test::near_relative(excess, std::exp(-sim.time() / time_constant), 0.01));

  // The account: what the tool gave is what the particle gained (1e-9; both
  // sums of the same flows), all of it through element 1.
  const double gained = heat_capacity * (temperature - temperature_start);
  ASSERT_GT(gained, 0.0);
  EXPECT_TRUE(test::near_relative(-sim.tool_heat_j(), gained, 1e-9));
  const std::vector<double>& element_heat = sim.tool()->element_heat_w;
  EXPECT_LT(element_heat[1], 0.0);
  for (std::size_t e = 0; e < element_heat.size(); ++e)
    if (e != 1) {
      EXPECT_EQ(element_heat[e], 0.0) << "element " << e;
    }
  // The last update's flow: H (T_before - T_tool), T_before within 0.3 % of T.
  EXPECT_TRUE(
      test::near_relative(element_heat[1], conductance * (temperature - temperature_tool), 0.01));
}

TEST(ToolContactSlots, MatchByToolFrameNormal) {
  // Stored: slot 0 +z, slot 1 empty, slot 2 +x. Current: a contact near +x
  // (continues slot 2), a new one along -y (takes the lowest free slot, 1), one
  // near +z (continues slot 0), and a fourth with no slot left.
  const std::array<Vec3, kToolSlots> stored = {Vec3{0.0, 0.0, 1.0}, Vec3{}, Vec3{1.0, 0.0, 0.0}};
  const double c = std::cos(0.2), s = std::sin(0.2);
  std::vector<MeshContact> contacts(4);
  contacts[0].normal = {c, s, 0.0};
  contacts[1].normal = {0.0, -1.0, 0.0};
  contacts[2].normal = {0.0, s, c};
  contacts[3].normal = {-1.0, 0.0, 0.0};
  std::vector<ToolSlotMatch> matches(contacts.size());
  match_tool_slots(stored, contacts, matches);
  EXPECT_EQ(matches[0].slot, 2);
  EXPECT_TRUE(matches[0].continues);
  EXPECT_EQ(matches[1].slot, 1);
  EXPECT_FALSE(matches[1].continues);
  EXPECT_EQ(matches[2].slot, 0);
  EXPECT_TRUE(matches[2].continues);
  EXPECT_EQ(matches[3].slot, -1);

  // A normal turned past the threshold (cos < 0.7) is a new contact, and a
  // stored slot nobody continues is free for it.
  const std::array<Vec3, kToolSlots> one = {Vec3{0.0, 0.0, 1.0}, Vec3{}, Vec3{}};
  std::vector<MeshContact> turned(1);
  turned[0].normal = {std::sin(0.9), 0.0, std::cos(0.9)};  // cos 0.9 = 0.62
  std::vector<ToolSlotMatch> match(1);
  match_tool_slots(one, turned, match);
  EXPECT_EQ(match[0].slot, 0);
  EXPECT_FALSE(match[0].continues);
}

TEST(ToolContact, NoToolMeansNoToolState) {
  MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  Simulation sim = one_sphere(std::move(materials), {0.0, 0.0, 0.01}, {test::floor_wall(1)});
  EXPECT_EQ(sim.tool(), nullptr);
  EXPECT_EQ(sim.mutable_tool(), nullptr);
  EXPECT_THROW(sim.set_tool_pose(ToolPose{}), std::logic_error);
  sim.step();
  EXPECT_EQ(sim.tool_force(), Vec3{});
  EXPECT_EQ(sim.tool_heat_j(), 0.0);
  EXPECT_FALSE(sim.snapshot().tool.has_value());
}

TEST(ToolContact, RefusesBadToolInputs) {
  MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  Simulation sim = one_sphere(materials, {0.0, 0.0, 0.01}, {});
  // A material outside the table; element temperatures not one per element.
  EXPECT_THROW(sim.set_tool(ToolBody(flat_square(1e-3), 5)), std::invalid_argument);
  ToolBody short_rod(flat_square(1e-3), 1);
  short_rod.element_temperature_k.assign(3, 300.0);
  EXPECT_THROW(sim.set_tool(std::move(short_rod)), std::invalid_argument);
  // A particle material without a declared pair with the tool's.
  MaterialTable undeclared;
  undeclared.add(test::soil());
  undeclared.add(test::steel());
  undeclared.set_pair(0, 0, {0.5, 0.5, 0.0});
  Simulation lonely = one_sphere(std::move(undeclared), {0.0, 0.0, 0.01}, {});
  EXPECT_THROW(lonely.set_tool(ToolBody(flat_square(1e-3), 1)), std::invalid_argument);

  // One tool only; a step refuses element temperatures resized wrongly, and
  // changes nothing.
  sim.set_tool(ToolBody(flat_square(1e-3), 1));
  EXPECT_THROW(sim.set_tool(ToolBody(flat_square(1e-3), 1)), std::logic_error);
  sim.mutable_tool()->element_temperature_k.assign(7, 300.0);
  const std::uint64_t before = sim.state_hash();
  EXPECT_THROW(sim.step(), std::invalid_argument);
  EXPECT_EQ(sim.state_hash(), before);
  EXPECT_EQ(sim.step_count(), 0u);
  sim.mutable_tool()->element_temperature_k.clear();
  sim.step();
  EXPECT_EQ(sim.step_count(), 1u);
}

}  // namespace
}  // namespace cryodrill
