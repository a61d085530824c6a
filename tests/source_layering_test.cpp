// The library's include graph against the layers that src/README.md states:
// a file includes headers from its own folder and from folders on earlier
// lines only. Any other include is a cycle waiting to happen.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = fs::path(CRYODRILL_SOURCE_DIR) / "src";
constexpr const char* kRoot = "";  // the headers at src/cryodrill/ itself

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Folder name -> layer (1 = lowest), from the numbered list between the
// README's markers: "N. `a`, `b` ...: what they are". The root's headers
// share the first layer.
std::map<std::string, int> layers_from_readme(const std::string& readme) {
  std::map<std::string, int> layers;
  const std::size_t begin = readme.find("<!-- layers");
  const std::size_t end = readme.find("<!-- end of layers -->");
  if (begin == std::string::npos || end == std::string::npos)
    return layers;
  std::istringstream lines(readme.substr(begin, end - begin));
  const std::regex item(R"(^(\d+)\. (.*)$)");
  const std::regex folder("`([a-z_]+)`");
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, item))
      continue;
    const int layer = std::stoi(m[1]);
    // The folders are the backquoted names before the first ":".
    const std::string names = m[2].str().substr(0, m[2].str().find(':'));
    for (auto it = std::sregex_iterator(names.begin(), names.end(), folder);
         it != std::sregex_iterator(); ++it)
      layers[(*it)[1]] = layer;
    if (layer == 1)
      layers[kRoot] = 1;
  }
  return layers;
}

struct Include {
  std::string file;  // relative to src/, for the message
  int line = 0;
  std::string from;  // folder of the including file
  std::string to;    // folder of the included header
};

// The folder of "cryodrill/<folder>/x.hpp" (kRoot for "cryodrill/x.hpp").
std::string folder_of(const std::string& path_in_cryodrill) {
  const std::size_t slash = path_in_cryodrill.find('/');
  return slash == std::string::npos ? kRoot : path_in_cryodrill.substr(0, slash);
}

std::vector<Include> includes_in(const std::string& file, const std::string& text) {
  std::vector<Include> found;
  const std::regex include(R"rx(^\s*#\s*include\s*"cryodrill/([^"]+)")rx");
  const std::string from = folder_of(file.substr(std::string("cryodrill/").size()));
  std::istringstream lines(text);
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    std::smatch m;
    if (std::regex_search(line, m, include))
      found.push_back({file, number, from, folder_of(m[1])});
  }
  return found;
}

// One message per include that breaks the layers.
std::vector<std::string> violations(const std::map<std::string, int>& layers,
                                    const std::vector<Include>& includes) {
  std::vector<std::string> out;
  const auto name = [](const std::string& folder) {
    return folder == kRoot ? std::string("the root") : folder;
  };
  for (const Include& inc : includes) {
    if (inc.to == inc.from)
      continue;
    const auto from = layers.find(inc.from);
    const auto to = layers.find(inc.to);
    std::string why;
    if (from == layers.end())
      why = name(inc.from) + " is not in src/README.md's layers";
    else if (to == layers.end())
      why = name(inc.to) + " is not in src/README.md's layers";
    else if (to->second >= from->second)
      why = name(inc.from) + " (layer " + std::to_string(from->second) + ") may not include " +
            name(inc.to) + " (layer " + std::to_string(to->second) + ")";
    if (!why.empty())
      out.push_back(inc.file + ":" + std::to_string(inc.line) + ": " + why);
  }
  return out;
}

std::vector<Include> library_includes() {
  std::vector<Include> all;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(kSourceDir / "cryodrill")) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".hpp" && ext != ".cpp" && ext != ".in"))
      continue;
    const std::string file = fs::relative(e.path(), kSourceDir).generic_string();
    for (Include& inc : includes_in(file, read_text(e.path())))
      all.push_back(std::move(inc));
  }
  return all;
}

TEST(SourceLayering, NoFolderIncludesALaterOrSameLayer) {
  const std::map<std::string, int> layers = layers_from_readme(read_text(kSourceDir / "README.md"));
  ASSERT_GE(layers.size(), 10u) << "src/README.md's list of layers was not found";
  const std::vector<Include> includes = library_includes();
  ASSERT_GT(includes.size(), 100u) << "too few includes found under " << kSourceDir;
  std::string report;
  for (const std::string& v : violations(layers, includes))
    report += v + "\n";
  EXPECT_TRUE(report.empty()) << report;
}

TEST(SourceLayering, EveryFolderIsInTheListAndEveryListedFolderExists) {
  const std::map<std::string, int> layers = layers_from_readme(read_text(kSourceDir / "README.md"));
  for (const fs::directory_entry& e : fs::directory_iterator(kSourceDir / "cryodrill"))
    if (e.is_directory())
      EXPECT_TRUE(layers.count(e.path().filename().string()))
          << e.path().filename() << " is not in src/README.md's layers";
  for (const auto& [folder, layer] : layers)
    if (folder != kRoot)
      EXPECT_TRUE(fs::is_directory(kSourceDir / "cryodrill" / folder))
          << "src/README.md lists " << folder << " (layer " << layer << "), which does not exist";
}

// The check itself: an include upwards, one across a line and one of an
// unlisted folder are each caught; one downwards and one within a folder are not.
TEST(SourceLayering, TheCheckCatchesUpwardSidewaysAndUnknownIncludes) {
  const std::map<std::string, int> layers = layers_from_readme(
      "<!-- layers -->\n1. `math`: x\n2. `io`, `mesh`: y\n3. `sim`: z\n"
      "<!-- end of layers -->\n");
  ASSERT_EQ(layers.size(), 5u);  // the four folders and the root
  const std::vector<Include> includes =
      includes_in("cryodrill/io/a.cpp",
                  "#include \"cryodrill/math/vec3.hpp\"\n"  // down: fine
                  "#include \"cryodrill/io/b.hpp\"\n"       // its own folder: fine
                  "#include \"cryodrill/parallel.hpp\"\n"   // the root: fine
                  "#include \"cryodrill/sim/s.hpp\"\n"      // up
                  "  #include \"cryodrill/mesh/m.hpp\"\n"   // the same line
                  "#include \"cryodrill/gpu/g.hpp\"\n");    // not listed
  const std::vector<std::string> found = violations(layers, includes);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0], "cryodrill/io/a.cpp:4: io (layer 2) may not include sim (layer 3)");
  EXPECT_EQ(found[1], "cryodrill/io/a.cpp:5: io (layer 2) may not include mesh (layer 2)");
  EXPECT_EQ(found[2], "cryodrill/io/a.cpp:6: gpu is not in src/README.md's layers");
}

}  // namespace
