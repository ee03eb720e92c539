#pragma once
#include <filesystem>

#include "onion/io/folder_lock.hpp"
#include "onion/io/run_report.hpp"
#include "onion/sim/simulation.hpp"

namespace onion {

// A fresh run into its folder, as `onion run` and the Python package's onion.run make it:
// the folder created (with its parents) and held against a second run in it (io/folder_lock.hpp)
// while `sim` runs. Throws InputError if the folder cannot be made or is held.
RunSummary run_in_folder(Simulation& sim, const std::filesystem::path& dir);

// The lock a run holds on its folder: two runs writing into one folder would interleave their
// snapshots and history (a sweep's runs lock their own folders below the sweep's).
FolderLock run_lock(const std::filesystem::path& dir);

}  // namespace onion
