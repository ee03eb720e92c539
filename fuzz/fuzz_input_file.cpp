// libFuzzer target: the input-file loader and the command line's --set overrides. Every byte
// string either loads or is rejected with an InputError (the one-line message that main turns
// into exit code 2); any other exception, a crash or a sanitizer report is a bug. Lines that
// begin with "--set " are taken out of the file and given as overrides, in order, so that one
// corpus explores both paths and their mix.
#include <string_view>
#include <vector>

#include "fuzz_common.hpp"
#include "onion/setup/config.hpp"

namespace {

struct Split {
  std::string file;
  std::vector<std::string> overrides;
};

Split split_overrides(std::string_view text) {
  constexpr std::string_view prefix = "--set ";
  Split s;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    if (line.substr(0, prefix.size()) == prefix) {
      s.overrides.emplace_back(line.substr(prefix.size()));
    } else {
      s.file.append(line);
      if (end != std::string_view::npos) s.file.push_back('\n');
    }
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Split input = split_overrides({reinterpret_cast<const char*>(data), size});
  const std::string file =
      onion::fuzz::write_scratch(reinterpret_cast<const std::uint8_t*>(input.file.data()),
                                 input.file.size(), "input", ".toml");
  onion::fuzz::expect_load_or_input_error([&] {
    const onion::Options opts = onion::load_options(file, input.overrides);
    // What loads must also survive its own round trip through to_toml.
    (void)onion::to_toml(opts);
  });
  return 0;
}
