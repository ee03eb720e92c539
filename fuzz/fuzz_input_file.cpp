// libFuzzer target: the input-file loader. Every byte string either loads or is rejected with
// an InputError (the one-line message that main turns into exit code 2); any other exception,
// a crash or a sanitizer report is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "onion/core/error.hpp"
#include "onion/setup/config.hpp"

namespace {
const std::string& scratch_file() {
  static const std::string path = "/tmp/onion-fuzz-input-" + std::to_string(getpid()) + ".toml";
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const onion::Options opts = onion::load_options(scratch_file());
    // What loads must also survive its own round trip through to_toml.
    (void)onion::to_toml(opts);
  } catch (const onion::InputError& e) {
    const std::string message = e.what();
    if (message.find('\n') != std::string::npos) {
      std::fprintf(stderr, "multi-line InputError: %s\n", message.c_str());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
