#pragma once
// What the libFuzzer targets share: the loaders read files, so each input goes to a scratch
// file of this process first; and the property every target checks, that an input either
// loads or is rejected with a one-line InputError (the message main turns into exit code 2).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "onion/core/error.hpp"

namespace onion::fuzz {

// Writes the input to /tmp/onion-fuzz-<name>-<pid><extension> and returns that path.
inline std::string write_scratch(const std::uint8_t* data, std::size_t size, const char* name,
                                 const char* extension) {
  const std::string path =
      "/tmp/onion-fuzz-" + std::string(name) + "-" + std::to_string(getpid()) + extension;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs `load`; aborts (a finding) on a multi-line InputError or on any other exception.
template <class Load>
void expect_load_or_input_error(Load&& load) {
  try {
    load();
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.find('\n') != std::string::npos) {
      std::fprintf(stderr, "multi-line InputError: %s\n", message.c_str());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace onion::fuzz
