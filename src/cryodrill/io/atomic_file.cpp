#include "cryodrill/io/atomic_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace cryodrill {

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  {
    errno = 0;
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      // errno is the open's (the directory removed, or not a directory).
      const std::string cause = errno != 0 ? std::generic_category().message(errno) : "";
      throw std::runtime_error(fmt::format("{}: cannot open for writing{}{}", temporary.string(),
                                           cause.empty() ? "" : ": ", cause));
    }
    errno = 0;
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) {
      // errno is the failed write's or close's (a full disk, a size limit).
      const std::string cause = errno != 0 ? std::generic_category().message(errno) : "";
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error(fmt::format("{}: write failed{}{}", temporary.string(),
                                           cause.empty() ? "" : ": ", cause));
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error(fmt::format("{}: cannot replace: {}", path.string(), error.message()));
  }
}

}  // namespace cryodrill
