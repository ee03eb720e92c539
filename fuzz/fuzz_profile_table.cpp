// libFuzzer target: the initial-profile table loader, and the shells made from what it
// accepts. Every input either loads or is rejected with a one-line InputError.
#include "fuzz_common.hpp"
#include "onion/core/state.hpp"
#include "onion/core/units.hpp"
#include "onion/problems/table_profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = onion::fuzz::write_scratch(data, size, "table", ".txt");
  const bool temperature = size > 0 && (data[0] & 1u);
  onion::fuzz::expect_load_or_input_error([&] {
    const onion::problems::ProfileTable table =
        onion::problems::read_profile_table(file, temperature);
    onion::GasState gas;
    onion::problems::shells_from_table(table, 16, temperature, 0.59, 5.0 / 3.0,
                                       onion::Units::from_cgs(3.0e21, 2.0e43), gas);
  });
  return 0;
}
