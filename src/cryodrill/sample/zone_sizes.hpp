// The sizes of a zone's particles: one diameter, or a size distribution given
// as mass fractions of diameter ranges (the form of the paper's Table 1).
//
// Within a range the diameter is uniform, so a range [a, b] has the mean
// sphere volume pi/6 E[d^3] with E[d^3] = (b^4 - a^4) / (4 (b - a)). Mass
// fractions become number fractions through those mean volumes (all of a
// zone's particles share one density). Draws are stratified: each range gets
// the number of particles its number fraction asks for (largest remainder),
// so the split by range is exact and only the diameters inside a range are random.
#pragma once

#include <vector>

#include "cryodrill/particles/random_insertion.hpp"
#include "cryodrill/scenario/settings.hpp"

namespace cryodrill {

// The zone's ranges: its size distribution, or one range [d, d].
std::vector<SizeBin> zone_bins(const SampleZoneSettings& zone);

// Number fraction of each range (sums to 1).
std::vector<double> number_fractions(const std::vector<SizeBin>& bins);

// Mean particle volume of the zone, m^3.
double mean_particle_volume(const SampleZoneSettings& zone);

double smallest_diameter(const SampleZoneSettings& zone);
double largest_diameter(const SampleZoneSettings& zone);

// Volume of the zone's band in the nominal sample, m^3.
double zone_volume(const SampleZoneSettings& zone);

// The zone's particle count: `count`, or when it is 0,
// solid_fraction_estimate x zone volume / mean particle volume (rounded).
int zone_particle_count(const SampleSettings& sample, const SampleZoneSettings& zone);

// `count` diameters, stratified by range and shuffled, m.
std::vector<double> draw_diameters(const SampleZoneSettings& zone, int count, SplitMix64& rng);

}  // namespace cryodrill
