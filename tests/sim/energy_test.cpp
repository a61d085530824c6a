// Energy of a granular gas in a box: with frictionless contacts the mechanical
// energy is kinetic plus the Hertz elastic energy 8/15 E* sqrt(R*) d^(5/2) of
// every overlap. Elastic contacts (e = 1) conserve it, damped ones (e < 1)
// never add to it.
#include <gtest/gtest.h>

#include <cmath>

#include "cryodrill/particles/random_insertion.hpp"
#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

double elastic_energy(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  const Material& m = sim.materials()[0];
  const double e_star = effective_youngs_modulus(m, m);
  double energy = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double overlap = p.radius[i] + p.radius[j] - norm(p.position[i] - p.position[j]);
      if (overlap <= 0.0)
        continue;
      const double r_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      energy += 8.0 / 15.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 2.5);
    }
  return energy;
}

double mechanical_energy(const Simulation& sim) {
  return sim.diagnostics().kinetic_energy_j + elastic_energy(sim);
}

Simulation gas(double restitution) {
  MaterialTable materials;
  materials.add(test::soil());
  materials.set_pair(0, 0, {0.0, restitution, 0.0});
  ParticleStore p;
  RegionSettings box;
  box.type = RegionType::kBox;
  box.min_m = {0.0, 0.0, 0.0};
  box.max_m = {0.01, 0.01, 0.01};
  SplitMix64 rng(5);
  for (const Vec3& x : insert_spheres(box, 300, 0.5e-3, 11)) {
    p.add(materials, 0, 0.5e-3, x, 100.0);
    p.velocity.back() = {rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
  }
  SimulationConfig config;
  config.gravity_m_s2 = {};
  config.rayleigh_fraction = 0.05;  // a small step, so the integrator error is small
  return Simulation(std::move(materials), std::move(p), {}, config);
}

TEST(Energy, ElasticFrictionlessGasConservesMechanicalEnergy) {
  Simulation sim = gas(1.0);
  const double e0 = mechanical_energy(sim);
  std::uint64_t contacts_seen = 0;
  for (int s = 0; s < 20000; ++s) {
    sim.step();
    if (s % 50 == 0)
      contacts_seen += sim.diagnostics().contacts;
  }
  // The gas must have collided for the check to mean anything.
  ASSERT_GT(contacts_seen, 100u);
  // 1e-4: velocity Verlet's energy error at 1/20 of the Rayleigh step over
  // thousands of collisions; a wrong force or missing pair gives percent-level errors.
  EXPECT_TRUE(test::near_relative(mechanical_energy(sim), e0, 1e-4));
}

TEST(Energy, DampedGasNeverGainsMechanicalEnergy) {
  Simulation sim = gas(0.5);
  double previous = mechanical_energy(sim);
  const double e0 = previous;
  for (int block = 0; block < 100; ++block) {
    for (int s = 0; s < 200; ++s)
      sim.step();
    const double e = mechanical_energy(sim);
    // Allow the integrator's 1e-6 relative jitter on the elastic part.
    EXPECT_LE(e, previous * (1.0 + 1e-6)) << "block " << block;
    previous = e;
  }
  EXPECT_LT(previous, 0.9 * e0);  // and it did dissipate
}

}  // namespace
}  // namespace cryodrill
