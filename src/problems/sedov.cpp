#include "onion/problems/sedov.hpp"

#include <fmt/format.h>

#include "onion/core/error.hpp"
#include "onion/problems/problem.hpp"

namespace onion::problems {

namespace {

class SedovProblem final : public Problem {
 public:
  [[nodiscard]] std::string_view name() const override { return "sedov"; }

  [[nodiscard]] std::vector<KeySpec> keys() const override {
    using namespace keys;
    using S = SedovOptions;
    const auto s = problem_section<S>("sedov");
    // clang-format off
    return {
      s.key(&S::density, "density", above(0), "code density", "", "density rho_0 of the gas at rest"),
      s.key(&S::energy, "energy", above(0), "code energy", "", "energy E of the explosion, put as heat into the innermost zones"),
      s.key(&S::u, "u", at_least(0), "code specific energy", "", "specific internal energy of the gas outside the heated zones (cold: small or 0)"),
      s.key(&S::r_outer, "r_outer", above(0), "code length", "", "outer radius of the sphere simulated; the similarity solution holds while the shock is inside it"),
      s.key(&S::zones, "zones", at_least(1), "-", "", "number of innermost zones that share E, in proportion to their masses (radius = 0)"),
      s.key(&S::radius, "radius", at_least(0), "code length", "", "if > 0: E goes into every zone inside this radius instead"),
      s.choice(&S::spacing, "spacing", zone_spacing_names, "-", "", "zone layout: equal masses, equal widths in r, or widths growing outwards by ratio"),
      s.key(&S::ratio, "ratio", between(incl(0.5), incl(2)), "-", "", "spacing = \"geometric\": ratio of neighbouring zones' widths, outer to inner"),
    };
    // clang-format on
  }

  void check(const Options& opts, const std::string& origin) const override {
    check_centred_test(opts, origin, name(), "explodes at the centre");
    const SedovOptions& o = opts.problem<SedovOptions>();
    if (o.radius == 0.0 && o.zones > opts.initial.n_shells)
      throw InputError(fmt::format("{}: [sedov] zones = {} must be at most [initial] n_shells = {}",
                                   origin, o.zones, opts.initial.n_shells));
    if (o.radius >= o.r_outer)
      throw InputError(fmt::format("{}: [sedov] radius = {} must be < r_outer = {}", origin,
                                   keys::format_real(o.radius), keys::format_real(o.r_outer)));
  }

  void build(const Options& opts, State& state) const override {
    const SedovOptions& o = opts.problem<SedovOptions>();
    const auto n = static_cast<std::size_t>(opts.initial.n_shells);
    GasState& gas = state.gas;
    fill_uniform_sphere(gas, o.spacing, o.r_outer, n, o.ratio, o.density, o.u);
    std::size_t heated = static_cast<std::size_t>(o.zones);
    if (o.radius > 0.0) {
      heated = 1;  // at least the innermost
      while (heated < n && gas.r[heated + 1] <= o.radius) ++heated;
    }
    double mass = 0.0;
    for (std::size_t i = 0; i < heated; ++i) mass += gas.dm[i];
    // The same specific energy in each: E is shared by mass, on top of the cold gas's.
    for (std::size_t i = 0; i < heated; ++i) gas.u[i] += o.energy / mass;
    state.core_mass = 0.0;
  }
};

}  // namespace

const Problem& sedov_problem() {
  static const SedovProblem problem;
  return problem;
}

}  // namespace onion::problems
