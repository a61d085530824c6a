#include "cryodrill/io/vtk_writer.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/scenario/settings.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Checks that every element is closed in order (enough XML to trust the
// structure; attribute syntax is not checked) and returns the first problem.
std::string tag_problem(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t at = 0;
  while ((at = xml.find('<', at)) != std::string::npos) {
    std::size_t end = xml.find('>', at);
    if (end == std::string::npos) {
      return "unterminated tag";
    }
    std::string tag = xml.substr(at + 1, end - at - 1);
    at = end + 1;
    if (tag.starts_with('?')) {
      continue;
    }
    if (tag.ends_with('/')) {
      continue;
    }
    std::string name = tag.substr(0, tag.find_first_of(" \t\n"));
    if (name.starts_with('/')) {
      if (open.empty() || open.back() != name.substr(1)) {
        return "unexpected </" + name + ">";
      }
      open.pop_back();
    } else {
      open.push_back(name);
    }
  }
  return open.empty() ? "" : "unclosed <" + open.back() + ">";
}

// The value of attribute `name` in the first tag that contains `marker`.
std::string attribute(const std::string& xml, const std::string& marker, const std::string& name) {
  std::size_t at = xml.find(marker);
  if (at == std::string::npos) {
    return "";
  }
  std::size_t tag_start = xml.rfind('<', at);
  std::size_t tag_end = xml.find('>', at);
  std::string tag = xml.substr(tag_start, tag_end - tag_start);
  std::size_t key = tag.find(" " + name + "=\"");
  if (key == std::string::npos) {
    return "";
  }
  std::size_t value = key + name.size() + 3;
  return tag.substr(value, tag.find('"', value) - value);
}

struct DataArray {
  bool found = false;
  std::string type;
  int components = 1;
  std::vector<double> values;
};

// Reads the DataArray with Name="name".
DataArray data_array(const std::string& xml, const std::string& name) {
  DataArray array;
  std::string marker = "Name=\"" + name + "\"";
  std::size_t at = xml.find(marker);
  if (at == std::string::npos) {
    return array;
  }
  array.found = true;
  array.type = attribute(xml, marker, "type");
  std::string components = attribute(xml, marker, "NumberOfComponents");
  if (!components.empty()) {
    array.components = std::stoi(components);
  }
  EXPECT_EQ(attribute(xml, marker, "format"), "ascii") << name;
  std::size_t begin = xml.find('>', at) + 1;
  std::size_t end = xml.find("</DataArray>", begin);
  std::istringstream text(xml.substr(begin, end - begin));
  double value = 0.0;
  while (text >> value) {
    array.values.push_back(value);
  }
  EXPECT_TRUE(text.eof()) << name << ": a value is not a number";
  return array;
}

class VtkWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() /
           ("cryodrill_vtk_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

TEST_F(VtkWriterTest, VtuHoldsEveryArrayWithOneValuePerParticle) {
  MaterialTable materials;
  Material soil;
  soil.name = "soil";
  Material steel;
  steel.name = "steel";
  int soil_index = materials.add(soil);
  int steel_index = materials.add(steel);

  ParticleStore particles;
  const int count = 5;
  for (int i = 0; i < count; ++i) {
    particles.add(materials, i % 2 == 0 ? soil_index : steel_index, 0.001 * (i + 1),
                  {0.1 * i, 0.2 * i, 0.3 * i}, 77.15 + i, {1.0 * i, -1.0 * i, 0.5});
  }
  particles.permute({4, 3, 2, 1, 0});

  fs::path path = dir_ / "snapshot_000001.vtu";
  write_particles_vtu(path, particles);
  std::string xml = read_text(path);

  // Structure: a well-nested UnstructuredGrid of `count` vertices.
  EXPECT_EQ(tag_problem(xml), "");
  EXPECT_EQ(attribute(xml, "<VTKFile", "type"), "UnstructuredGrid");
  EXPECT_EQ(attribute(xml, "<VTKFile", "version"), "0.1");
  EXPECT_EQ(attribute(xml, "<Piece", "NumberOfPoints"), std::to_string(count));
  EXPECT_EQ(attribute(xml, "<Piece", "NumberOfCells"), std::to_string(count));

  // Point data: the right type, component count and number of values.
  struct Expected {
    std::string name;
    std::string type;
    int components;
  };
  const Expected expected[] = {
      {"temperature_c", "Float64", 1}, {"radius_m", "Float64", 1}, {"velocity_m_s", "Float64", 3},
      {"material", "Int32", 1},        {"id", "Int32", 1},         {"Points", "Float64", 3},
      {"connectivity", "", 1},         {"offsets", "", 1},         {"types", "UInt8", 1},
  };
  for (const Expected& e : expected) {
    DataArray array = data_array(xml, e.name);
    ASSERT_TRUE(array.found) << e.name;
    if (!e.type.empty()) {
      EXPECT_EQ(array.type, e.type) << e.name;
    }
    EXPECT_EQ(array.components, e.components) << e.name;
    EXPECT_EQ(array.values.size(), static_cast<std::size_t>(count * e.components)) << e.name;
  }

  // Values follow the store's order; temperatures in degrees C.
  DataArray temperature = data_array(xml, "temperature_c");
  DataArray id = data_array(xml, "id");
  DataArray material = data_array(xml, "material");
  DataArray points = data_array(xml, "Points");
  DataArray velocity = data_array(xml, "velocity_m_s");
  for (int i = 0; i < count; ++i) {
    EXPECT_EQ(id.values[i], particles.id[i]);
    EXPECT_EQ(material.values[i], particles.material[i]);
    EXPECT_EQ(temperature.values[i], particles.temperature[i] - kCelsiusToKelvin);
    EXPECT_EQ(points.values[3 * i + 2], particles.position[i].z);
    EXPECT_EQ(velocity.values[3 * i + 1], particles.velocity[i].y);
  }

  // Topology: cell i is vertex i.
  DataArray connectivity = data_array(xml, "connectivity");
  DataArray offsets = data_array(xml, "offsets");
  DataArray types = data_array(xml, "types");
  for (int i = 0; i < count; ++i) {
    EXPECT_EQ(connectivity.values[i], i);
    EXPECT_EQ(offsets.values[i], i + 1);
    EXPECT_EQ(types.values[i], 1);
  }
  EXPECT_FALSE(fs::exists(dir_ / "snapshot_000001.vtu.tmp"));
}

TEST_F(VtkWriterTest, EmptyStoreGivesAValidVtu) {
  fs::path path = dir_ / "empty.vtu";
  write_particles_vtu(path, ParticleStore{});
  std::string xml = read_text(path);
  EXPECT_EQ(tag_problem(xml), "");
  EXPECT_EQ(attribute(xml, "<Piece", "NumberOfPoints"), "0");
  EXPECT_TRUE(data_array(xml, "temperature_c").values.empty());
}

// Every add() leaves a complete .pvd listing every step so far.
TEST_F(VtkWriterTest, PvdListsEveryAddedStepWithItsTime) {
  fs::path path = dir_ / "particles.pvd";
  PvdSeries series(path);
  const std::vector<double> times = {0.0, 0.01, 0.02, 1.0 / 3.0, 12.5};
  for (std::size_t k = 0; k < times.size(); ++k) {
    series.add(times[k], "snapshot_" + std::to_string(k) + ".vtu");
    std::string xml = read_text(path);
    EXPECT_EQ(tag_problem(xml), "") << "after step " << k;
    EXPECT_EQ(attribute(xml, "<VTKFile", "type"), "Collection");

    // Walk the DataSet entries in order.
    std::size_t at = 0;
    std::size_t listed = 0;
    while ((at = xml.find("<DataSet", at)) != std::string::npos) {
      std::string tag = xml.substr(at, xml.find('>', at) - at);
      ASSERT_LE(listed, k);
      EXPECT_EQ(std::strtod(attribute(tag, "<DataSet", "timestep").c_str(), nullptr),
                times[listed]);
      EXPECT_EQ(attribute(tag, "<DataSet", "part"), "0");
      EXPECT_EQ(attribute(tag, "<DataSet", "file"), "snapshot_" + std::to_string(listed) + ".vtu");
      ++listed;
      ++at;
    }
    EXPECT_EQ(listed, k + 1);
  }
  EXPECT_FALSE(fs::exists(dir_ / "particles.pvd.tmp"));
}

TEST_F(VtkWriterTest, PvdEscapesFileNames) {
  fs::path path = dir_ / "odd.pvd";
  PvdSeries series(path);
  series.add(0.5, "a&b\"c<d>.vtu");
  std::string xml = read_text(path);
  EXPECT_EQ(tag_problem(xml), "");
  EXPECT_NE(xml.find("file=\"a&amp;b&quot;c&lt;d&gt;.vtu\""), std::string::npos) << xml;
}

}  // namespace
}  // namespace cryodrill
