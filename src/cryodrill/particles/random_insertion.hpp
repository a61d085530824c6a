// Random sequential insertion: places equal spheres at uniformly random
// positions inside a region, rejecting any that would overlap one already
// placed, until the requested count is reached or the attempts run out.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cryodrill/math/vec3.hpp"
#include "cryodrill/particles/region.hpp"

namespace cryodrill {

class InsertionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A 64-bit generator with a portable stream (SplitMix64), so that a seed gives
// the same bed with every compiler and standard library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();  // [0, 1) with 53 random bits
  std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

// Centres of `count` non-overlapping spheres of `radius_m` inside `region`
// (the whole sphere inside). Throws InsertionError when fewer fit in
// 200 x count attempts, saying how many did.
std::vector<Vec3> insert_spheres(const RegionSettings& region, int count, double radius_m,
                                 std::uint64_t seed);

}  // namespace cryodrill
