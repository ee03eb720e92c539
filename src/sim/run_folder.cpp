#include "onion/sim/run_folder.hpp"

#include "onion/io/folder_lock.hpp"

namespace onion {

FolderLock run_lock(const std::filesystem::path& dir) {
  return {dir, "run.lock", "run"};
}

RunSummary run_in_folder(Simulation& sim, const std::filesystem::path& dir) {
  create_folder(dir);
  const FolderLock lock = run_lock(dir);
  return sim.run(dir);
}

}  // namespace onion
