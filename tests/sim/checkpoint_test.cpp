// Checkpoints: a restart from a checkpoint continues bit-for-bit, every field
// survives a write and a read exactly, and damaged, cut, foreign or mismatched
// files are refused with a message that says which check failed.
#include "cryodrill/sim/checkpoint.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "support/fixtures.hpp"
#include "support/mixed_bed.hpp"
#include "support/small_bed.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

Simulation make_bed() {
  return test::mixed_bed();
}

// A few spheres dropped on a floor: a quick, valid state for the error tests.
Simulation make_small() {
  return test::small_bed(test::soil_and_steel({0.48, 0.5, 0.1}));
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

template <class T>
void store(std::string& bytes, std::size_t offset, T value) {
  std::memcpy(bytes.data() + offset, &value, sizeof(T));
}

template <class T>
T load(const std::string& bytes, std::size_t offset) {
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

// Makes the trailer (checksum, length) agree with edited bytes again, so that a
// test reaches the check behind the checksum. FNV-1a 64 is settings_hash().
void reseal(std::string& bytes) {
  const std::size_t body = bytes.size() - 16;
  store<std::uint64_t>(bytes, body, settings_hash(bytes.substr(0, body)));
  store<std::uint64_t>(bytes, body + 8, bytes.size());
}

// A fresh directory under the system temp dir, removed at the end of the test.
class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() /
           ("cryodrill_checkpoint_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A valid checkpoint of make_small() after a few steps.
  fs::path write_small(const std::string& name, std::uint64_t hash = 0) {
    Simulation sim = make_small();
    for (int s = 0; s < 20; ++s)
      sim.step();
    fs::path path = dir_ / name;
    write_checkpoint(path, {kCheckpointVersion, hash, "small"}, sim.snapshot());
    return path;
  }

  // The CheckpointError message for reading `path`, or "" if it reads.
  static std::string error_for(const fs::path& path, std::uint64_t expected_hash = 0) {
    try {
      read_checkpoint(path, expected_hash);
    } catch (const CheckpointError& error) {
      return error.what();
    }
    return "";
  }

  fs::path dir_;
};

// Whether `text` (an error message) contains `phrase`, showing the text if not.
::testing::AssertionResult contains(const std::string& text, const std::string& phrase) {
  if (text.find(phrase) != std::string::npos)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" lacks \"" << phrase << "\"";
}

TEST_F(CheckpointTest, RestartContinuesBitForBit) {
  constexpr int kSteps = 600;

  // Uninterrupted.
  Simulation straight = make_bed();
  for (int s = 0; s < kSteps / 2; ++s)
    straight.step();
  const std::uint64_t halfway_hash = straight.state_hash();
  for (int s = kSteps / 2; s < kSteps; ++s)
    straight.step();

  // Half, a checkpoint, a fresh simulation restored from it, the other half.
  const fs::path path = dir_ / "bed.ckpt";
  {
    Simulation first = make_bed();
    for (int s = 0; s < kSteps / 2; ++s)
      first.step();
    write_checkpoint(path, {kCheckpointVersion, 0, "first half"}, first.snapshot());
  }
  Simulation second = make_bed();
  second.restore(read_checkpoint(path));
  EXPECT_EQ(second.state_hash(), halfway_hash);
  EXPECT_EQ(second.step_count(), static_cast<std::uint64_t>(kSteps / 2));
  const std::uint64_t builds_at_restart = second.neighbors().build_count();
  for (int s = kSteps / 2; s < kSteps; ++s)
    second.step();

  EXPECT_EQ(second.state_hash(), straight.state_hash());
  EXPECT_EQ(second.time(), straight.time());
  EXPECT_EQ(second.step_count(), straight.step_count());
  EXPECT_EQ(second.wall_heat_j(), straight.wall_heat_j());
  EXPECT_EQ(second.diagnostics().contacts, straight.diagnostics().contacts);
  // Guard against a vacuous pass: the state changed in the second half, the
  // list was rebuilt (so the particles were reordered) after the restart, and
  // heat flowed from the floor.
  EXPECT_NE(straight.state_hash(), halfway_hash);
  EXPECT_GT(second.neighbors().build_count(), builds_at_restart);
  EXPECT_NE(straight.wall_heat_j(), 0.0);
}

TEST_F(CheckpointTest, EveryFieldSurvivesWriteAndRead) {
  Simulation sim = make_bed();
  sim.mutable_walls()[0].velocity = {0.0, 0.0, 0.01};  // a moving piston
  for (int s = 0; s < 150; ++s)
    sim.step();
  SimulationSnapshot written = sim.snapshot();
  const std::uint64_t hash = settings_hash("[materials]\nsoil = 1\n");
  const fs::path path = dir_ / "fields.ckpt";
  write_checkpoint(path, {kCheckpointVersion, hash, "prepare"}, written);

  CheckpointHeader header;
  header.version = 0;
  const SimulationSnapshot read = read_checkpoint(path, hash, &header);
  EXPECT_EQ(header.version, kCheckpointVersion);
  EXPECT_EQ(header.settings_hash, hash);
  EXPECT_EQ(header.label, "prepare");

  // Particles.
  const ParticleStore& a = written.particles;
  const ParticleStore& b = read.particles;
  ASSERT_GT(a.size(), 2000u);
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.material, a.material);
  EXPECT_EQ(b.radius, a.radius);
  EXPECT_EQ(b.mass, a.mass);
  EXPECT_EQ(b.inv_mass, a.inv_mass);
  EXPECT_EQ(b.inv_inertia, a.inv_inertia);
  EXPECT_EQ(b.position, a.position);
  EXPECT_EQ(b.velocity, a.velocity);
  EXPECT_EQ(b.angular_velocity, a.angular_velocity);
  EXPECT_EQ(b.force, a.force);
  EXPECT_EQ(b.torque, a.torque);
  EXPECT_EQ(b.temperature, a.temperature);
  EXPECT_EQ(b.heat_flow, a.heat_flow);

  // Walls: the floor at 80 K, the adiabatic cup.
  ASSERT_EQ(read.walls.size(), 2u);
  for (std::size_t w = 0; w < 2; ++w) {
    SCOPED_TRACE(w);
    EXPECT_EQ(read.walls[w].shape, written.walls[w].shape);
    EXPECT_EQ(read.walls[w].point, written.walls[w].point);
    EXPECT_EQ(read.walls[w].normal, written.walls[w].normal);
    EXPECT_EQ(read.walls[w].radius, written.walls[w].radius);
    EXPECT_EQ(read.walls[w].velocity, written.walls[w].velocity);
    EXPECT_EQ(read.walls[w].material, written.walls[w].material);
    EXPECT_EQ(read.walls[w].temperature, written.walls[w].temperature);
  }
  EXPECT_EQ(read.walls[0].temperature, std::optional<double>(80.0));
  EXPECT_EQ(read.walls[1].shape, WallShape::kCylinder);
  EXPECT_FALSE(read.walls[1].temperature.has_value());

  // Neighbour list, with contact history in it.
  const NeighborList::Snapshot& na = written.neighbors;
  const NeighborList::Snapshot& nb = read.neighbors;
  ASSERT_GT(na.partner.size(), 0u);
  EXPECT_EQ(nb.row_start, na.row_start);
  EXPECT_EQ(nb.partner, na.partner);
  EXPECT_EQ(nb.block_start, na.block_start);
  EXPECT_EQ(nb.block_particles, na.block_particles);
  EXPECT_EQ(nb.block_dims, na.block_dims);
  EXPECT_EQ(nb.position_at_build, na.position_at_build);
  EXPECT_EQ(nb.tangential, na.tangential);
  EXPECT_EQ(nb.contact_radius, na.contact_radius);
  EXPECT_EQ(nb.skin, na.skin);
  EXPECT_EQ(nb.build_count, na.build_count);

  // The rest of the state.
  EXPECT_EQ(read.wall_contacts.tangential, written.wall_contacts.tangential);
  EXPECT_EQ(read.wall_contacts.contact_radius, written.wall_contacts.contact_radius);
  EXPECT_EQ(read.counters.time_s, written.counters.time_s);
  EXPECT_EQ(read.counters.step_count, written.counters.step_count);
  EXPECT_EQ(read.heat.thermal_every, written.heat.thermal_every);
  EXPECT_EQ(read.heat.steps_since_heat, written.heat.steps_since_heat);
  EXPECT_EQ(read.heat.wall_heat_j, written.heat.wall_heat_j);
  EXPECT_EQ(read.heat.tool_heat_j, written.heat.tool_heat_j);

  // Bit for bit: writing what was read gives the same file.
  const fs::path again = dir_ / "again.ckpt";
  write_checkpoint(again, header, read);
  EXPECT_EQ(read_bytes(again), read_bytes(path));
}

TEST_F(CheckpointTest, MissingFileIsRefused) {
  EXPECT_TRUE(contains(error_for(dir_ / "nowhere.ckpt"), "cannot open"));
}

TEST_F(CheckpointTest, TruncatedFileIsRefused) {
  const fs::path path = write_small("small.ckpt");
  const std::string bytes = read_bytes(path);
  const std::size_t size = bytes.size();
  const fs::path cut = dir_ / "cut.ckpt";
  for (std::size_t length : {std::size_t{0}, std::size_t{5}, std::size_t{16}, std::size_t{30},
                             std::size_t{36}, std::size_t{100}, size / 2, size - 16, size - 1}) {
    SCOPED_TRACE(length);
    write_bytes(cut, bytes.substr(0, length));
    const std::string error = error_for(cut);
    EXPECT_TRUE(contains(error, "truncated"));
    EXPECT_TRUE(contains(error, cut.string()));
    // Once the header's length field is there, the message gives both sizes.
    if (length >= 36) {
      EXPECT_TRUE(contains(error, fmt::format("({} of {} bytes)", length, size)));
    }
  }
}

TEST_F(CheckpointTest, FlippedByteIsRefused) {
  const fs::path path = write_small("small.ckpt");
  const std::string bytes = read_bytes(path);
  for (std::size_t at : {std::size_t{60}, bytes.size() / 2, bytes.size() - 17}) {
    SCOPED_TRACE(at);
    std::string damaged = bytes;
    damaged[at] ^= 0x10;
    write_bytes(path, damaged);
    EXPECT_TRUE(contains(error_for(path), "checksum mismatch: the file is damaged"));
  }
}

TEST_F(CheckpointTest, WrongMagicIsRefused) {
  const fs::path path = write_small("small.ckpt");
  std::string bytes = read_bytes(path);
  bytes[0] = 'X';
  write_bytes(path, bytes);
  EXPECT_TRUE(contains(error_for(path), "not a cryodrill checkpoint"));

  write_bytes(path, "id,x,y,z,radius\n");
  EXPECT_TRUE(contains(error_for(path), "not a cryodrill checkpoint"));
}

TEST_F(CheckpointTest, WrongVersionIsRefused) {
  const fs::path path = write_small("small.ckpt");
  std::string bytes = read_bytes(path);
  store<std::uint32_t>(bytes, 16, kCheckpointVersion + 1);

  // The version bytes alone: the checksum no longer matches.
  write_bytes(path, bytes);
  EXPECT_TRUE(contains(error_for(path), "checksum mismatch"));

  // An intact file of another version.
  reseal(bytes);
  write_bytes(path, bytes);
  EXPECT_TRUE(contains(error_for(path), "version 8, this build reads versions 5 to 7"));
}

// Versions 1 to 4 held each contact's conductance where version 5 holds its
// radius; an older file is refused with what to do (its run continues with
// the build that wrote it).
TEST_F(CheckpointTest, AnOlderVersionIsRefusedWithWhatToDo) {
  const fs::path path = write_small("small.ckpt");
  std::string bytes = read_bytes(path);
  for (std::uint32_t version : {1u, 4u}) {
    store<std::uint32_t>(bytes, 16, version);
    reseal(bytes);
    write_bytes(path, bytes);
    const std::string error = error_for(path);
    EXPECT_TRUE(
        contains(error, fmt::format("version {}, this build reads versions 5 to 7", version)))
        << error;
    EXPECT_TRUE(contains(error, "continue the run with that build")) << error;
  }
}

// Version 6 added the further thermal fields after the sleeping state, and
// version 7 the neighbour list's block grid after them. An older file (the
// runs and cached samples of builds e58715a to b6a45b7 wrote version 5, those
// to 6f2a031 version 6) still loads: as having no fields, and with its blocks
// the slabs they were, (count, 1, 1). They are made here from a version 7
// file without fields and without driver state whose list is cut into slabs
// (one block axis), by taking out its grid, then its field count.
TEST_F(CheckpointTest, OlderVersionsLoadWithoutFieldsAndWithSlabs) {
  Simulation sim = make_small();
  for (int s = 0; s < 20; ++s)
    sim.step();
  SimulationSnapshot slabbed = sim.snapshot();
  NeighborList slabs;
  slabs.set_block_axes(1);
  slabs.build(sim.particles(), sim.skin());
  slabbed.neighbors = slabs.snapshot();
  const fs::path path = dir_ / "v7.ckpt";
  write_checkpoint(path, {kCheckpointVersion, 0, "small"}, slabbed);
  std::string bytes = read_bytes(path);
  const std::size_t grid_at = bytes.size() - 16 - 8 - 12;
  const auto& dims = slabbed.neighbors.block_dims;
  ASSERT_GT(dims[0], 1u);
  ASSERT_EQ(dims[1] * dims[2], 1u);
  ASSERT_EQ(load<std::uint32_t>(bytes, grid_at), dims[0]);
  ASSERT_EQ(bytes.substr(grid_at - 8, 8), std::string(8, '\0')) << "no fields";
  ASSERT_EQ(bytes.substr(grid_at + 12, 8), std::string(8, '\0')) << "no driver state";
  for (const std::uint32_t version : {6u, 5u}) {
    SCOPED_TRACE("version " + std::to_string(version));
    bytes.erase(version == 6 ? grid_at : grid_at - 8, version == 6 ? 12 : 8);
    store<std::uint32_t>(bytes, 16, version);
    store<std::uint64_t>(bytes, 28, bytes.size());  // the header's file length
    reseal(bytes);
    const fs::path old = dir_ / fmt::format("v{}.ckpt", version);
    write_bytes(old, bytes);

    CheckpointHeader header;
    const SimulationSnapshot read = read_checkpoint(old, 0, &header);
    EXPECT_EQ(header.version, version);
    EXPECT_TRUE(read.fields.empty());
    EXPECT_EQ(read.neighbors.block_dims, dims);
    // Written again, it is the version 7 file byte for byte.
    const fs::path again = dir_ / "again.ckpt";
    header.version = kCheckpointVersion;
    write_checkpoint(again, header, read);
    EXPECT_EQ(read_bytes(again), read_bytes(path));
  }
}

// A block grid that does not give the list's block count is damage.
TEST_F(CheckpointTest, ABlockGridOfAnotherCountIsDamage) {
  const fs::path path = write_small("grid.ckpt");
  std::string bytes = read_bytes(path);
  const std::size_t grid_at = bytes.size() - 16 - 8 - 12;
  store<std::uint32_t>(bytes, grid_at, load<std::uint32_t>(bytes, grid_at) + 1);
  reseal(bytes);
  write_bytes(path, bytes);
  EXPECT_TRUE(contains(error_for(path), "block grid")) << error_for(path);
}

TEST_F(CheckpointTest, DriverStateRoundTrips) {
  const Simulation sim = make_small();
  const fs::path path = dir_ / "driver.ckpt";
  const std::string state = std::string("{\"rows\": 3}") + '\0' + "binary tail";
  write_checkpoint(path, {kCheckpointVersion, 0, "run", state}, sim.snapshot());
  CheckpointHeader header;
  read_checkpoint(path, 0, &header);
  EXPECT_EQ(header.driver_state, state);
}

TEST_F(CheckpointTest, OtherSettingsAreRefused) {
  const std::uint64_t ours = settings_hash("time_step_s = 1e-6\n");
  const std::uint64_t theirs = settings_hash("time_step_s = 2e-6\n");
  ASSERT_NE(ours, theirs);
  const fs::path path = write_small("small.ckpt", ours);

  const std::string error = error_for(path, theirs);
  EXPECT_TRUE(contains(error, "written for other settings (hash "));
  EXPECT_TRUE(contains(error, "it belongs to a different scenario"));
  EXPECT_TRUE(contains(error, fmt::format("{:016x}", ours)));
  // The right hash, or none asked for, reads.
  EXPECT_EQ(error_for(path, ours), "");
  EXPECT_EQ(error_for(path, 0), "");
}

TEST_F(CheckpointTest, HugeCountIsRefusedWithoutAllocating) {
  const fs::path path = write_small("small.ckpt");
  std::string bytes = read_bytes(path);
  // The particle id count follows the label ("small", 5 bytes) at offset 36 + 4.
  ASSERT_EQ(bytes.substr(40, 5), "small");
  store<std::uint64_t>(bytes, 45, std::uint64_t{1} << 61);
  reseal(bytes);
  write_bytes(path, bytes);
  EXPECT_TRUE(contains(error_for(path), "the file is damaged"));
}

TEST_F(CheckpointTest, WriteReplacesAtomically) {
  const fs::path path = dir_ / "run.ckpt";
  Simulation sim = make_small();
  write_checkpoint(path, {kCheckpointVersion, 0, "first"}, sim.snapshot());
  EXPECT_FALSE(fs::exists(dir_ / "run.ckpt.tmp"));

  // Over an existing checkpoint: the new one replaces it whole.
  for (int s = 0; s < 5; ++s)
    sim.step();
  write_checkpoint(path, {kCheckpointVersion, 0, "second"}, sim.snapshot());
  EXPECT_FALSE(fs::exists(dir_ / "run.ckpt.tmp"));
  CheckpointHeader header;
  const SimulationSnapshot read = read_checkpoint(path, 0, &header);
  EXPECT_EQ(header.label, "second");
  EXPECT_EQ(read.counters.step_count, 5u);
  EXPECT_EQ(std::vector<fs::path>(fs::directory_iterator(dir_), fs::directory_iterator()),
            std::vector<fs::path>{path});

  // A directory that does not exist: a CheckpointError naming the file.
  EXPECT_THROW(write_checkpoint(dir_ / "missing" / "run.ckpt", {}, sim.snapshot()),
               CheckpointError);
}

TEST(CheckpointSettingsHash, IsFnv1a64) {
  // Reference values of FNV-1a 64 (offset basis, and the published test vectors).
  EXPECT_EQ(settings_hash(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(settings_hash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(settings_hash("foobar"), 0x85944171f73967e8ull);
}

}  // namespace
}  // namespace cryodrill
