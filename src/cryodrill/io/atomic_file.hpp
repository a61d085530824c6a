// Atomic file replacement: every output file that a reader (ParaView, a
// restart, a user) may open while a run goes on is written through this, so it
// is seen either whole and old or whole and new, never half written.
#pragma once

#include <filesystem>
#include <string_view>

namespace cryodrill {

// Writes `contents` to `path`.tmp, then renames it over `path`. Throws
// std::runtime_error naming the file when it cannot.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace cryodrill
