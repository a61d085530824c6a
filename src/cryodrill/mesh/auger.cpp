#include "cryodrill/mesh/auger.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cryodrill/mesh/stl.hpp"

namespace cryodrill {

namespace {

constexpr double kPi = std::numbers::pi;

// Builds one closed part: vertices by index, quads split into two triangles.
// Every face is given anticlockwise seen from outside the part.
class PartBuilder {
 public:
  std::uint32_t vertex(const Vec3& p) {
    mesh_.vertices.push_back(p);
    return static_cast<std::uint32_t>(mesh_.vertices.size() - 1);
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh_.triangles.push_back({a, b, c});
  }
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    triangle(a, b, c);
    triangle(a, c, d);
  }
  // A ring of `segments` vertices at `radius`, height z, starting at angle 0.
  std::vector<std::uint32_t> ring(int segments, double radius, double z) {
    std::vector<std::uint32_t> ids(segments);
    for (int i = 0; i < segments; ++i) {
      const double angle = 2.0 * kPi * i / segments;
      ids[i] = vertex({radius * std::cos(angle), radius * std::sin(angle), z});
    }
    return ids;
  }
  TriangleMesh take() { return std::move(mesh_); }

 private:
  TriangleMesh mesh_;
};

// Bands of quads between consecutive rings, facing out (or in, towards the axis).
void cylinder_wall(PartBuilder& part, const std::vector<std::vector<std::uint32_t>>& rings,
                   bool facing_out) {
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    const auto& lower = rings[k];
    const auto& upper = rings[k + 1];
    const std::size_t n = lower.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      if (facing_out)
        part.quad(lower[i], lower[j], upper[j], upper[i]);
      else
        part.quad(lower[i], upper[i], upper[j], lower[j]);
    }
  }
}

// Annulus between two rings of the same count (outer, inner) at one height,
// facing +z or -z.
void annulus(PartBuilder& part, const std::vector<std::uint32_t>& outer,
             const std::vector<std::uint32_t>& inner, bool facing_up) {
  const std::size_t n = outer.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (facing_up)
      part.quad(outer[i], outer[j], inner[j], inner[i]);
    else
      part.quad(outer[i], inner[i], inner[j], outer[j]);
  }
}

// A disc on a given rim ring: concentric rings of the same count inwards and a
// fan at the centre, facing +z or -z.
void disc(PartBuilder& part, const std::vector<std::uint32_t>& rim, double radius, double z,
          int rings, bool facing_up) {
  std::vector<std::uint32_t> outer = rim;
  const int segments = static_cast<int>(rim.size());
  for (int r = rings - 1; r >= 1; --r) {
    std::vector<std::uint32_t> inner = part.ring(segments, radius * r / rings, z);
    annulus(part, outer, inner, facing_up);
    outer = std::move(inner);
  }
  const std::uint32_t centre = part.vertex({0.0, 0.0, z});
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    if (facing_up)
      part.triangle(centre, outer[i], outer[j]);
    else
      part.triangle(centre, outer[j], outer[i]);
  }
}

// Evenly spaced heights from z0 to z1, about `spacing` apart (at least 2).
std::vector<double> heights(double z0, double z1, double spacing) {
  const int steps = std::max(1, static_cast<int>(std::ceil((z1 - z0) / spacing - 1e-9)));
  std::vector<double> z(steps + 1);
  for (int k = 0; k <= steps; ++k)
    z[k] = k == steps ? z1 : z0 + (z1 - z0) * k / steps;
  return z;
}

double teeth_top(const AugerSettings& s) {
  return s.tooth_count > 0 ? s.tooth_height_m : 0.0;
}

double bit_top(const AugerSettings& s) {
  return teeth_top(s) + s.bit_length_m;
}

