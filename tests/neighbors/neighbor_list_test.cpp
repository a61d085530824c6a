// The pair list against brute force, for a bed mixing the paper's 1.0 mm and
// 3.6 mm spheres, and the survival of contact history across rebuilds.
#include "cryodrill/neighbors/neighbor_list.hpp"

#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "cryodrill/particles/random_insertion.hpp"
#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

ParticleStore mixed_bed(const MaterialTable& materials) {
  ParticleStore p;
  RegionSettings region;
  region.radius_m = 0.015;
  region.min_m.z = 0.0;
  region.max_m.z = 0.02;
  for (const Vec3& x : insert_spheres(region, 3000, 0.5e-3, 3))
    p.add(materials, 0, 0.5e-3, x, 100.0);
  region.min_m.z = 0.02;
  region.max_m.z = 0.04;
  for (const Vec3& x : insert_spheres(region, 120, 1.8e-3, 4))
    p.add(materials, 0, 1.8e-3, x, 100.0);
  // Squeeze the bed so particles overlap and pairs span the size levels.
  for (Vec3& x : p.position)
    x.z *= 0.55;
  return p;
}

TEST(NeighborList, ListsExactlyThePairsWithinTheSkin) {
  const MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  const ParticleStore p = mixed_bed(materials);
  const double skin = 0.2e-3;
  NeighborList list;
  list.build(p, skin);

  std::set<std::pair<std::uint32_t, std::uint32_t>> expected, listed;
  std::size_t mixed = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double reach = p.radius[i] + p.radius[j] + skin;
      if (norm2(p.position[i] - p.position[j]) < reach * reach) {
        expected.insert({i, j});
        mixed += p.radius[i] != p.radius[j];
      }
    }
  list.for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t) {
    EXPECT_TRUE(listed.insert({std::min(i, j), std::max(i, j)}).second) << "listed twice";
  });
  ASSERT_GT(mixed, 20u);  // the test covers small-large pairs
  EXPECT_GT(list.slab_count(), 2);
  EXPECT_EQ(listed, expected);
}

TEST(NeighborList, RebuildIsRequestedAfterHalfTheSkin) {
  const MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  ParticleStore p = mixed_bed(materials);
  const double skin = 0.2e-3;
  NeighborList list;
  list.build(p, skin);
  p.position[17].x += 0.49 * skin;
  EXPECT_FALSE(list.needs_rebuild(p));
  p.position[17].x += 0.02 * skin;
  EXPECT_TRUE(list.needs_rebuild(p));
}

TEST(NeighborList, TangentialHistorySurvivesRebuild) {
  // A sphere held against a floor by gravity while it is dragged sideways:
  // the static friction spring must not reset when the list is rebuilt.
  MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  ParticleStore p;
  const double r = 0.5e-3;
  p.add(materials, 0, r, {0.0, 0.0, r}, 100.0);
  p.add(materials, 0, r, {0.0, 0.0, 3.0 * r - 1e-7}, 100.0);
  Simulation sim(std::move(materials), std::move(p), {test::floor_wall(1)}, {});
  sim.run_until(0.01);
  // Shear the upper sphere slowly; record its spring before and after a rebuild.
  auto& v = sim.mutable_particles().velocity;
  const std::uint64_t builds = sim.neighbors().build_count();
  for (int s = 0; s < 5; ++s) {
    v[1].x = 1e-3;
    sim.step();
  }
  ASSERT_EQ(sim.neighbors().build_count(), builds);
  const Vec3 before = sim.neighbors().tangential[0];
  ASSERT_GT(norm(before), 0.0);
  // Force a rebuild: shift both spheres sideways together by more than half
  // the skin, which leaves their contact unchanged.
  sim.mutable_particles().position[0].y += 0.6 * sim.skin();
  sim.mutable_particles().position[1].y += 0.6 * sim.skin();
  sim.step();
  ASSERT_GT(sim.neighbors().build_count(), builds);
  // After one more step the spring grew by about v dt, it did not restart at 0.
  EXPECT_GT(norm(sim.neighbors().tangential[0]), 0.9 * norm(before));
}

}  // namespace
}  // namespace cryodrill
