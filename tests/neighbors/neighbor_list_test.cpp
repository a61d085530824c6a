// The pair list against brute force, for a bed mixing the paper's 1.0 mm and
// 3.6 mm spheres, and the survival of contact history across rebuilds.
#include "cryodrill/neighbors/neighbor_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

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

// Brute force: every pair (i < j) whose gap is below the skin.
std::set<std::pair<std::uint32_t, std::uint32_t>> pairs_within(const ParticleStore& p,
                                                               double skin) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double reach = p.radius[i] + p.radius[j] + skin;
      if (norm2(p.position[i] - p.position[j]) < reach * reach)
        pairs.insert({i, j});
    }
  return pairs;
}

// A list of the bed (skin 0.2 mm) in blocks of `axes` axes, with the pairs
// of the flagged particles selected.
NeighborList selected_list(const ParticleStore& p, int axes,
                           std::span<const std::uint8_t> flagged) {
  NeighborList list;
  list.set_block_axes(axes);
  list.build(p, 0.2e-3);
  list.select(flagged);
  return list;
}

TEST(NeighborList, ListsExactlyThePairsWithinTheSkin) {
  const MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  const ParticleStore p = mixed_bed(materials);
  const double skin = 0.2e-3;
  const std::set<std::pair<std::uint32_t, std::uint32_t>> expected = pairs_within(p, skin);
  std::size_t mixed = 0;
  for (const auto& [i, j] : expected)
    mixed += p.radius[i] != p.radius[j];
  ASSERT_GT(mixed, 20u);  // the test covers small-large pairs
  // The same pairs however many axes are cut into blocks.
  for (const int axes : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(axes) + " block axes");
    NeighborList list;
    list.set_block_axes(axes);
    list.build(p, skin);
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
    list.for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t) {
      EXPECT_TRUE(listed.insert({std::min(i, j), std::max(i, j)}).second) << "listed twice";
    });
    EXPECT_GT(list.block_count(), 2);
    EXPECT_EQ(listed, expected);
  }
}

// The blocks' safety: a pass runs the blocks of one colour at the same time,
// so no particle may be written (be either particle of a visited pair) from
// two blocks of one colour; the colours come one after the other, and a
// thread's share (what it visits between two end_block calls) lies in one
// colour. Checked on both passes, all pairs and a selection, for slabs and
// for blocks in two and three axes.
TEST(NeighborList, NoTwoBlocksOfOneColourShareAParticle) {
  const MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  const ParticleStore p = mixed_bed(materials);
  std::vector<std::uint8_t> flagged(p.size());
  for (std::uint32_t i = 0; i < p.size(); ++i)
    flagged[i] = p.position[i].z > 0.008 && p.position[i].x > -0.005 ? 1 : 0;
  for (const int axes : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(axes) + " block axes");
    const NeighborList list = selected_list(p, axes, flagged);
    for (const bool selected : {false, true}) {
      SCOPED_TRACE(selected ? "selected pairs" : "all pairs");
      std::vector<int> colour_of(static_cast<std::size_t>(list.block_count()), -1);
      for (int colour = 0; colour < NeighborList::kColours; ++colour)
        for (const std::uint32_t b :
             selected ? list.selected_colour_blocks(colour) : list.colour_blocks(colour))
          colour_of[b] = colour;
      std::vector<std::int64_t> writer(p.size(), -1);  // the block that wrote it, this colour
      int colour = -1, share_colour = -1;
      std::size_t pairs = 0, clashes = 0, out_of_order = 0, mixed_shares = 0;
      std::set<int> colours;
      auto touch = [&](std::uint32_t i, std::uint32_t block) {
        if (writer[i] >= 0 && writer[i] != block && colour_of[writer[i]] == colour)
          ++clashes;
        writer[i] = block;
      };
      auto pair = [&](std::uint32_t i, std::uint32_t j, std::uint32_t) {
        const std::uint32_t block = list.block_of(i);  // the row's particle owns the pair
        ASSERT_GE(colour_of[block], 0) << "a block the pass does not list";
        out_of_order += colour_of[block] < colour ? 1 : 0;
        colour = colour_of[block];
        mixed_shares += share_colour >= 0 && share_colour != colour ? 1 : 0;
        share_colour = colour;
        colours.insert(colour);
        touch(i, block);
        touch(j, block);
        ++pairs;
      };
      auto end_block = [&] { share_colour = -1; };
      if (selected)
        list.for_each_selected_pair(flagged, pair, end_block);
      else
        list.for_each_pair(pair, end_block);
      EXPECT_EQ(pairs, selected ? list.selected_pair_count() : list.pair_count());
      EXPECT_EQ(clashes, 0u);
      EXPECT_EQ(out_of_order, 0u);
      EXPECT_EQ(mixed_shares, 0u);
      // Not vacuous: one axis has the two slab colours, three axes many.
      if (axes == 1) {
        EXPECT_EQ(colours.size(), 2u);
      } else if (axes == 3) {
        EXPECT_GE(colours.size(), 12u);
      }
    }
  }
}

