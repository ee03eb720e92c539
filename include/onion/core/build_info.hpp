#pragma once
#include <string>
#include <utility>
#include <vector>

// What this binary is, for `onion --version` and every output (run.h5's root attributes,
// summary.json): the version, the git commit it was built from, how it was built, and the
// versions of the libraries it was compiled against.
namespace onion {

struct BuildInfo {
  std::string version;     // onion's
  std::string git_commit;  // 12 hex digits, " (modified)" if the tracked files differed
  std::string build_type;  // CMAKE_BUILD_TYPE
  std::string compiler;    // id and version
  std::string sanitizers;  // ONION_SANITIZE, or "none"
  std::vector<std::pair<std::string, std::string>> libraries;  // name, version
};

const BuildInfo& build_info();

// "SUNDIALS 6.4.1, HDF5 1.10.8, ...".
std::string library_versions();

}  // namespace onion
