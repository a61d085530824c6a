// A fuzz corpus of particle CSVs ([particles] csv = "..."), generated from one
// good file of four particles (tests/support/csv_mutations.hpp: every column
// removed, misspelled and given twice; every field empty, text, NaN, infinite,
// huge, negative, zero ...; every row removed, duplicated, too long and too
// short; the file empty, a header only, cut short ...), and the particle
// cases: a material that no [[material]] declares, two particles at one
// centre, overlapping, touching, far apart. Each case must either load and
// then build and take a step with every particle finite (what `cryodrill
// check` does, and the first step of a run), or be refused with a
// ScenarioError that names the CSV, its line (where a row is at fault) and the
// column. Any other exception, a crash or a hang is a defect. The count is
// printed; with the loader of before issue 18, item 3, the cases of two
// particles at one centre (row duplicated, and "same centre") loaded, and the
// first step made both particles' state NaN; a run then stopped as "unstable"
// with the advice to shorten the time step.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"
#include "support/corpus.hpp"
#include "support/csv_mutations.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;
using test::CsvCase;

const char* kScenario = R"(
[simulation]
duration_s = 0.001

[[material]]
name = "soil"

[[material]]
name = "steel"
shear_modulus_pa = 8.0e10
density_kg_m3 = 7850.0

[[interaction]]
materials = ["soil", "soil"]

[[interaction]]
materials = ["soil", "steel"]

[[interaction]]
materials = ["steel", "steel"]

[particles]
csv = "particles.csv"
)";

const std::vector<std::string> kHeader = {
    "id",     "x_m",    "y_m",    "z_m",      "radius_m", "temperature_c", "material",
    "vx_m_s", "vy_m_s", "vz_m_s", "wx_rad_s", "wy_rad_s", "wz_rad_s"};
const std::vector<std::vector<std::string>> kRows = {
    {"0", "0", "0", "0.0005", "0.0005", "-50", "soil", "0", "0", "-0.1", "0", "0", "0"},
    {"1", "0.0011", "0", "0.0005", "0.0005", "-50", "soil", "0", "0", "0", "0", "0", "0"},
    {"2", "0", "0.0011", "0.0005", "0.0005", "-196", "steel", "0", "0", "0", "0", "0", "1"},
    {"3", "0.002", "0.002", "0.003", "0.0007", "20", "soil", "0.5", "0", "0", "0", "0", "0"},
};

// The cases of particles: what a particle file holds beyond its syntax.
std::vector<CsvCase> particle_cases() {
  std::vector<CsvCase> cases;
  const auto with = [](std::size_t row, std::size_t column, const std::string& value) {
    std::vector<std::vector<std::string>> rows = kRows;
    rows[row][column] = value;
    return rows;
  };
  const auto text = [](const std::vector<std::vector<std::string>>& rows) {
    std::string t;
    for (std::size_t c = 0; c < kHeader.size(); ++c)
      t += (c > 0 ? "," : "") + kHeader[c];
    t += "\n";
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c)
        t += (c > 0 ? "," : "") + row[c];
      t += "\n";
    }
    return t;
  };
  cases.push_back({"a material not declared", text(with(1, 6, "rock")), "material", 3});
  cases.push_back({"a material in capitals", text(with(1, 6, "SOIL")), "material", 3});
  cases.push_back({"a radius below zero", text(with(2, 4, "-0.0005")), "radius_m", 4});
  cases.push_back({"below absolute zero", text(with(2, 5, "-273.16")), "temperature_c", 4});
  cases.push_back({"at absolute zero", text(with(2, 5, "-273.15")), "temperature_c", 4});
  // Particle 1 moved onto particle 0, then nearer and nearer: one centre,
  // overlaps of 90 %, 50 %, 10 % and 1 % of the radius, touching, apart.
  for (const char* x :
       {"0", "0.0000001", "0.0001", "0.0005", "0.0009", "0.00099", "0.001", "0.002"})
    cases.push_back({fmt::format("particle 1 at x = {} m", x), text(with(1, 1, x)), "", 0});
  // A radius that reaches every other particle.
  cases.push_back({"a huge radius", text(with(3, 4, "1")), "", 0});
  return cases;
}

