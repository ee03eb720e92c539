// libFuzzer target: the initial-profile table loader, and the shells made from what it
// accepts. Every input either loads or is rejected with a one-line InputError.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "onion/core/error.hpp"
#include "onion/core/state.hpp"
#include "onion/core/units.hpp"
#include "onion/setup/table_profile.hpp"

namespace {
const std::string& scratch_file() {
  static const std::string path = "/tmp/onion-fuzz-table-" + std::to_string(getpid()) + ".txt";
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const bool temperature = size > 0 && (data[0] & 1u);
  try {
    const onion::ProfileTable table = onion::read_profile_table(scratch_file(), temperature);
    onion::GasState gas;
    onion::shells_from_table(table, 16, temperature, 0.59, 5.0 / 3.0,
                             onion::Units::from_cgs(3.0e21, 2.0e43), gas);
  } catch (const onion::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
