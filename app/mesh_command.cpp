// cryodrill mesh: writes the tool of a scenario (the built-in auger, or its
// STL scaled to m) as an STL file in m, to look at it.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/mesh/stl.hpp"

namespace cryodrill::cli {

namespace {

struct MeshArguments {
  std::string scenario;
  std::string output;
  bool ascii = false;
  std::vector<std::string> overrides;
};

void mesh_command(const MeshArguments& args) {
  // No scenario: the built-in auger with its defaults.
  ToolSettings tool;
  if (!args.scenario.empty()) {
    const Scenario scenario = load_scenario_or_demo(args.scenario, args.overrides);
    if (!scenario.tool)
      throw std::runtime_error(
          fmt::format("{}: no [tool] table, so no tool to write", args.scenario));
    tool = *scenario.tool;
  }
  const TriangleMesh mesh = tool_mesh(tool);
  write_stl(mesh, args.output, args.ascii ? StlFormat::kAscii : StlFormat::kBinary);
  const Aabb box = bounding_box(mesh);
  std::cout << fmt::format(
      "{}: {} triangles, {} vertices; x [{:.4g}, {:.4g}] y [{:.4g}, {:.4g}] z [{:.4g}, {:.4g}] m "
      "(tool frame: axis +z, tip at z = 0); enclosed volume {:.4g} m^3\n",
      args.output, mesh.triangles.size(), mesh.vertices.size(), box.min.x, box.max.x, box.min.y,
      box.max.y, box.min.z, box.max.z, enclosed_volume(mesh));
}

}  // namespace

void add_mesh_command(CLI::App& app) {
  auto args = std::make_shared<MeshArguments>();
  CLI::App* mesh = app.add_subcommand(
      "mesh", "Write the tool of a scenario (the built-in auger if none is given) as STL, in m");
  mesh->add_option("scenario", args->scenario, "Scenario TOML file with a [tool] table")
      ->check(CLI::ExistingFile);
  mesh->add_option("-o,--output", args->output, "STL file to write")->required();
  mesh->add_flag("--ascii", args->ascii, "Write ASCII STL (default: binary)");
  mesh->add_option("--set", args->overrides, "Override a scenario key: KEY=VALUE (repeatable)");
  mesh->callback([args] { mesh_command(*args); });
}

}  // namespace cryodrill::cli
