// `cryodrill etc` end to end: a simple cubic lattice from a particle CSV
// between two plates and four side walls, measured by both methods, with the
// JSON keys the issue names; and the errors for a scenario without plates or
// without the sample that --below-surface measures from.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <regex>
#include <string>

#include "cryodrill/io/particle_csv.hpp"
#include "cryodrill/scenario/settings.hpp"
#include "etc/cubic_lattice.hpp"
#include "support/cli.hpp"
#include "support/fixtures.hpp"

namespace {

namespace fs = std::filesystem;
using cryodrill::test::cli;
using cryodrill::test::near_relative;

// The number after "key": in a JSON text (NaN if absent).
double json_number(const std::string& json, const std::string& key) {
  const std::regex pattern("\"" + key + "\": ([-+0-9.eE]+)");
  std::smatch match;
  return std::regex_search(json, match, pattern) ? std::stod(match[1])
                                                 : std::numeric_limits<double>::quiet_NaN();
}

// The lattice as a scenario: the CSV, the two materials and the six walls.
std::string lattice_scenario(const cryodrill::test::CubicLattice& lattice, bool plates) {
  std::string toml = R"([simulation]
gravity_m_s2 = [0.0, 0.0, 0.0]

[[material]]
name = "soil"

[[material]]
name = "plate"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10
conductivity_w_mk = 1.0e4

[[interaction]]
materials = ["soil", "soil"]

[[interaction]]
materials = ["soil", "plate"]

[particles]
csv = "lattice.csv"
)";
  const auto plane = [](const cryodrill::Wall& w, bool with_temperature) {
    std::string s = fmt::format(
        "\n[[wall]]\ntype = \"plane\"\nmaterial = \"plate\"\npoint_m = [{:.17g}, {:.17g}, "
        "{:.17g}]\nnormal = [{}, {}, {}]\n",
        w.point.x, w.point.y, w.point.z, w.normal.x, w.normal.y, w.normal.z);
    if (with_temperature && w.temperature)
      s += fmt::format("temperature_c = {:.17g}\n", *w.temperature - cryodrill::kCelsiusToKelvin);
    return s;
  };
  for (const cryodrill::Wall& w : lattice.walls)
    toml += plane(w, plates);
  return toml;
}

TEST(EtcCli, SteadyAndHotWireOnALattice) {
  const fs::path dir = cryodrill::test::scratch_dir("etc_cli");
  cryodrill::test::CubicLatticeSpec spec;
  spec.nx = 41;
  spec.ny = 41;
  spec.nz = 3;
  const cryodrill::test::CubicLattice lattice = cryodrill::test::cubic_lattice(spec);
  cryodrill::write_particle_csv(dir / "lattice.csv", lattice.particles, lattice.materials);
  cryodrill::test::write_text(dir / "lattice.toml", lattice_scenario(lattice, true));
  const double exact = lattice.conductance_w_k / lattice.spacing_m;  // 2 k a / s

  const auto steady = cli("etc " + (dir / "lattice.toml").string() + " --json " +
                          (dir / "steady.json").string() + " --threads 1");
  ASSERT_EQ(steady.status, 0) << steady.output;
  EXPECT_NE(steady.output.find("ETC (steady): "), std::string::npos) << steady.output;
  const std::string json = cryodrill::test::read_text(dir / "steady.json");
  // Near-ideal plates: the lattice's 2 k a / s to 1e-4, what the plates
  // leave (k* = 2 k (1 - 2e-4) over 2 of 3 layers' resistances: 1.5e-5);
  // the CSV keeps every double.
  EXPECT_TRUE(near_relative(json_number(json, "etc_w_mk"), exact, 1e-4)) << json;
  EXPECT_LT(json_number(json, "etc_uncertainty_w_mk"), 1e-9);
  EXPECT_TRUE(near_relative(json_number(json, "coordination_number"),
                            2.0 * (2 * 40 * 41 * 3 + 41 * 41 * 2) / (41.0 * 41 * 3), 1e-12));
  EXPECT_TRUE(near_relative(json_number(json, "solid_fraction"), 0.5345, 1e-3));  // printed above
  EXPECT_NE(json.find("\"method\": \"steady\""), std::string::npos) << json;

  const auto hot = cli("etc " + (dir / "lattice.toml").string() +
                       " --method hotwire --source-radius 6e-4 --json " +
                       (dir / "hot.json").string() + " --threads 1");
  ASSERT_EQ(hot.status, 0) << hot.output;
  const std::string hot_json = cryodrill::test::read_text(dir / "hot.json");
  // 1 %: as HotWireEtc.AgreesWithSteadyOnTheSamePacking.
  EXPECT_TRUE(near_relative(json_number(hot_json, "etc_w_mk"), exact, 0.01)) << hot_json;
  EXPECT_NE(hot_json.find("\"method\": \"hotwire\""), std::string::npos) << hot_json;
  EXPECT_EQ(json_number(hot_json, "source_particles"), 3.0);
}

TEST(EtcCli, NoPlatesIsAClearError) {
  const fs::path dir = cryodrill::test::scratch_dir("etc_cli_no_plates");
  cryodrill::test::CubicLatticeSpec spec;
  spec.nx = 2;
  spec.ny = 2;
  spec.nz = 2;
  const cryodrill::test::CubicLattice lattice = cryodrill::test::cubic_lattice(spec);
  cryodrill::write_particle_csv(dir / "lattice.csv", lattice.particles, lattice.materials);
  cryodrill::test::write_text(dir / "lattice.toml", lattice_scenario(lattice, false));
  const auto r = cli("etc " + (dir / "lattice.toml").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("exactly two plane walls with a temperature_c"), std::string::npos)
      << r.output;
  const auto bad_method = cli("etc " + (dir / "lattice.toml").string() + " --method laser");
  EXPECT_NE(bad_method.status, 0);
  // A band below the surface needs a prepared sample's surface, and is not
  // given together with heights.
  const auto no_sample =
      cli("etc " + (dir / "lattice.toml").string() + " --method hotwire --below-surface 0.01");
  EXPECT_NE(no_sample.status, 0);
  EXPECT_NE(no_sample.output.find("--below-surface needs a scenario with a [sample]"),
            std::string::npos)
      << no_sample.output;
  const auto both = cli("etc " + (dir / "lattice.toml").string() +
                        " --method hotwire --below-surface 0.01 --z-max 0.02");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.output.find("excludes"), std::string::npos) << both.output;
}

}  // namespace
