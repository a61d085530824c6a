#include "cryodrill/plot/color_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cryodrill::plot {

namespace {

constexpr Rgb from_hex(unsigned hex) {
  return {static_cast<double>((hex >> 16) & 0xff) / 255.0,
          static_cast<double>((hex >> 8) & 0xff) / 255.0, static_cast<double>(hex & 0xff) / 255.0};
}

// viridis(11) from R's viridisLite: the stops at t = k / 10.
constexpr std::array<Rgb, 11> kViridis = {
    from_hex(0x440154), from_hex(0x482576), from_hex(0x414487), from_hex(0x35608D),
    from_hex(0x2A788E), from_hex(0x21908C), from_hex(0x22A884), from_hex(0x43BF71),
    from_hex(0x7AD151), from_hex(0xBBDF27), from_hex(0xFDE725),
};

// matplotlib's tab10.
constexpr std::array<Rgb, 10> kSeries = {
    from_hex(0x1f77b4), from_hex(0xff7f0e), from_hex(0x2ca02c), from_hex(0xd62728),
    from_hex(0x9467bd), from_hex(0x8c564b), from_hex(0xe377c2), from_hex(0x7f7f7f),
    from_hex(0xbcbd22), from_hex(0x17becf),
};

}  // namespace

Rgb viridis(double t) {
  if (!std::isfinite(t))
    return {0.5, 0.5, 0.5};
  t = std::clamp(t, 0.0, 1.0);

  // The stop below t and the fraction of the way to the next one.
  const double position = t * static_cast<double>(kViridis.size() - 1);
  const std::size_t below = std::min(static_cast<std::size_t>(position), kViridis.size() - 2);
  const double fraction = position - static_cast<double>(below);
  const Rgb& a = kViridis[below];
  const Rgb& b = kViridis[below + 1];
  return {a.r + fraction * (b.r - a.r), a.g + fraction * (b.g - a.g), a.b + fraction * (b.b - a.b)};
}

Rgb series_color(std::size_t index) {
  return kSeries[index % kSeries.size()];
}

}  // namespace cryodrill::plot
