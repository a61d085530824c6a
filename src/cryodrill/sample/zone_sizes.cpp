#include "cryodrill/sample/zone_sizes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace cryodrill {

namespace {

// E[d^3] of a diameter uniform in [a, b].
double mean_cubed_diameter(const SizeBin& bin) {
  const double a = bin.d_min_m, b = bin.d_max_m;
  if (b <= a)
    return a * a * a;
  return (b * b * b * b - a * a * a * a) / (4.0 * (b - a));
}

}  // namespace

std::vector<SizeBin> zone_bins(const SampleZoneSettings& zone) {
  if (!zone.size_distribution.empty())
    return zone.size_distribution;
  return {SizeBin{zone.diameter_m, zone.diameter_m, 1.0}};
}

std::vector<double> number_fractions(const std::vector<SizeBin>& bins) {
  std::vector<double> fractions;
  double sum = 0.0;
  for (const SizeBin& bin : bins) {
    fractions.push_back(bin.mass_fraction / mean_cubed_diameter(bin));
    sum += fractions.back();
  }
  for (double& f : fractions)
    f /= sum;
  return fractions;
}

double mean_particle_volume(const SampleZoneSettings& zone) {
  const std::vector<SizeBin> bins = zone_bins(zone);
  const std::vector<double> fractions = number_fractions(bins);
  double mean_cubed = 0.0;
  for (std::size_t k = 0; k < bins.size(); ++k)
    mean_cubed += fractions[k] * mean_cubed_diameter(bins[k]);
  return std::numbers::pi / 6.0 * mean_cubed;
}

double smallest_diameter(const SampleZoneSettings& zone) {
  double d = zone.diameter_m > 0.0 ? zone.diameter_m : std::numeric_limits<double>::max();
  for (const SizeBin& bin : zone.size_distribution)
    d = std::min(d, bin.d_min_m);
  return d;
}

double largest_diameter(const SampleZoneSettings& zone) {
  double d = zone.diameter_m;
  for (const SizeBin& bin : zone.size_distribution)
    d = std::max(d, bin.d_max_m);
  return d;
}

double zone_volume(const SampleZoneSettings& zone) {
  return std::numbers::pi *
         (zone.radius_max_m * zone.radius_max_m - zone.radius_min_m * zone.radius_min_m) *
         (zone.depth_max_m - zone.depth_min_m);
}

int zone_particle_count(const SampleSettings& sample, const SampleZoneSettings& zone) {
  if (zone.count > 0)
    return zone.count;
  const double count =
      sample.solid_fraction_estimate * zone_volume(zone) / mean_particle_volume(zone);
  return std::max(1, static_cast<int>(std::lround(count)));
}

std::vector<double> draw_diameters(const SampleZoneSettings& zone, int count, SplitMix64& rng) {
  const std::vector<SizeBin> bins = zone_bins(zone);
  const std::vector<double> fractions = number_fractions(bins);

  // Particles per range: floor of the share, then the largest remainders.
  std::vector<int> per_bin(bins.size());
  std::vector<std::pair<double, std::size_t>> remainders;
  int assigned = 0;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const double share = fractions[k] * count;
    per_bin[k] = static_cast<int>(std::floor(share));
    assigned += per_bin[k];
    remainders.emplace_back(share - per_bin[k], k);
  }
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; assigned < count; ++k, ++assigned)
    ++per_bin[remainders[k % remainders.size()].second];

  // Diameters uniform inside each range, then a Fisher-Yates shuffle.
  std::vector<double> diameters;
  diameters.reserve(count);
  for (std::size_t k = 0; k < bins.size(); ++k)
    for (int n = 0; n < per_bin[k]; ++n)
      diameters.push_back(bins[k].d_min_m + (bins[k].d_max_m - bins[k].d_min_m) * rng.uniform());
  for (std::size_t i = diameters.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i));
    std::swap(diameters[i - 1], diameters[std::min(j, i - 1)]);
  }
  return diameters;
}

}  // namespace cryodrill