TEST(NeighborList, RebuildAfterAFewMovedIsTheFullBuildRowForRow) {
  // A fifth of the mixed bed moves, some far (across slabs and size-level
  // cells), the rest stays put: the rebuild that keeps the old pairs of two
  // unmoved spheres (at most 85 % moved) must give exactly the list a fresh
  // full build gives, and the pairs brute force finds. The carried spring of
  // an unmoved pair survives.
  const MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  ParticleStore p = mixed_bed(materials);
  const double skin = 0.2e-3;
  NeighborList kept;
  kept.build(p, skin);
  const NeighborList::Snapshot before = kept.snapshot();
  // A spring on one pair of two unmoved spheres (both have indices not
  // divisible by 5, so neither moves below).
  std::uint32_t spring_i = 0, spring_j = 0;
  for (std::uint32_t i = 1; i < p.size() && spring_j == 0; ++i)
    for (std::uint32_t q = before.row_start[i]; q < before.row_start[i + 1]; ++q)
      if (i % 5 != 0 && before.partner[q] % 5 != 0) {
        kept.tangential[q] = {1e-7, 0.0, 0.0};
        spring_i = i;
        spring_j = before.partner[q];
        break;
      }
  ASSERT_NE(spring_j, 0u);
  for (std::uint32_t i = 0; i < p.size(); i += 5)
    p.position[i] +=
        Vec3{(i % 3 == 0 ? 2.0 : 0.3) * skin, -0.2 * skin, (i % 7 == 0 ? 3.0e-3 : 0.0)};
  kept.build(p, skin);
  NeighborList fresh;
  fresh.build(p, skin);

  const NeighborList::Snapshot a = kept.snapshot(), b = fresh.snapshot();
  EXPECT_EQ(a.row_start, b.row_start);
  EXPECT_EQ(a.partner, b.partner);
  EXPECT_EQ(a.block_start, b.block_start);
  EXPECT_EQ(a.block_particles, b.block_particles);
  EXPECT_EQ(a.block_dims, b.block_dims);
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  kept.for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
    listed.insert({std::min(i, j), std::max(i, j)});
    if ((i == spring_i && j == spring_j) || (i == spring_j && j == spring_i)) {
      EXPECT_EQ(std::abs(kept.tangential[pair].x), 1e-7);
    }
  });
  EXPECT_EQ(listed, pairs_within(p, skin));
  EXPECT_NE(a.partner, before.partner);  // the moves changed the list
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

// The selected pairs in the order a pass visits them.
std::vector<std::uint32_t> selected_pairs(const NeighborList& list,
                                          std::span<const std::uint8_t> flagged) {
  std::vector<std::uint32_t> visited;
  list.for_each_selected_pair(
      flagged, [&](std::uint32_t, std::uint32_t, std::uint32_t pair) { visited.push_back(pair); });
  return visited;
}

