#include "onion/io/text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>
#include <unistd.h>

namespace onion {
namespace {

// Removes the temporary file, which must not be left behind to be mistaken for output.
[[noreturn]] void fail_write(const std::filesystem::path& tmp, const std::filesystem::path& file,
                             int error) {
  std::remove(tmp.c_str());
  throw std::runtime_error(
      fmt::format("cannot write '{}': {}", file.string(), std::strerror(error)));
}

}  // namespace

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) fail_write(tmp, tmp, errno);
  // fsync before the rename: otherwise a crash soon after could leave the new name pointing
  // at data that never reached the disk.
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                       std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  const int write_error = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written) fail_write(tmp, tmp, write_error);
  if (!closed) fail_write(tmp, tmp, errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail_write(tmp, path, errno);
}

}  // namespace onion
