// The figures of a run directory from its CSVs: a tiny hand-written run
// directory gives all four PNGs, a missing input skips its figure without
// stopping the others, and an unwritable figure is reported as failed with
// its file named. Also `cryodrill render` on the same directory, and the
// TMP grid of several runs (the paper's Fig. 7 and 9).
#include "cryodrill/plot/run_figures.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli.hpp"

namespace cryodrill::plot {
namespace {

namespace fs = std::filesystem;

// A run directory with the four inputs, a few rows each, columns as the run
// driver writes them (and one extra column where later versions may add one).
fs::path tiny_run_dir(const std::string& name) {
  const fs::path dir = test::scratch_dir(name);
  test::write_text(dir / "tool_thermal.csv",
                   "time_s,depth_mm,tmp_e2_c,tmp_e6_c,tmp_e14_c,tmp_e21_c\n"
                   "0,0,-196,-196,-196,-196\n"
                   "10,5,-150,-180,-195,-196\n"
                   "20,10,-110,-150,-185,-195\n"
                   "30,15,-80,-120,-170,-190\n");
  test::write_text(dir / "drilling.csv",
                   "time_s,depth_mm,torque_nm,axial_force_n,power_w,dem_torque_nm\n"
                   "0,0,1.0,50,12.6,0.0\n"
                   "10,5,1.4,60,17.6,1.1\n"
                   "20,10,1.6,70,20.1,1.5\n"
                   "30,15,1.5,65,18.8,nan\n");
  test::write_text(dir / "soil.csv",
                   "time_s,depth_mm,sample_mean_c,sample_max_c,soil_max_c,active_particles,extra\n"
                   "0,0,-196,-196,-196,100,0\n"
                   "10,5,-190,-170,-160,120,0\n"
                   "20,10,-185,-160,-140,150,0\n");
  std::string particles = "id,x_m,y_m,z_m,radius_m,temperature_c,material\n";
  int id = 0;
  for (int i = -5; i <= 5; ++i)
    for (int k = 0; k < 10; ++k)
      particles += std::to_string(id++) + "," + std::to_string(0.002 * i) + ",0.0003," +
                   std::to_string(0.001 + 0.002 * k) + ",0.001," +
                   std::to_string(-196.0 + 5.0 * (5 - std::abs(i))) + ",soil\n";
  test::write_text(dir / "particles_final.csv", particles);
  return dir;
}

// All four inputs: all four figures, of the configured sizes.
TEST(RunFigures, WritesTheFourFigures) {
  const fs::path dir = tiny_run_dir("run_figures_all");
  RunFigureOptions options;
  options.chart_size = {800, 600};
  options.tool_outlines_m = {{{-0.003, 0.004}, {0.003, 0.004}, {0.003, 0.03}, {-0.003, 0.03}}};
  const std::vector<RunFigure> figures = render_run_figures(dir, options);
  ASSERT_EQ(figures.size(), 4u);
  for (const RunFigure& figure : figures) {
    EXPECT_EQ(figure.status, FigureStatus::kWritten) << figure.file << ": " << figure.note;
    EXPECT_TRUE(fs::exists(dir / figure.file)) << figure.file;
  }
  EXPECT_EQ(png_size(dir / "tmp_temperatures.png").width, 800);
  EXPECT_EQ(png_size(dir / "torque_power.png").height, 600);
  EXPECT_EQ(png_size(dir / "section_final.png").width, 1000);
}

// Missing soil.csv and particles_final.csv: those two are skipped, saying
// which file is missing; the other two are still written.
TEST(RunFigures, SkipsFiguresWhoseInputIsMissing) {
  const fs::path dir = tiny_run_dir("run_figures_missing");
  fs::remove(dir / "soil.csv");
  fs::remove(dir / "particles_final.csv");
  const std::vector<RunFigure> figures = render_run_figures(dir);
  ASSERT_EQ(figures.size(), 4u);
  EXPECT_EQ(figures[0].status, FigureStatus::kWritten);
  EXPECT_EQ(figures[1].status, FigureStatus::kWritten);
  EXPECT_EQ(figures[2].status, FigureStatus::kSkipped);
  EXPECT_NE(figures[2].note.find("soil.csv"), std::string::npos) << figures[2].note;
  EXPECT_EQ(figures[3].status, FigureStatus::kSkipped);
  EXPECT_FALSE(fs::exists(dir / "sample_temperatures.png"));
  const std::string log = describe_run_figures(figures);
  EXPECT_NE(log.find("skipped sample_temperatures.png"), std::string::npos) << log;
  EXPECT_NE(log.find("written tmp_temperatures.png"), std::string::npos) << log;

  // An empty directory: everything skipped, nothing thrown.
  const std::vector<RunFigure> none = render_run_figures(test::scratch_dir("run_figures_none"));
  for (const RunFigure& figure : none)
    EXPECT_EQ(figure.status, FigureStatus::kSkipped) << figure.file;
}

// A tool_thermal.csv without tmp_ columns has nothing to draw: skipped.
TEST(RunFigures, SkipsAnInputWithoutItsColumns) {
  const fs::path dir = tiny_run_dir("run_figures_columns");
  test::write_text(dir / "tool_thermal.csv", "time_s,depth_mm\n0,0\n1,1\n");
  const std::vector<RunFigure> figures = render_run_figures(dir);
  EXPECT_EQ(figures[0].status, FigureStatus::kSkipped);
  EXPECT_NE(figures[0].note.find("tmp_"), std::string::npos) << figures[0].note;
  EXPECT_EQ(figures[1].status, FigureStatus::kWritten);
}

// A figure that cannot be written (a directory stands where the PNG goes; a
// rename over it fails even for root) is reported as failed, naming the file,
// and the other figures are still written.
TEST(RunFigures, UnwritableFigureFailsNamingTheFile) {
  const fs::path dir = tiny_run_dir("run_figures_unwritable");
  fs::create_directories(dir / "torque_power.png" / "occupied");
  const std::vector<RunFigure> figures = render_run_figures(dir);
  EXPECT_EQ(figures[1].status, FigureStatus::kFailed);
  EXPECT_NE(figures[1].note.find((dir / "torque_power.png").string()), std::string::npos)
      << figures[1].note;
  EXPECT_EQ(figures[0].status, FigureStatus::kWritten);
  EXPECT_EQ(figures[3].status, FigureStatus::kWritten);
}

// `cryodrill render RUN_DIR` writes the figures and lists them; a failed
// figure makes it exit non-zero; a missing directory is a usage error.
TEST(RunFigures, RenderCommand) {
  const fs::path dir = tiny_run_dir("run_figures_cli");
  fs::remove(dir / "soil.csv");
  const test::CliResult ok = test::cli("render " + dir.string());
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("written section_final.png"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("skipped sample_temperatures.png"), std::string::npos) << ok.output;
  EXPECT_TRUE(fs::exists(dir / "tmp_temperatures.png"));

  fs::create_directories(dir / "tmp_temperatures.png.tmp" / "occupied");
  fs::remove(dir / "tmp_temperatures.png");
  const test::CliResult failed = test::cli("render " + dir.string());
  EXPECT_NE(failed.status, 0) << failed.output;
  EXPECT_NE(failed.output.find("tmp_temperatures.png"), std::string::npos) << failed.output;

  EXPECT_NE(test::cli("render " + (dir / "no_such_dir").string()).status, 0);
}

// Four runs, 2 x 2: each in its own cell, row by row, every panel on the
// axes of all four (the hottest run's -80 C and the last run's 60 s inside).
TEST(RunFigures, TmpGridPutsEachRunInItsPanelOnCommonAxes) {
  std::vector<fs::path> runs;
  for (int k = 0; k < 4; ++k)
    runs.push_back(tiny_run_dir("tmp_grid_" + std::to_string(k)));
  test::write_text(runs[3] / "tool_thermal.csv",
                   "time_s,tmp_e2_c\n0,-196\n60,-170\n");  // a longer, cooler case
  const fs::path out = runs[0] / "grid.png";
  const std::vector<PlotFrame> frames = write_tmp_grid_png(out, runs, 2, {1200, 900});
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_TRUE(fs::exists(out));
  EXPECT_LT(frames[0].area.right(), frames[1].area.left);  // (a) left of (b)
  EXPECT_EQ(frames[0].area.top, frames[1].area.top);
  EXPECT_LT(frames[0].area.bottom(), frames[2].area.top);  // (c) below (a)
  EXPECT_EQ(frames[2].area.left, frames[0].area.left);
  for (const PlotFrame& f : frames) {
    EXPECT_EQ(f.x.lo, frames[0].x.lo);
    EXPECT_EQ(f.x.hi, frames[0].x.hi);
    EXPECT_EQ(f.y.lo, frames[0].y.lo);
    EXPECT_EQ(f.y.hi, frames[0].y.hi);
  }
  EXPECT_LE(frames[0].y.lo, -196.0);
  EXPECT_GE(frames[0].y.hi, -80.0);
  EXPECT_GE(frames[0].x.hi, 60.0);

  // A directory without tool_thermal.csv is named.
  fs::remove(runs[2] / "tool_thermal.csv");
  try {
    write_tmp_grid_png(out, runs);
    ADD_FAILURE() << "a run without tool_thermal.csv was drawn";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(runs[2].string()), std::string::npos) << e.what();
  }

  // The command line.
  const test::CliResult cli = test::cli("render --tmp-grid " + (runs[0] / "cli.png").string() +
                                        " " + runs[0].string() + " " + runs[1].string());
  EXPECT_EQ(cli.status, 0) << cli.output;
  EXPECT_TRUE(fs::exists(runs[0] / "cli.png"));
}

}  // namespace
}  // namespace cryodrill::plot
