#include "cryodrill/sample/bed_filling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "cryodrill/particles/random_insertion.hpp"
#include "cryodrill/sample/bed_geometry.hpp"
#include "cryodrill/sample/sphere_grid.hpp"
#include "cryodrill/sample/zone_sizes.hpp"

namespace cryodrill {

namespace {

// Insertion: random tries per sphere in its layer, then in its whole band.
constexpr int kLayerAttempts = 2000;
constexpr int kBandAttempts = 20000;
// The insertion column may be at most kMaxColumn times the nominal height.
constexpr double kMaxColumn = 20.0;
// Deposition: rolling tries have lengths log-uniform in [kRollMinStep,
// kRollMaxStep] radii; a sphere rests after kRollStuckTries failed tries in a row.
constexpr double kRollMinStep = 1e-3;
constexpr double kRollMaxStep = 0.5;
constexpr int kRollStuckTries = 300;

// The band of centre radii a sphere of `radius` may take in `zone`.
struct RadialBand {
  double min = 0.0;
  double max = 0.0;
};

RadialBand centre_band(const SampleSettings& sample, const SampleZoneSettings& zone,
                       double radius) {
  return {zone.radius_min_m, std::min(zone.radius_max_m, sample.container_radius_m - radius)};
}

// Solid fraction of the bed below its free surface.
double bed_solid_fraction(const FilledBed& bed, double solid_volume, double container_radius) {
  const double height = surface_height(bed.position, bed.radius, container_radius);
  if (height <= 0.0)
    return 0.0;
  return solid_volume / (std::numbers::pi * container_radius * container_radius * height);
}

}  // namespace

FilledBed fill_sample(const SampleSettings& sample) {
  const double R = sample.container_radius_m;
  const double H = sample.height_m;
  SplitMix64 rng(sample.seed);

  // Every zone's diameters, and the solid volume they make.
  std::vector<std::vector<double>> diameters;
  double solid_volume = 0.0;
  double largest = 0.0;
  for (const SampleZoneSettings& zone : sample.zones) {
    diameters.push_back(draw_diameters(zone, zone_particle_count(sample, zone), rng));
    for (double d : diameters.back()) {
      solid_volume += std::numbers::pi / 6.0 * d * d * d;
      largest = std::max(largest, d);
    }
  }

  // The column: tall enough that every zone, in the part of its band its
  // centres may reach, is at insertion_solid_fraction or below, and never
  // below the nominal height; zone depth bands stretch with it.
  FilledBed bed;
  const double area = std::numbers::pi * R * R;
  bed.column_height_m = std::max(H, solid_volume / (sample.insertion_solid_fraction * area));
  for (std::size_t z = 0; z < sample.zones.size(); ++z) {
    const SampleZoneSettings& zone = sample.zones[z];
    const RadialBand band = centre_band(sample, zone, 0.5 * largest_diameter(zone));
    double zone_volume = 0.0;
    for (double d : diameters[z])
      zone_volume += std::numbers::pi / 6.0 * d * d * d;
    const double reach = std::numbers::pi * (band.max * band.max - band.min * band.min) *
                         (zone.depth_max_m - zone.depth_min_m) / H;
    const double height = zone_volume / (sample.insertion_solid_fraction * reach);
    if (height > kMaxColumn * H)
      throw SampleError(fmt::format(
          "sample.zone[{}] ({}): its {} particles need an insertion column {:.0f} times "
          "sample.height_m to be inserted at insertion_solid_fraction = {}; lower the count or "
          "widen the zone",
          z, zone.name, diameters[z].size(), height / H, sample.insertion_solid_fraction));
    bed.column_height_m = std::max(bed.column_height_m, height);
  }
  const double stretch = bed.column_height_m / H;
  const double column = bed.column_height_m;

  std::vector<double> all_radii;
  for (const auto& list : diameters)
    for (double d : list)
      all_radii.push_back(0.5 * d);
  SphereGrid grid({-R, -R, 0.0}, {R, R, column}, all_radii);

  // A try: a random centre in the zone's band of radii and in [z_lo, z_hi].
  const auto try_place = [&](int zone_index, double radius, double z_lo, double z_hi,
                             int attempts) {
    const SampleZoneSettings& zone = sample.zones[zone_index];
    const RadialBand band = centre_band(sample, zone, radius);
    z_lo = std::max(z_lo, radius);
    z_hi = std::min(z_hi, column - radius);
    if (band.max < band.min || z_hi < z_lo)
      return false;
    const double a2 = band.min * band.min, b2 = band.max * band.max;
    for (int n = 0; n < attempts; ++n) {
      const double rho = std::sqrt(a2 + (b2 - a2) * rng.uniform());
      const double angle = 2.0 * std::numbers::pi * rng.uniform();
      const Vec3 x = {rho * std::cos(angle), rho * std::sin(angle),
                      z_lo + (z_hi - z_lo) * rng.uniform()};
      if (!grid.is_free(x, radius))
        continue;
      grid.insert(static_cast<std::uint32_t>(bed.position.size()), x, radius);
      bed.position.push_back(x);
      bed.radius.push_back(radius);
      bed.zone.push_back(zone_index);
      return true;
    }
    return false;
  };

  // Insertion layer by layer; each zone's quota in a layer follows the
  // layer's share of the zone's (stretched) band of heights.
  const double layer = std::max(2.0 * largest, column / 400.0);
  const int layers = std::max(1, static_cast<int>(std::ceil(column / layer)));
  std::vector<std::size_t> next(sample.zones.size(), 0);
  struct Pending {
    int zone;
    double diameter;
  };
  std::vector<Pending> carried;
  for (int l = 0; l < layers; ++l) {
    const double lo = l * layer, hi = std::min(column, (l + 1) * layer);
    std::vector<Pending> batch = std::move(carried);
    carried.clear();
    for (std::size_t z = 0; z < sample.zones.size(); ++z) {
      const SampleZoneSettings& zone = sample.zones[z];
      const double band_lo = (H - zone.depth_max_m) * stretch;
      const double band_hi = (H - zone.depth_min_m) * stretch;
      const double share = std::clamp((hi - band_lo) / (band_hi - band_lo), 0.0, 1.0);
      const std::size_t until =
          l + 1 == layers ? diameters[z].size()
                          : static_cast<std::size_t>(std::llround(share * diameters[z].size()));
      for (; next[z] < until; ++next[z])
        batch.push_back({static_cast<int>(z), diameters[z][next[z]]});
    }
    std::stable_sort(batch.begin(), batch.end(),
                     [](const Pending& a, const Pending& b) { return a.diameter > b.diameter; });
    for (const Pending& p : batch) {
      const SampleZoneSettings& zone = sample.zones[p.zone];
      const double z_lo = std::max(lo, (H - zone.depth_max_m) * stretch);
      const double z_hi = std::min(hi, (H - zone.depth_min_m) * stretch);
      if (z_hi <= z_lo || !try_place(p.zone, 0.5 * p.diameter, z_lo, z_hi, kLayerAttempts))
        carried.push_back(p);
    }
  }

  // What found no room in its layer gets its zone's whole band.
  std::vector<int> missing(sample.zones.size(), 0);
  for (const Pending& p : carried) {
    const SampleZoneSettings& zone = sample.zones[p.zone];
    if (!try_place(p.zone, 0.5 * p.diameter, (H - zone.depth_max_m) * stretch,
                   (H - zone.depth_min_m) * stretch, kBandAttempts))
      ++missing[p.zone];
  }
  for (std::size_t z = 0; z < sample.zones.size(); ++z) {
    if (missing[z] > 0)
      throw SampleError(
          fmt::format("sample.zone[{}] ({}): only {} of {} particles fit without overlap at "
                      "insertion_solid_fraction = {}; lower it (the insertion column gets taller)",
                      z, sample.zones[z].name, diameters[z].size() - missing[z],
                      diameters[z].size(), sample.insertion_solid_fraction));
  }
  bed.inserted_solid_fraction = solid_volume / (area * column);

  if (!sample.deposition) {
    bed.deposited_solid_fraction = bed_solid_fraction(bed, solid_volume, R);
    return bed;
  }

  // Deposition, one sphere at a time from the lowest up: a sphere falls
  // straight down onto what lies under it, then rolls: it tries random moves
  // into the lower half-space (isotropic directions, lengths log-uniform in
  // [kRollMinStep, kRollMaxStep] radii), keeps the overlap-free ones and falls
  // again after each, and rests once kRollStuckTries tries in a row failed.
  std::vector<std::uint32_t> order(bed.position.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return bed.position[a].z < bed.position[b].z;
  });
  const auto gaussian = [&rng] {
    const double u = 1.0 - rng.uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * rng.uniform());
  };
  const auto fall = [&](std::uint32_t i) {
    Vec3 x = bed.position[i];
    const double radius = bed.radius[i];
    const double landing = grid.drop_height(x, radius, i, radius);
    // Rounding may leave the landing point a hair inside the support.
    for (double lift = 0.0; lift <= 1e-6 * radius;
         lift = lift == 0.0 ? 1e-12 * radius : 10.0 * lift) {
      const Vec3 candidate = {x.x, x.y, std::min(x.z, landing + lift)};
      if (grid.is_free(candidate, radius, i)) {
        bed.position[i] = candidate;
        grid.move(i, candidate);
        return;
      }
    }
  };
  const double log_step_ratio = std::log(kRollMinStep / kRollMaxStep);
  for (const std::uint32_t i : order) {
    const double radius = bed.radius[i];
    const RadialBand band = centre_band(sample, sample.zones[bed.zone[i]], radius);
    fall(i);
    for (int stuck = 0; stuck < kRollStuckTries;) {
      const Vec3 direction = {gaussian(), gaussian(), -std::abs(gaussian())};
      const double length = kRollMaxStep * radius * std::exp(log_step_ratio * rng.uniform());
      const Vec3 x = bed.position[i] + (length / norm(direction)) * direction;
      const double rho = std::hypot(x.x, x.y);
      if (x.z >= radius && rho >= band.min && rho <= band.max && grid.is_free(x, radius, i)) {
        bed.position[i] = x;
        grid.move(i, x);
        fall(i);
        stuck = 0;
      } else {
        ++stuck;
      }
    }
  }
  bed.deposited_solid_fraction = bed_solid_fraction(bed, solid_volume, R);
  return bed;
}

double max_overlap_ratio(const std::vector<Vec3>& position, const std::vector<double>& radius,
                         double container_radius_m) {
  if (position.empty())
    return 0.0;
  double reach = 0.0, top = 0.0;
  for (std::size_t i = 0; i < position.size(); ++i) {
    reach = std::max(reach, radius[i]);
    top = std::max(top, position[i].z + radius[i]);
  }
  const double R = container_radius_m + reach;
  SphereGrid grid({-R, -R, -reach}, {R, R, top}, radius);
  for (std::size_t i = 0; i < position.size(); ++i)
    grid.insert(static_cast<std::uint32_t>(i), position[i], radius[i]);

  double worst = -std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < position.size(); ++i) {
    const Vec3& x = position[i];
    const double r = radius[i];
    // The walls: the floor and the cylinder.
    worst = std::max(worst, (r - x.z) / r);
    worst = std::max(worst, (std::hypot(x.x, x.y) + r - container_radius_m) / r);
    // Other spheres that overlap this one.
    grid.for_each_overlap(x, r, static_cast<std::uint32_t>(i),
                          [&](std::uint32_t j, double overlap) {
                            worst = std::max(worst, overlap / std::min(r, radius[j]));
                          });
  }
  return worst;
}

}  // namespace cryodrill
