#pragma once
// A folder of its own per test, removed afterwards, so that parallel tests do not share files.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace onion::testing {

class ScratchDir {
 public:
  // /tmp/onion-test-<prefix>-<pid>-<count>; write() without a name writes `default_name`.
  ScratchDir(std::string_view prefix, std::string default_name)
      : default_name_(std::move(default_name)) {
    static int count = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("onion-test-" + std::string(prefix) + "-" + std::to_string(::getpid()) + "-" +
             std::to_string(count++));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::filesystem::path write(std::string_view text, const std::string& name = "") const {
    const std::filesystem::path file = path_ / (name.empty() ? default_name_ : name);
    std::ofstream(file) << text;
    return file;
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::string default_name_;
  std::filesystem::path path_;
};

}  // namespace onion::testing
