// libFuzzer target: the UV background loaders (TREECOOL layout, spectrum table, J_21 history),
// and the background made from what they accept, evaluated across its redshifts. Every input
// either loads or is rejected with a one-line InputError.
#include <cmath>

#include "fuzz_common.hpp"
#include "onion/cooling/uv_background.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = onion::fuzz::write_scratch(data, size, "uvb", ".txt");
  using namespace onion::cooling;
  const auto check = [](const UVBackground& background) {
    for (const double z : {0.0, 0.5, 3.0, 9.0, 1e3}) {
      const PhotoRates r = background.rates(z);
      if (!std::isfinite(r.gamma_HI) || r.gamma_HI < 0.0 || !std::isfinite(r.heat_HeI))
        std::abort();  // loaded rates stay valid
    }
  };
  onion::fuzz::expect_load_or_input_error([&] { check(UVBackground::table(read_treecool(file))); });
  // The same bytes as a spectrum table and as a J_21 history.
  onion::fuzz::expect_load_or_input_error(
      [&] { check(UVBackground::table(read_spectrum(file, CrossSections::verner))); });
  onion::fuzz::expect_load_or_input_error(
      [&] { check(UVBackground::table(read_j21_history(file, 1.0, CrossSections::osterbrock))); });
  return 0;
}
