#include "onion/problems/tophat.hpp"

#include "onion/problems/problem.hpp"
#include "onion/problems/radial_profile.hpp"

namespace onion::problems {

namespace {

class TophatProblem final : public Problem {
 public:
  [[nodiscard]] std::string_view name() const override { return "tophat"; }
  [[nodiscard]] bool has_dark_matter() const override { return true; }

  [[nodiscard]] std::vector<KeySpec> keys() const override {
    using namespace keys;
    using TH = TophatOptions;
    const auto s = problem_section<TH>("tophat");
    // clang-format off
    return {
      s.key(&TH::delta_i, "delta_i", above(-1), "-", "delta_i, eq 35", "initial density contrast inside R_i"),
      s.key(&TH::radius, "radius", above(0), "code length", "R_i, eq 35", "radius of the top hat"),
      s.key(&TH::r_outer, "r_outer", above(0), "code length", "", "outer radius of the sphere simulated (unperturbed density rho_H beyond R_i)"),
      s.key(&TH::t_i, "t_i", above(0), "code time", "t_i, eq 26", "initial time: rho_H = 1/(6 pi t_i^2), H_i = 2/(3 t_i) (G = 1)"),
      s.choice(&TH::velocity, "velocity", initial_velocity_names, "-", "", "initial velocities: Hubble flow v = H_i r (eq 24) or the linear growing mode v = H_i r (1 - deltabar/3) (§4.1)"),
      s.key(&TH::temperature, "temperature", at_least(0), "K", "", "initial gas temperature (through [gas] mu); 0: cold gas, u = 0"),
    };
    // clang-format on
  }

  void check(const Options& opts, const std::string& origin) const override {
    check_outer_radius(opts, origin, name(), opts.problem<TophatOptions>().r_outer);
  }

  void build(const Options& opts, State& state) const override {
    const TophatOptions& o = opts.problem<TophatOptions>();
    const Tophat hat(o.delta_i, o.radius, Background::einstein_de_sitter(o.t_i));
    build_shells(hat, layout_of(opts, opts.boundary.r_min, o.r_outer, o.velocity, o.temperature),
                 state);
  }
};

}  // namespace

const Problem& tophat_problem() {
  static const TophatProblem problem;
  return problem;
}

}  // namespace onion::problems