// Loads one case; returns "" if it behaved, else what went wrong.
std::string outcome(const CsvCase& c, const fs::path& dir, std::size_t& loaded) {
  test::write_text(dir / "particles.csv", c.text);
  try {
    const Scenario scenario = load_scenario_string(kScenario, "fuzz.toml", dir);
    Simulation sim = build_simulation(scenario);
    sim.step();
    const ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!std::isfinite(norm(p.position[i])) || !std::isfinite(norm(p.velocity[i])) ||
          !std::isfinite(p.temperature[i]))
        return fmt::format("loaded, and the first step made particle {} not finite", p.id[i]);
    ++loaded;
    return "";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    if (message.find("particles.csv") == std::string::npos)
      return "refused without naming the file: " + message;
    // A moved particle may overlap another: that pair is named instead.
    if (message.find("overlap by") != std::string::npos)
      return "";
    if (c.line > 0 && message.find(fmt::format("particles.csv:{}:", c.line)) == std::string::npos)
      return fmt::format("refused without naming line {}: {}", c.line, message);
    if (!c.column.empty() && message.find(c.column) == std::string::npos)
      return "refused without naming " + c.column + ": " + message;
    return "";
  } catch (const std::exception& error) {
    return std::string("refused after loading, with no file or line: ") + error.what();
  }
}

// The message of loading kScenario with `csv` as particles.csv ("" if it loads).
std::string refusal_of(const std::string& csv) {
  const fs::path dir = test::scratch_dir("particle_csv_named");
  test::write_text(dir / "particles.csv", csv);
  try {
    build_simulation(load_scenario_string(kScenario, "fuzz.toml", dir));
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "";
}

// Defect: two particles at one centre (a duplicated row) loaded, and the
// first step made both NaN. Now refused, naming both lines.
TEST(ParticleCsvFuzz, TwoParticlesAtOneCentreAreRefusedNamingBothLines) {
  const std::string message = refusal_of(
      "x_m,y_m,z_m,radius_m,temperature_c,material\n0,0,0.001,0.0005,-50,soil\n"
      "0.002,0,0.001,0.0005,-50,soil\n0,0,0.001,0.0005,-50,soil\n");
  EXPECT_NE(message.find("particles.csv:4: the particles of lines 2 and 4 overlap"),
            std::string::npos)
      << message;
  // Touching, and overlapping by 1 % of the radius as a settled bed's
  // contacts do, still load.
  EXPECT_EQ(refusal_of("x_m,y_m,z_m,radius_m,temperature_c,material\n0,0,0.001,0.0005,-50,soil\n"
                       "0.001,0,0.001,0.0005,-50,soil\n0.00199,0,0.001,0.0005,-50,soil\n"),
            "");
}

// Defect: a coordinate or velocity of 1e300 (finite) loaded and then failed
// building the neighbour grid ("cannot create std::vector larger than
// max_size()", no file or line); a radius of 1e300 loaded and the first step
// made the particle NaN. Now refused with the line and the column.
TEST(ParticleCsvFuzz, ValuesNoBedHasAreRefusedNamingLineAndColumn) {
  const std::string header = "x_m,y_m,z_m,radius_m,temperature_c,material,vx_m_s,wz_rad_s\n";
  for (const auto& [row, column] : std::vector<std::pair<std::string, std::string>>{
           {"1e300,0,0,0.0005,-50,soil,0,0", "x_m"},
           {"0,0,-2000,0.0005,-50,soil,0,0", "z_m"},
           {"0,0,0,1e300,-50,soil,0,0", "radius_m"},
           {"0,0,0,0.0005,-50,soil,1e300,0", "vx_m_s"},
           {"0,0,0,0.0005,-50,soil,0,1e300", "wz_rad_s"}}) {
    const std::string message = refusal_of(header + row + "\n");
    EXPECT_NE(message.find("particles.csv:2: " + column + ": "), std::string::npos)
        << row << ": " << message;
  }
}

TEST(ParticleCsvFuzz, EveryCaseLoadsOrIsRefusedWithItsFileLineAndColumn) {
  const fs::path dir = test::scratch_dir("particle_csv_fuzz");
  std::vector<CsvCase> cases = test::csv_mutations(kHeader, kRows);
  for (CsvCase& c : particle_cases())
    cases.push_back(std::move(c));
  const test::CorpusCounts counts =
      test::run_corpus(cases, [&](const CsvCase& c, std::size_t& n) { return outcome(c, dir, n); });
  EXPECT_GT(counts.cases, 1000u);
  EXPECT_GT(counts.loaded, 0u);
}

}  // namespace
}  // namespace cryodrill