// Hollow pipe from the bit's top face to the top of the mesh.
TriangleMesh build_pipe(const AugerSettings& s, double spacing) {
  PartBuilder part;
  const int n = s.segments_per_turn;
  const double r_out = 0.5 * s.pipe_outer_diameter_m;
  const double r_in = 0.5 * s.pipe_inner_diameter_m;
  std::vector<std::vector<std::uint32_t>> outer, inner;
  for (double z : heights(bit_top(s), s.meshed_length_m, spacing)) {
    outer.push_back(part.ring(n, r_out, z));
    inner.push_back(part.ring(n, r_in, z));
  }
  cylinder_wall(part, outer, true);
  cylinder_wall(part, inner, false);
  annulus(part, outer.back(), inner.back(), true);
  annulus(part, outer.front(), inner.front(), false);
  return part.take();
}

// The bit: a solid cylinder of the envelope radius above the teeth.
TriangleMesh build_bit(const AugerSettings& s, double spacing) {
  PartBuilder part;
  const int n = s.segments_per_turn;
  const double radius = 0.5 * s.envelope_diameter_m;
  std::vector<std::vector<std::uint32_t>> rings;
  for (double z : heights(teeth_top(s), bit_top(s), spacing))
    rings.push_back(part.ring(n, radius, z));
  cylinder_wall(part, rings, true);
  const int disc_rings = std::max(1, static_cast<int>(std::ceil(radius / spacing)));
  disc(part, rings.back(), radius, bit_top(s), disc_rings, true);
  disc(part, rings.front(), radius, teeth_top(s), disc_rings, false);
  return part.take();
}

// Flight `start`: a strip of axial thickness t between the pipe and the
// envelope, swept along a helix of lead starts x pitch from the bit's top face,
// turned by start/starts of a turn.
TriangleMesh build_flight(const AugerSettings& s, int start) {
  PartBuilder part;
  const double r_in = 0.5 * s.pipe_outer_diameter_m;
  const double r_out = 0.5 * s.envelope_diameter_m;
  const double lead = s.flight_starts * s.flight_pitch_m;
  const double t = s.flight_thickness_m;
  const double sweep = 2.0 * kPi * (s.flight_length_m - t) / lead;  // rad
  const int steps =
      std::max(1, static_cast<int>(std::ceil(sweep / (2.0 * kPi) * s.segments_per_turn - 1e-9)));
  const double phase = 2.0 * kPi * start / s.flight_starts;

  // Four vertices per station: inner/outer at the bottom and at the top face.
  std::vector<std::array<std::uint32_t, 4>> stations(steps + 1);
  for (int m = 0; m <= steps; ++m) {
    const double turned = sweep * m / steps;
    const double angle = phase + turned;
    const double z = bit_top(s) + lead * turned / (2.0 * kPi);
    const double c = std::cos(angle), sn = std::sin(angle);
    stations[m] = {part.vertex({r_in * c, r_in * sn, z}), part.vertex({r_out * c, r_out * sn, z}),
                   part.vertex({r_out * c, r_out * sn, z + t}),
                   part.vertex({r_in * c, r_in * sn, z + t})};
  }
  for (int m = 0; m < steps; ++m) {
    const auto [ib, ob, ot, it] = stations[m];
    const auto [ib1, ob1, ot1, it1] = stations[m + 1];
    part.quad(ib, ib1, ob1, ob);  // bottom face, facing -z
    part.quad(it, ot, ot1, it1);  // top face, facing +z
    part.quad(ob, ob1, ot1, ot);  // outer edge, facing out
    part.quad(ib, it, it1, ib1);  // root on the pipe, facing the axis
  }
  // End caps, facing back along the helix at the start and forward at the end.
  const auto [ib0, ob0, ot0, it0] = stations.front();
  part.quad(ib0, ob0, ot0, it0);
  const auto [ibn, obn, otn, itn] = stations.back();
  part.quad(ibn, itn, otn, obn);
  return part.take();
}