// The runs of a colour's blocks that the threads own: consecutive, in thread
// order, covering the colour, each cut at the block boundary nearest its
// share of the pairs, so no thread's run is further from its share than
// half the largest block on either side.
TEST(NeighborList, EachThreadOwnsTheRunNearestItsShareOfPairs) {
  auto runs = [](const std::vector<std::uint64_t>& pairs_before, int threads) {
    std::vector<std::pair<int, int>> out;
    for (int t = 0; t < threads; ++t)
      out.push_back(NeighborList::thread_blocks(
          pairs_before, 0, static_cast<int>(pairs_before.size()) - 1, t, threads));
    return out;
  };
  using Runs = std::vector<std::pair<int, int>>;
  // Blocks of 10, 10, 10, 10 pairs.
  EXPECT_EQ(runs({0, 10, 20, 30, 40}, 2), (Runs{{0, 2}, {2, 4}}));
  EXPECT_EQ(runs({0, 10, 20, 30, 40}, 4), (Runs{{0, 1}, {1, 2}, {2, 3}, {3, 4}}));
  // 40, 30, 30: half is 50, nearer the boundary at 40 than at 70.
  EXPECT_EQ(runs({0, 40, 70, 100}, 2), (Runs{{0, 1}, {1, 3}}));
  // 30, 30, 40: nearer 60 than 30.
  EXPECT_EQ(runs({0, 30, 60, 100}, 2), (Runs{{0, 2}, {2, 3}}));
  // More threads than blocks: some own none, all blocks are owned once (a
  // share halfway between two boundaries takes the later).
  EXPECT_EQ(runs({0, 50, 100}, 4), (Runs{{0, 1}, {1, 1}, {1, 2}, {2, 2}}));
  // Part of a longer list (a colour after another): the cuts stay inside it.
  const std::vector<std::uint64_t> list{0, 7, 17, 27, 37, 47};
  EXPECT_EQ(NeighborList::thread_blocks(list, 1, 5, 0, 2), std::pair(1, 3));
  EXPECT_EQ(NeighborList::thread_blocks(list, 1, 5, 1, 2), std::pair(3, 5));

  std::uint32_t state = 99;  // a small LCG, the same on every machine
  auto next = [&state] { return state = state * 1664525u + 1013904223u; };
  for (int round = 0; round < 50; ++round) {
    std::vector<std::uint64_t> pairs_before{0};
    std::uint64_t largest = 0;
    const int blocks = 1 + static_cast<int>(next() % 40);
    for (int k = 0; k < blocks; ++k) {
      const std::uint64_t pairs = next() % 200;  // empty blocks too
      largest = std::max(largest, pairs);
      pairs_before.push_back(pairs_before.back() + pairs);
    }
    const double total = static_cast<double>(pairs_before.back());
    for (int threads = 1; threads <= 9; ++threads) {
      const Runs r = runs(pairs_before, threads);
      ASSERT_EQ(r.front().first, 0);
      ASSERT_EQ(r.back().second, blocks);
      for (int t = 0; t < threads; ++t) {
        ASSERT_LE(r[t].first, r[t].second);
        if (t > 0) {
          ASSERT_EQ(r[t].first, r[t - 1].second) << "runs are consecutive";
        }
        const double start = static_cast<double>(pairs_before[r[t].first]);
        EXPECT_LE(std::abs(start - total * t / threads), 0.5 * static_cast<double>(largest) + 1.0)
            << "round " << round << ", thread " << t << " of " << threads;
      }
    }
  }
}

