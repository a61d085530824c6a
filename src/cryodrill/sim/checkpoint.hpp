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

// Version 5: the contacts hold their contact radius where versions 1 to 4
// held their conductance. A conductance cannot be turned back into its radius
// to the bit, so older files are refused (kOlderCheckpointAdvice says what to
// do); the sample cache keys its samples by kOldestCheckpointVersion, so a
// cached sample this build cannot read is prepared again. Version 6 added
// the further thermal fields at the end of the state (a version 5 file is
// read as having none), version 7 the neighbour list's block grid after them
// (an older file's blocks are read as the slabs they were).
inline constexpr std::uint32_t kCheckpointVersion = 7;
inline constexpr std::uint32_t kOldestCheckpointVersion = 5;
inline constexpr const char* kOlderCheckpointAdvice =
    "it was written by a build before contacts kept their contact radius (commit 5330fd7 "
    "or earlier): continue the run with that build, or start it again";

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

// Reads a checkpoint (versions 5 and 6). Throws CheckpointError for a missing,
// truncated or edited file (checksum), another version, or, when
// `expected_settings_hash` is not zero, a settings hash that differs.
SimulationSnapshot read_checkpoint(const std::filesystem::path& path,
                                   std::uint64_t expected_settings_hash = 0,
                                   CheckpointHeader* header = nullptr);

// A 64-bit FNV-1a hash of a text (for example the resolved TOML of the
// settings a state depends on).
std::uint64_t settings_hash(const std::string& text);

}  // namespace cryodrill
