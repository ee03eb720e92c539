#include "onion/core/build_info.hpp"

#include <H5public.h>
#include <sundials/sundials_config.h>
#include <zlib.h>

#include <fmt/format.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <toml.hpp>

namespace onion {

namespace build_detail {
const char* git_commit();  // generated at build time (cmake/git_commit.cmake)
}  // namespace build_detail

const BuildInfo& build_info() {
  static const BuildInfo info = [] {
    BuildInfo b;
    b.version = ONION_VERSION;
    b.git_commit = build_detail::git_commit();
    b.build_type = ONION_BUILD_TYPE;
    b.compiler = ONION_COMPILER;
    b.sanitizers = ONION_SANITIZERS;
    b.libraries = {
        {"SUNDIALS", SUNDIALS_VERSION},
        {"HDF5", fmt::format("{}.{}.{}", H5_VERS_MAJOR, H5_VERS_MINOR, H5_VERS_RELEASE)},
        {"Eigen",
         fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
        {"fmt",
         fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
        {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR,
                                      NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
        {"toml11",
         fmt::format("{}.{}.{}", TOML11_VERSION_MAJOR, TOML11_VERSION_MINOR, TOML11_VERSION_PATCH)},
        {"zlib", ZLIB_VERSION},
    };
    return b;
  }();
  return info;
}

std::string library_versions() {
  std::string text;
  for (const auto& [name, version] : build_info().libraries)
    text += fmt::format("{}{} {}", text.empty() ? "" : ", ", name, version);
  return text;
}

}  // namespace onion