// Tooth `index`: a wedge below the bit, its cutting edge radial at z = 0.
TriangleMesh build_tooth(const AugerSettings& s, int index) {
  PartBuilder part;
  const double r_env = 0.5 * s.envelope_diameter_m;
  const double half_width = 0.5 * s.tooth_width_m;
  const double h = s.tooth_height_m;
  const double x_in = s.tooth_inner_radius_m;
  const double x_out =
      std::sqrt(r_env * r_env - half_width * half_width);  // corners on the envelope
  const double angle = 2.0 * kPi * index / s.tooth_count;
  const double c = std::cos(angle), sn = std::sin(angle);
  const auto place = [&](double x, double y, double z) {
    return part.vertex({x * c - y * sn, x * sn + y * c, z});
  };
  // Section: (y, z) = (-w/2, h), (w/2, h), (0, 0) at the inner and outer ends.
  const std::uint32_t i1 = place(x_in, -half_width, h), i2 = place(x_in, half_width, h),
                      i3 = place(x_in, 0.0, 0.0);
  const std::uint32_t o1 = place(x_out, -half_width, h), o2 = place(x_out, half_width, h),
                      o3 = place(x_out, 0.0, 0.0);
  part.triangle(i1, i2, i3);  // inner end
  part.triangle(o1, o3, o2);  // outer end
  part.quad(i1, o1, o2, i2);  // top, against the bit
  part.quad(i2, o2, o3, i3);  // flank on +y
  part.quad(i3, o3, o1, i1);  // flank on -y
  return part.take();
}

[[noreturn]] void reject(const std::string& message) {
  throw MeshError("auger: " + message);
}

void require_positive(const char* key, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    reject(fmt::format("{} must be a finite size > 0 (got {})", key, value));
}

}  // namespace

