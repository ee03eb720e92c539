#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <doctest/doctest.h>

#include "onion/io/text_file.hpp"

using namespace onion;
namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("atomic write replaces the file and leaves no temporary behind") {
  const fs::path dir = fs::path(ONION_BINARY_DIR) / "test-output" / "text_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "summary.json";
  write_text_atomic(file, "old");
  write_text_atomic(file, "{\"new\": 1}\n");
  CHECK(read_all(file) == "{\"new\": 1}\n");
  CHECK_FALSE(fs::exists(dir / "summary.json.tmp"));

  const fs::path missing = dir / "no-such-dir" / "summary.json";
  try {
    write_text_atomic(missing, "x");
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) ==
          "cannot write '" + missing.string() + ".tmp': No such file or directory");
  }
}