// The passes inside a parallel region of more threads than cores: every
// pair is visited once, and every block ends once, whichever thread takes
// it (a thread done with its own run takes the others').
TEST(NeighborList, EveryPairOnceOnEightThreads) {
  const MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  const ParticleStore p = mixed_bed(materials);
  std::vector<std::uint8_t> flagged(p.size());
  for (std::uint32_t i = 0; i < p.size(); ++i)
    flagged[i] = p.position[i].z > 0.008 ? 1 : 0;
  for (const int axes : {1, 3}) {
    SCOPED_TRACE(std::to_string(axes) + " block axes");
    const NeighborList list = selected_list(p, axes, flagged);
    for (const bool selected : {false, true}) {
      SCOPED_TRACE(selected ? "selected pairs" : "all pairs");
      std::vector<std::atomic<int>> visits(list.pair_count());
      std::atomic<int> blocks_ended{0};
      auto visit = [&](std::uint32_t, std::uint32_t, std::uint32_t pair) { ++visits[pair]; };
      auto end_block = [&] { ++blocks_ended; };
      for (int pass = 0; pass < 3; ++pass) {  // the runs are set again by each pass
#pragma omp parallel num_threads(8)
        {
          if (selected)
            list.for_each_selected_pair(flagged, visit, end_block);
          else
            list.for_each_pair(visit, end_block);
        }
      }
      std::size_t visited = 0, wrong = 0;
      for (std::uint32_t pair = 0; pair < visits.size(); ++pair) {
        const int v = visits[pair];
        visited += v > 0 ? 1 : 0;
        wrong += v != 0 && v != 3 ? 1 : 0;
        if (!selected)
          wrong += v != 3 ? 1 : 0;
      }
      EXPECT_EQ(wrong, 0u);
      EXPECT_EQ(visited, selected ? list.selected_pair_count() : list.pair_count());
      std::size_t blocks = 0;
      for (int colour = 0; colour < NeighborList::kColours; ++colour)
        blocks += selected ? list.selected_colour_blocks(colour).size()
                           : list.colour_blocks(colour).size();
      EXPECT_EQ(blocks_ended, static_cast<int>(3 * blocks));
    }
  }
}

TEST(NeighborList, UpdatedSelectionIsTheFreshSelectionPairForPair) {
  // The dynamic domain's pattern: the lower part of the mixed bed frozen,
  // then rounds of a few flags changing (sleepers, particles passing the
  // floor), each one's selection updated from the changes only. After each
  // round the updated list must visit the pairs a fresh select visits, in the
  // same order, with the same count, and the pairs brute force says have a
  // flagged particle.
  const MaterialTable materials = test::soil_and_steel({0.5, 0.5, 0.0});
  const ParticleStore p = mixed_bed(materials);
  NeighborList updated;
  updated.build(p, 0.2e-3);
  std::vector<std::uint8_t> flagged(p.size());
  for (std::uint32_t i = 0; i < p.size(); ++i)
    flagged[i] = p.position[i].z > 0.008 ? 1 : 0;
  updated.select(flagged);
  std::uint32_t state = 12345;  // a small LCG: the rounds are the same on every machine
  auto next = [&state] { return state = state * 1664525u + 1013904223u; };
  for (int round = 0; round < 40; ++round) {
    std::vector<std::uint32_t> changed;
    const std::uint32_t count = 1 + next() % (round % 10 == 9 ? 400 : 12);
    for (std::uint32_t c = 0; c < count; ++c) {
      const std::uint32_t i = next() % p.size();
      if (std::find(changed.begin(), changed.end(), i) != changed.end())
        continue;
      flagged[i] ^= 1;
      changed.push_back(i);
    }
    updated.update_selection(flagged, changed);
    NeighborList fresh;
    fresh.build(p, 0.2e-3);
    fresh.select(flagged);
    const std::vector<std::uint32_t> expected = selected_pairs(fresh, flagged);
    ASSERT_EQ(selected_pairs(updated, flagged), expected) << "round " << round;
    ASSERT_EQ(updated.selected_pair_count(), expected.size()) << "round " << round;
    // The blocks' pair counts too, by which the threads share them out.
    ASSERT_TRUE(std::ranges::equal(updated.selected_pairs_before(), fresh.selected_pairs_before()))
        << "round " << round;
    std::size_t with_flag = 0;
    for (const auto& [i, j] : pairs_within(p, 0.2e-3))
      with_flag += (flagged[i] != 0 || flagged[j] != 0) ? 1 : 0;
    ASSERT_EQ(expected.size(), with_flag) << "round " << round;
  }
  // A build clears the selection; an update then selects afresh.
  updated.build(p, 0.2e-3);
  EXPECT_TRUE(selected_pairs(updated, flagged).empty());
  updated.update_selection(flagged, {});
  EXPECT_EQ(updated.selected_pair_count(), selected_pairs(updated, flagged).size());
  EXPECT_GT(updated.selected_pair_count(), 0u);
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
