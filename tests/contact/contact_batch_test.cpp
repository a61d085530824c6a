// The batched contact law against the law on one contact at a time: the batch
// exists only to be faster, so each of its contacts must get the same bits.
#include "cryodrill/contact/contact_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

struct Contact {
  ContactKinematics kinematics;
  PairConstants pair;
  Vec3 history;
};

Vec3 random_vector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {scale * u(rng), scale * u(rng), scale * u(rng)};
}

// Soil contacts as a packed bed has them: overlaps of 1e-8 to 1e-5 m, speeds
// from creeping to thrown, springs from none to past the friction cap, and
// every fourth pair with rolling resistance.
std::vector<Contact> random_contacts(std::size_t count) {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const PairConstants plain = test::soil_and_steel({0.5, 0.5}).pair(0, 0);
  const PairConstants rolling = test::soil_and_steel({0.5, 0.5, 0.1}).pair(0, 0);
  std::vector<Contact> contacts;
  for (std::size_t k = 0; k < count; ++k) {
    Contact c;
    const Vec3 direction = random_vector(rng, 1.0);
    c.kinematics.normal = (1.0 / norm(direction)) * direction;
    c.kinematics.overlap = std::pow(10.0, -8.0 + 3.0 * u(rng));
    c.kinematics.relative_velocity = random_vector(rng, std::pow(10.0, -4.0 + 4.0 * u(rng)));
    c.kinematics.relative_angular_velocity = random_vector(rng, 100.0 * u(rng));
    c.kinematics.effective_radius = 0.25e-3 + 0.65e-3 * u(rng);
    c.kinematics.effective_mass = 1e-6 + 4e-5 * u(rng);
    c.pair = k % 4 == 3 ? rolling : plain;
    // A fresh contact (no spring) every fifth; else a spring of 1e-9 to 1e-5 m,
    // not in the tangent plane (the law rotates it there).
    c.history = k % 5 == 0 ? Vec3{} : random_vector(rng, std::pow(10.0, -9.0 + 4.0 * u(rng)));
    contacts.push_back(c);
  }
  return contacts;
}

void expect_same_bits(const Vec3& batched, const Vec3& alone, const char* what, std::size_t k) {
  EXPECT_EQ(batched.x, alone.x) << what << " x of contact " << k;
  EXPECT_EQ(batched.y, alone.y) << what << " y of contact " << k;
  EXPECT_EQ(batched.z, alone.z) << what << " z of contact " << k;
}

TEST(ContactBatch, EachContactGetsTheBitsOfTheLawAlone) {
  // A full batch and a part-filled one (37: the vector loop's remainder too).
  const double dt = 5.9e-6;
  for (const std::size_t size : {ContactBatch::kCapacity, std::size_t{37}}) {
    const std::vector<Contact> contacts = random_contacts(size);
    ContactBatch batch;
    for (const Contact& c : contacts)
      batch.add(c.kinematics, c.pair, c.history);
    ASSERT_EQ(batch.size, size);
    batch.evaluate(dt);

    std::size_t sliding = 0, sticking = 0, rolling = 0;
    for (std::size_t k = 0; k < size; ++k) {
      const Contact& c = contacts[k];
      const ContactResult alone = hertz_mindlin(c.kinematics, c.pair, c.history, dt);
      expect_same_bits(batch.force.get(k), alone.force, "force", k);
      expect_same_bits(batch.tangential_force.get(k), alone.tangential_force, "tangential force",
                       k);
      expect_same_bits(batch.rolling_torque.get(k), alone.rolling_torque, "rolling torque", k);
      expect_same_bits(batch.spring.get(k), alone.tangential_displacement, "spring", k);
      EXPECT_EQ(batch.contact_radius[k], alone.contact_radius) << "contact " << k;

      // Count the regimes, so that the comparison is known to cover them.
      const double normal_force = dot(alone.force, c.kinematics.normal);
      const double cap = c.pair.friction * std::max(normal_force, 0.0);
      (norm(alone.tangential_force) > (1.0 - 1e-12) * cap ? sliding : sticking) += 1;
      rolling += norm2(alone.rolling_torque) > 0.0 ? 1 : 0;
    }
    EXPECT_GE(sliding, size / 8) << "too few sliding contacts to test the friction cap";
    EXPECT_GE(sticking, size / 8) << "too few sticking contacts to test the spring";
    EXPECT_GE(rolling, size / 8) << "too few contacts with rolling resistance";
  }
}

}  // namespace
}  // namespace cryodrill
