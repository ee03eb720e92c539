#include "onion/io/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include <fmt/format.h>

#include "onion/core/error.hpp"

namespace onion {

void create_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec)
    throw InputError(
        fmt::format("cannot create the folder '{}': {}", folder.string(), ec.message()));
}

FolderLock::FolderLock(const std::filesystem::path& folder, const std::string& name,
                       const std::string& what) {
  const std::filesystem::path file = folder / name;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(fmt::format("cannot open '{}': {}", file.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw InputError(
        fmt::format("{}: another onion {} is running in this folder", folder.string(), what));
  }
}

FolderLock::~FolderLock() {
  ::close(fd_);
}

}  // namespace onion
