#pragma once
#include <filesystem>
#include <string>

namespace onion {

// One onion process at a time per output folder: an exclusive flock on FOLDER/NAME, held while
// the FolderLock exists. Two runs (or two sweeps) writing into one folder would interleave
// their files. The kernel releases the lock however the process ends, SIGKILL included, so a
// lock file left behind never blocks the next run. The folder must exist. Throws InputError
// "FOLDER: another onion WHAT is running in this folder" if another process holds the lock.
// Creates `folder` and its parents if they do not exist. One that cannot be created (a file
// in the way, a name too long, a read-only filesystem) is bad input: InputError "cannot
// create the folder 'FOLDER': REASON".
void create_folder(const std::filesystem::path& folder);

class FolderLock {
 public:
  FolderLock(const std::filesystem::path& folder, const std::string& name, const std::string& what);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace onion
