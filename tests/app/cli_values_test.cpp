// Command-line values, generated as a corpus: every verb's --threads given 0,
// negative, huge, a fraction, text, NaN and nothing; every number option of
// `etc`, `compare` and `render` given zero, negative, NaN, infinity and text;
// and --set of `run`, `check`, `etc`, `prepare` and `mesh` given an unknown
// key, a bad value, a value out of range, no `=`, an empty key or value, an
// index out of range, a table replaced. Every case must be refused before any
// work with exit status 2 and a message that names the option (or the key of
// --set), and none may crash, hang or start a run. The refused input files,
// one of each kind (scenario, particle CSV, STL, torque CSV, measured CSV,
// calibration), exit 2 the same way, naming the file.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using Result = cryodrill::test::CliResult;

// `cryodrill ARGUMENTS`, stopped after 20 s: a case that started work
// instead of being refused must not hang the suite (status 124).
Result cli(const std::string& arguments) {
  return cryodrill::test::run_shell("timeout 20 " + std::string(CRYODRILL_CLI) + " " + arguments);
}

const char* kBed = R"(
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

[[wall]]
type = "plane"
material = "steel"

[particles.generate]
count = 20
diameter_m = 0.001
material = "soil"
region = { type = "cylinder", center_m = [0.0, 0.0], radius_m = 0.005, z_min_m = 0.0, z_max_m = 0.01 }
)";

struct CliCase {
  std::string arguments;
  std::string names;  // the refusal must name this
};

// "" unless `r` is a refusal with status 2 that names `names`.
std::string problem(const Result& r, const std::string& names) {
  if (!WIFEXITED(r.status))
    return "killed by a signal: " + r.output;
  if (WEXITSTATUS(r.status) != 2)
    return fmt::format("exit status {}: {}", WEXITSTATUS(r.status), r.output);
  if (r.output.find(names) == std::string::npos)
    return "the message does not name " + names + ": " + r.output;
  return "";
}

fs::path corpus_dir() {
  const fs::path dir = cryodrill::test::scratch_dir("cli_values");
  cryodrill::test::write_text(dir / "bed.toml", kBed);
  fs::create_directories(dir / "run");
  cryodrill::test::write_text(dir / "run" / "tool_thermal.csv",
                              "time_s,tmp_e2_c\n0,-196\n10,-150\n");
  cryodrill::test::write_text(dir / "measured.csv", "time_s,tmp_e2_c\n0,-194\n5,-171\n");
  return dir;
}

std::vector<CliCase> value_cases(const fs::path& dir) {
  const std::string bed = (dir / "bed.toml").string();
  const std::string run = (dir / "run").string();
  const std::string calibration =
      (fs::path(CRYODRILL_SOURCE_DIR) / "scenarios" / "etc" / "calibrate_small.toml").string();
  std::vector<CliCase> cases;
  const std::vector<std::string> bad_counts = {"0",   "-1", "100000", "1e9",
                                               "2.5", "x",  "nan",    "\"\""};
  for (const std::string& verb :
       {"run " + bed + " -o " + (dir / "out").string(), "resume " + run,
        "prepare " + bed + " -o " + (dir / "sample.ckpt").string(), "etc " + bed,
        "calibrate " + calibration + " -o " + (dir / "cal").string()})
    for (const std::string& value : bad_counts)
      cases.push_back({verb + " --threads " + value, "--threads"});
  for (const char* option : {"--line-power", "--source-radius", "--lateral-radius"})
    for (const char* value : {"0", "-1", "nan", "inf", "x"})
      cases.push_back({"etc " + bed + " --method hotwire " + option + " " + value, option});
  for (const char* option : {"--z-min", "--z-max"})
    for (const char* value : {"nan", "inf", "-inf", "x"})
      cases.push_back({"etc " + bed + " --method hotwire " + option + " " + value, option});
  for (const char* value : {"0", "-1", "100000", "x"})
    cases.push_back({"etc " + bed + " --method steady --slabs " + value, "--slabs"});
  cases.push_back({"etc " + bed + " --method sideways", "--method"});
  for (const char* option : {"--width", "--height"})
    for (const char* value : {"0", "-1", "15", "16385", "nan", "x"})
      cases.push_back(
          {"compare " + run + " " + (dir / "measured.csv").string() + " " + option + " " + value,
           option});
  for (const char* option : {"--axis-x-mm", "--axis-y-mm"})
    for (const char* value : {"nan", "inf", "-inf", "x"})
      cases.push_back({"render " + run + " " + option + " " + value, option});

  // --set: each bad override with each verb that takes one.
  const std::vector<CliCase> overrides = {
      {"no.such_key=1", "no.such_key"},
      {"simulation.no_such_key=1", "simulation.no_such_key"},
      {"simulation.duration_s=x", "simulation.duration_s"},
      {"simulation.duration_s=-1", "simulation.duration_s"},
      {"simulation.duration_s=nan", "simulation.duration_s"},
      {"simulation.duration_s=inf", "simulation.duration_s"},
      {"simulation.duration_s=\\\"1\\\"", "simulation.duration_s"},
      {"simulation.duration_s=1,2", "simulation.duration_s"},
      {"simulation.duration_s", "simulation.duration_s"},
      {"simulation.duration_s=", "simulation.duration_s"},
      {"=1", "=1"},
      {"simulation..duration_s=1", "simulation..duration_s"},
      {"simulation=1", "simulation"},
      {"material.9.name=\\\"x\\\"", "material.9"},
      {"material.x.name=\\\"x\\\"", "material.x"},
      {"simulation.threads=-1", "simulation.threads"},
      {"simulation.threads=100000", "simulation.threads"},
      {"simulation.threads=2.5", "simulation.threads"},
      {"particles.generate.count=0", "particles.generate.count"},
      {"particles.generate.material=\\\"rock\\\"", "particles.generate.material"},
  };
  for (const std::string& verb :
       {"run " + bed + " -o " + (dir / "out").string(), "check " + bed, "etc " + bed,
        "prepare " + bed + " -o " + (dir / "sample.ckpt").string(),
        "mesh " + bed + " -o " + (dir / "tool.stl").string()})
    for (const CliCase& o : overrides)
      cases.push_back({verb + " --set " + o.arguments, o.names});
  return cases;
}

