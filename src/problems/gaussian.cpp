#include "onion/problems/gaussian.hpp"

#include "onion/problems/problem.hpp"
#include "onion/problems/radial_profile.hpp"

namespace onion::problems {

namespace {

class GaussianProblem final : public Problem {
 public:
  [[nodiscard]] std::string_view name() const override { return "gaussian"; }
  [[nodiscard]] bool has_dark_matter() const override { return true; }

  [[nodiscard]] std::vector<KeySpec> keys() const override {
    using namespace keys;
    using GA = GaussianOptions;
    const auto s = problem_section<GA>("gaussian");
    // clang-format off
    return {
      s.key(&GA::delta_0, "delta_0", above(-1), "-", "delta_i(0), eq 23", "initial density contrast at the centre"),
      s.key(&GA::radius, "radius", above(0), "code length", "R_i, eq 23", "e-folding radius of the contrast"),
      s.key(&GA::r_outer, "r_outer", above(0), "code length", "", "outer radius of the sphere simulated"),
      s.key(&GA::t_i, "t_i", above(0), "code time", "t_i, eq 26", "initial time: rho_H = 1/(6 pi t_i^2), H_i = 2/(3 t_i) (G = 1)"),
      s.choice(&GA::velocity, "velocity", initial_velocity_names, "-", "", "initial velocities: Hubble flow (eq 24) or the linear growing mode (§4.1)"),
      s.key(&GA::temperature, "temperature", at_least(0), "K", "", "initial gas temperature (through [gas] mu); 0: cold gas, u = 0"),
    };
    // clang-format on
  }

  void check(const Options& opts, const std::string& origin) const override {
    check_outer_radius(opts, origin, name(), opts.problem<GaussianOptions>().r_outer);
  }

  void build(const Options& opts, State& state) const override {
    const GaussianOptions& o = opts.problem<GaussianOptions>();
    const GaussianPerturbation g(o.delta_0, o.radius, Background::einstein_de_sitter(o.t_i));
    build_shells(g, layout_of(opts, opts.boundary.r_min, o.r_outer, o.velocity, o.temperature),
                 state);
  }
};

}  // namespace

const Problem& gaussian_problem() {
  static const GaussianProblem problem;
  return problem;
}

}  // namespace onion::problems
