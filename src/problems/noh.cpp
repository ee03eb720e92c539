#include "onion/problems/noh.hpp"

#include "onion/problems/problem.hpp"

namespace onion::problems {

namespace {

class NohProblem final : public Problem {
 public:
  [[nodiscard]] std::string_view name() const override { return "noh"; }

  [[nodiscard]] std::vector<KeySpec> keys() const override {
    using namespace keys;
    using N = NohOptions;
    const auto s = problem_section<N>("noh");
    // clang-format off
    return {
      s.key(&N::density, "density", above(0), "code density", "", "density rho_0 of the infalling gas"),
      s.key(&N::speed, "speed", above(0), "code velocity", "", "speed v_0 of the infall towards the centre"),
      s.key(&N::u, "u", at_least(0), "code specific energy", "", "specific internal energy of the infalling gas (cold: small or 0)"),
      s.key(&N::r_outer, "r_outer", above(0), "code length", "", "outer radius of the sphere simulated; the exact solution holds while the outer edge's rarefaction has not reached the shock"),
      s.choice(&N::spacing, "spacing", zone_spacing_names, "-", "", "zone layout: equal masses, equal widths in r, or widths growing outwards by ratio"),
      s.key(&N::ratio, "ratio", between(incl(0.5), incl(2)), "-", "", "spacing = \"geometric\": ratio of neighbouring zones' widths, outer to inner"),
    };
    // clang-format on
  }

  void check(const Options& opts, const std::string& origin) const override {
    check_centred_test(opts, origin, name(), "falls onto the centre");
  }

  void build(const Options& opts, State& state) const override {
    const NohOptions& o = opts.problem<NohOptions>();
    const auto n = static_cast<std::size_t>(opts.initial.n_shells);
    fill_uniform_sphere(state.gas, o.spacing, o.r_outer, n, o.ratio, o.density, o.u);
    for (std::size_t i = 1; i <= n; ++i) state.gas.v[i] = -o.speed;
    state.core_mass = 0.0;
  }
};

}  // namespace

const Problem& noh_problem() {
  static const NohProblem problem;
  return problem;
}

}  // namespace onion::problems
