#include "onion/problems/table.hpp"

#include <fmt/format.h>

#include "onion/core/error.hpp"
#include "onion/problems/problem.hpp"
#include "onion/problems/table_profile.hpp"

namespace onion::problems {

namespace {

class Table final : public Problem {
 public:
  [[nodiscard]] std::string_view name() const override { return "table"; }

  [[nodiscard]] std::vector<KeySpec> keys() const override {
    using namespace keys;
    using T = TableOptions;
    const auto s = problem_section<T>("table");
    // clang-format off
    return {
      s.path(&T::file, "file", "profile table, one row of r, rho, v, u or T per edge; relative to the input file"),
      s.choice(&T::energy, "energy", table_energy_names, "-", "", "fourth table column: specific energy u (code units) or temperature T (K)"),
      s.choice(&T::spacing, "spacing", zone_spacing_names, "-", "", "zone layout: equal masses (of the table's density), equal widths in r, or widths growing outwards by ratio"),
      s.key(&T::ratio, "ratio", between(incl(0.5), incl(2)), "-", "", "spacing = \"geometric\": ratio of neighbouring zones' widths, outer to inner"),
    };
    // clang-format on
  }

  void check(const Options& opts, const std::string& origin) const override {
    if (opts.problem<TableOptions>().file.empty())
      throw InputError(origin +
                       ": [initial] profile = \"table\" needs [table] file, the table to read");
  }

  void build(const Options& opts, State& state) const override {
    const TableOptions& to = opts.problem<TableOptions>();
    const bool temperature = to.energy == TableEnergy::temperature;
    const ProfileTable table = read_profile_table(to.file, temperature);
    if (table.r.front() != opts.boundary.r_min)
      throw InputError(
          fmt::format("{}: [boundary] r_min = {}: must equal the innermost radius of the profile "
                      "table {}, r = {}",
                      opts.source_file, opts.boundary.r_min, to.file, table.r.front()));
    shells_from_table(table, static_cast<std::size_t>(opts.initial.n_shells), temperature,
                      opts.gas.mu, opts.gas.gamma, run_units(opts), state.gas, to.spacing,
                      to.ratio);
    state.core_mass = 0.0;
  }
};

}  // namespace

const Problem& table_problem() {
  static const Table problem;
  return problem;
}

}  // namespace onion::problems
