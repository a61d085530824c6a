// The built-in drill tool: a parametric hollow auger (DESIGN.md 1.3) after the
// paper's sampling drill (sec. 3 and 4.1): outer envelope 20 mm, hollow pipe
// with a 2-3 mm wall, helical flights, a bit with cutting teeth, about 150 mm
// shown in the simulation.
//
// Frame: axis +z, tip (the teeth's cutting edges) at z = 0, the tool extending
// to z = meshed_length_m. From the tip up: teeth (z in [0, tooth_height]), the
// bit, a solid cylinder of the envelope diameter (bit_length), then the pipe to
// the top; the flights start on the bit's top face and run flight_length_m up
// the pipe. Flights are right-handed (they rise as the angle increases
// anticlockwise seen from +z); the tool's kinematics choose the turning sense.
//
// Each part (pipe annulus, every flight, the bit, every tooth) is a closed
// surface with outward normals; they touch along shared faces but do not
// overlap, so the divergence-theorem volume of the whole mesh is the solid's.
// Parts are not fused: the faces between them (a flight's root on the pipe,
// the pipe's foot on the bit) stay inside the solid where a particle cannot
// reach them, and the contact rule (closest_point.hpp) ignores their edges.
// docs/tool.md lists the parameters and their defaults.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cryodrill/mesh/triangle_mesh.hpp"

namespace cryodrill {

struct AugerSettings {
  // Outer diameter of the flights and the bit (paper sec. 3: 20 mm).
  double envelope_diameter_m = 0.020;
  // The pipe: hollow, wall (outer - inner)/2 = 2 mm (paper: 2-3 mm).
  double pipe_outer_diameter_m = 0.014;
  double pipe_inner_diameter_m = 0.010;
  // Flights: `flight_starts` helices (1: single start; 2: two flights half a
  // turn apart), `flight_pitch_m` apart along the axis (so one flight advances
  // starts x pitch per turn), `flight_thickness_m` thick along the axis, their
  // whole axial extent `flight_length_m` from the bit's top face.
  int flight_starts = 1;
  double flight_pitch_m = 0.010;
  double flight_thickness_m = 0.0015;
  double flight_length_m = 0.120;
  // The sampling helix: the flights' first 33.5 mm above the bit hold the
  // sample (paper sec. 3). Not meshed differently; carried for the sampled
  // region (DESIGN.md 1.7).
  double sampling_length_m = 0.0335;
  // Tip (z = 0) to the top of the mesh (paper sec. 4.1: ~150 mm shown).
  double meshed_length_m = 0.150;
  // The bit: a solid cylinder of the envelope diameter this long, above the teeth.
  double bit_length_m = 0.005;
  // Cutting teeth below the bit: wedges (a triangular section, `tooth_width_m`
  // wide at the bit, a radial cutting edge at z = 0) running radially from
  // `tooth_inner_radius_m` out to the envelope. 0 teeth: the bit's face is the tip.
  int tooth_count = 3;
  double tooth_height_m = 0.002;
  double tooth_width_m = 0.003;
  double tooth_inner_radius_m = 0.002;
  // Facets per turn around every circle (pipe, bit, flights); axial rings are
  // spaced like the facets' width. 48 keeps the area and volume within 0.3 %
  // of the round solid's ((2 pi/n)^2/6).
  int segments_per_turn = 48;
};

// Throws MeshError naming the offending key for an auger that cannot be built:
// non-positive or non-finite sizes, pipe_outer_diameter_m >= envelope_diameter_m
// (flights of no width), pipe_inner_diameter_m >= pipe_outer_diameter_m,
// flight_pitch_m <= flight_thickness_m (flights overlapping), flights longer
// than the pipe, teeth that do not fit around the bit.
void validate(const AugerSettings& settings);

// One closed part of the auger.
struct AugerPart {
  std::string name;  // "pipe", "flight 1", "bit", "tooth 1", ...
  TriangleMesh mesh;
};

// The parts, each a closed surface with outward normals (validates first).
std::vector<AugerPart> build_auger_parts(const AugerSettings& settings);

// All parts in one mesh (validates first).
TriangleMesh build_auger(const AugerSettings& settings);

// Builds the auger and writes it as a binary STL in m. Throws MeshError.
void write_auger_stl(const AugerSettings& settings, const std::filesystem::path& path);

}  // namespace cryodrill