void validate(const AugerSettings& s) {
  // Sizes.
  require_positive("envelope_diameter_m", s.envelope_diameter_m);
  require_positive("pipe_outer_diameter_m", s.pipe_outer_diameter_m);
  require_positive("pipe_inner_diameter_m", s.pipe_inner_diameter_m);
  require_positive("flight_pitch_m", s.flight_pitch_m);
  require_positive("flight_thickness_m", s.flight_thickness_m);
  require_positive("flight_length_m", s.flight_length_m);
  require_positive("sampling_length_m", s.sampling_length_m);
  require_positive("meshed_length_m", s.meshed_length_m);
  require_positive("bit_length_m", s.bit_length_m);
  if (s.flight_starts < 1)
    reject(fmt::format("flight_starts must be >= 1 (got {})", s.flight_starts));
  if (s.segments_per_turn < 8 || s.segments_per_turn > 4096)
    reject(fmt::format("segments_per_turn must be in [8, 4096] (got {})", s.segments_per_turn));
  if (s.tooth_count < 0)
    reject(fmt::format("tooth_count must be >= 0 (got {})", s.tooth_count));

  // Radii: bore inside the pipe, pipe inside the envelope.
  if (s.pipe_inner_diameter_m >= s.pipe_outer_diameter_m)
    reject(
        fmt::format("pipe_inner_diameter_m ({}) must be smaller than pipe_outer_diameter_m "
                    "({}): the pipe would have no wall",
                    s.pipe_inner_diameter_m, s.pipe_outer_diameter_m));
  if (s.pipe_outer_diameter_m >= s.envelope_diameter_m)
    reject(
        fmt::format("pipe_outer_diameter_m ({}) must be smaller than envelope_diameter_m ({}): "
                    "the flights would be wider than the envelope (no room between pipe and "
                    "envelope)",
                    s.pipe_outer_diameter_m, s.envelope_diameter_m));

  // Flights: a gap between neighbours, and room on the pipe.
  if (s.flight_pitch_m <= s.flight_thickness_m)
    reject(
        fmt::format("flight_pitch_m ({}) must exceed flight_thickness_m ({}): neighbouring "
                    "flights would overlap",
                    s.flight_pitch_m, s.flight_thickness_m));
  if (s.flight_length_m <= s.flight_thickness_m)
    reject(fmt::format("flight_length_m ({}) must exceed flight_thickness_m ({})",
                       s.flight_length_m, s.flight_thickness_m));
  if (s.sampling_length_m > s.flight_length_m)
    reject(fmt::format("sampling_length_m ({}) must not exceed flight_length_m ({})",
                       s.sampling_length_m, s.flight_length_m));
  if (s.tooth_count > 0)
    require_positive("tooth_height_m", s.tooth_height_m);
  const double pipe_foot = bit_top(s);
  if (pipe_foot >= s.meshed_length_m)
    reject(fmt::format("meshed_length_m ({}) must exceed the teeth and the bit ({} m)",
                       s.meshed_length_m, pipe_foot));
  if (pipe_foot + s.flight_length_m > s.meshed_length_m * (1.0 + 1e-12))
    reject(
        fmt::format("flight_length_m ({}) does not fit on the pipe: the flights start at "
                    "z = {} m above the bit and the mesh ends at meshed_length_m = {} m",
                    s.flight_length_m, pipe_foot, s.meshed_length_m));

  // Teeth: inside the envelope and clear of each other at their inner ends.
  if (s.tooth_count > 0) {
    require_positive("tooth_width_m", s.tooth_width_m);
    if (!(s.tooth_inner_radius_m >= 0.0) || !std::isfinite(s.tooth_inner_radius_m))
      reject(fmt::format("tooth_inner_radius_m must be finite and >= 0 (got {})",
                         s.tooth_inner_radius_m));
    const double r_env = 0.5 * s.envelope_diameter_m;
    const double half_width = 0.5 * s.tooth_width_m;
    if (half_width >= r_env ||
        std::sqrt(r_env * r_env - half_width * half_width) <= s.tooth_inner_radius_m)
      reject(
          fmt::format("teeth do not fit: tooth_inner_radius_m ({}) and tooth_width_m ({}) "
                      "leave no tooth inside envelope_diameter_m ({})",
                      s.tooth_inner_radius_m, s.tooth_width_m, s.envelope_diameter_m));
    if (s.tooth_count >= 2) {
      const double widest = 2.0 * s.tooth_inner_radius_m * std::tan(kPi / s.tooth_count);
      if (s.tooth_width_m > widest)
        reject(
            fmt::format("teeth do not fit: tooth_count = {} teeth of tooth_width_m = {} "
                        "overlap at tooth_inner_radius_m = {} (at most {} m wide there)",
                        s.tooth_count, s.tooth_width_m, s.tooth_inner_radius_m, widest));
    }
  }
}

std::vector<AugerPart> build_auger_parts(const AugerSettings& settings) {
  validate(settings);
  // Axial rings about as far apart as the pipe's facets are wide, so its
  // triangles are not slivers (and the contact grid's cells stay small).
  const double spacing = kPi * settings.pipe_outer_diameter_m / settings.segments_per_turn;
  std::vector<AugerPart> parts;
  parts.push_back({"pipe", build_pipe(settings, spacing)});
  for (int s = 0; s < settings.flight_starts; ++s)
    parts.push_back({fmt::format("flight {}", s + 1), build_flight(settings, s)});
  parts.push_back({"bit", build_bit(settings, spacing)});
  for (int t = 0; t < settings.tooth_count; ++t)
    parts.push_back({fmt::format("tooth {}", t + 1), build_tooth(settings, t)});
  return parts;
}

TriangleMesh build_auger(const AugerSettings& settings) {
  TriangleMesh mesh;
  for (const AugerPart& part : build_auger_parts(settings))
    append(mesh, part.mesh);
  return mesh;
}

void write_auger_stl(const AugerSettings& settings, const std::filesystem::path& path) {
  write_stl(build_auger(settings), path, StlFormat::kBinary);
}

}  // namespace cryodrill
