// Checkpoints: the whole evolving state of a Simulation in one versioned
// binary file, written atomically (temporary file, then rename) and protected
// by a checksum. Loading verifies the magic, the version, the checksum and the
// settings hash, and refuses a damaged or mismatched file with a message that
// says which check failed. Restoring a checkpoint into a Simulation built from
// the same scenario continues bit-for-bit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Version 2 added the driver's state after the snapshot, version 3 the
// sleeping state before it (older files are read as having none); version 4
// dropped a random-number state that nothing used (older files' is skipped).
inline constexpr std::uint32_t kCheckpointVersion = 4;

struct CheckpointHeader {
  std::uint32_t version = kCheckpointVersion;
  // Hash of the settings the state belongs to (callers choose what enters it,
  // e.g. the materials, walls and time step; see settings_hash()).
  std::uint64_t settings_hash = 0;
  std::string label;  // free text: what wrote it ("prepare", "run"), for humans
  // The state of whatever drives the simulation (a drilling run, the run's
  // schedules), as its own text; empty when there is none.
  std::string driver_state = {};
};

// Writes `snapshot` with `header` (its driver_state too) to `path` atomically.
void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      const SimulationSnapshot& snapshot);

// Reads a checkpoint (versions 1 to 4). Throws CheckpointError for a missing,
// truncated or edited file (checksum), another version, or, when
// `expected_settings_hash` is not zero, a settings hash that differs.
SimulationSnapshot read_checkpoint(const std::filesystem::path& path,
                                   std::uint64_t expected_settings_hash = 0,
                                   CheckpointHeader* header = nullptr);

// A 64-bit FNV-1a hash of a text (for example the resolved TOML of the
// settings a state depends on).
std::uint64_t settings_hash(const std::string& text);

}  // namespace cryodrill