TEST(CliValues, EveryBadValueIsRefusedWithStatus2NamingTheOption) {
  const fs::path dir = corpus_dir();
  // The run to resume: a finished run directory is refused for want of a
  // checkpoint, after the options are checked.
  const std::vector<CliCase> cases = value_cases(dir);
  std::size_t defects = 0;
  for (const CliCase& c : cases) {
    const std::string p = problem(cli(c.arguments), c.names);
    if (!p.empty()) {
      ++defects;
      ADD_FAILURE() << "cryodrill " << c.arguments << ": " << p;
    }
  }
  // Nothing may have run.
  EXPECT_FALSE(fs::exists(dir / "out" / "timeseries.csv"));
  EXPECT_GT(cases.size(), 150u);
  std::cout << fmt::format("{} cases: {} refused as they should be, {} defects\n", cases.size(),
                           cases.size() - defects, defects);
}

// One refused file of each kind: exit status 2, naming the file (and the
// line, where it has one).
TEST(CliValues, RefusedInputFilesExitWith2NamingTheFile) {
  const fs::path dir = corpus_dir();
  std::string particles = kBed;
  particles = particles.substr(0, particles.find("[particles.generate]")) +
              "[particles]\ncsv = \"particles.csv\"\n";
  cryodrill::test::write_text(dir / "csv.toml", particles);
  cryodrill::test::write_text(dir / "particles.csv",
                              "x_m,y_m,z_m,radius_m,temperature_c,material\n0,0,0,nan,-50,soil\n");
  std::string tool = kBed;
  tool += "[tool]\nmaterial = \"steel\"\nstl = \"tool.stl\"\n[drilling]\ntorque_nm = 0.3\n";
  cryodrill::test::write_text(dir / "tool.toml", tool);
  cryodrill::test::write_text(dir / "tool.stl",
                              "solid t\n facet normal 0 0 1\n  outer loop\n"
                              "   vertex 0 0 nan\n");
  std::string torque = kBed;
  torque += "[tool]\nmaterial = \"steel\"\n[drilling]\ntorque_csv = \"torque.csv\"\n";
  cryodrill::test::write_text(dir / "torque.toml", torque);
  cryodrill::test::write_text(dir / "torque.csv", "time_s,torque_nm\n0,0.3\n1,x\n");
  cryodrill::test::write_text(dir / "bad_measured.csv", "time_s,tmp_e2_c\n0,-194\n5,-400\n");
  cryodrill::test::write_text(dir / "calibration.toml",
                              "scenario = \"bed.toml\"\ncentre_points = 2.5\n");

  const std::vector<CliCase> cases = {
      {"check " + (dir / "csv.toml").string(), "particles.csv:2: radius_m"},
      {"run " + (dir / "csv.toml").string() + " -o " + (dir / "out").string(),
       "particles.csv:2: radius_m"},
      {"check " + (dir / "tool.toml").string(), "tool.stl:4"},
      {"check " + (dir / "torque.toml").string(), "torque.csv:3: column torque_nm"},
      {"compare " + (dir / "run").string() + " " + (dir / "bad_measured.csv").string(),
       "bad_measured.csv:3: column tmp_e2_c"},
      {"calibrate " + (dir / "calibration.toml").string(), "calibration.toml:2: centre_points"},
      {"check " + (dir / "missing.toml").string(), "missing.toml"},
  };
  for (const CliCase& c : cases) {
    const std::string p = problem(cli(c.arguments), c.names);
    EXPECT_TRUE(p.empty()) << "cryodrill " << c.arguments << ": " << p;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "timeseries.csv"));
}

}  // namespace

namespace {

// Defect: --threads 100000 (and simulation.threads up to 2^31 - 1) was
// accepted, and OpenMP asked for that many threads; NaN passed CLI11's
// PositiveNumber (--line-power nan) and the number options without a check
// (--z-min, --axis-x-mm) took NaN and infinity. Refused options exited with
// CLI11's own codes (104 to 106) and refused files with 1, as a failed run
// does. Now 2 for each, naming the option.
TEST(CliValues, TooManyThreadsAndNanOptionsAreRefusedWithStatus2) {
  const fs::path dir = corpus_dir();
  const std::string bed = (dir / "bed.toml").string();
  for (const CliCase& c : std::vector<CliCase>{
           {"run " + bed + " -o " + (dir / "out").string() + " --threads 100000", "--threads"},
           {"run " + bed + " -o " + (dir / "out").string() + " --set simulation.threads=100000",
            "simulation.threads"},
           {"etc " + bed + " --method hotwire --line-power nan", "--line-power"},
           {"etc " + bed + " --method hotwire --z-min inf", "--z-min"},
           {"render " + (dir / "run").string() + " --axis-x-mm nan", "--axis-x-mm"}}) {
    const std::string p = problem(cli(c.arguments), c.names);
    EXPECT_TRUE(p.empty()) << "cryodrill " << c.arguments << ": " << p;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "timeseries.csv"));
}

}  // namespace
