#include "onion/problems/peak.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/problems/problem.hpp"
#include "onion/problems/radial_profile.hpp"

namespace onion::problems {

namespace {

PeakPerturbation peak_perturbation(const Options& opts, const PeakCollapse& pc) {
  const PeakOptions& o = opts.problem<PeakOptions>();
  const PeakProfile shape(o.n, o.nu);
  const std::unique_ptr<Cosmology> cosmology = run_cosmology(opts);
  const Background bg{pc.t_i, cosmology->background_density(pc.t_i), cosmology->hubble(pc.t_i),
                      cosmology->growth_rate(pc.z_i)};
  return PeakPerturbation(shape, o.delta_p, pc.filter_radius, bg);
}

// §4.2: "0.99 times the initial radius of the innermost shell", the outer radius of the
// innermost of [initial] n_shells equal-mass shells from the centre.
double peak_wall(const Options& opts, const PeakCollapse& pc) {
  const PeakOptions& o = opts.problem<PeakOptions>();
  const double total = o.mass * pc.filter_mass;
  const double n = static_cast<double>(std::max(opts.initial.n_shells, 1L));
  return o.wall * peak_perturbation(opts, pc).radius_enclosing(total / n);
}

class Peak final : public Problem {
 public:
  [[nodiscard]] std::string_view name() const override { return "peak"; }
  [[nodiscard]] bool has_redshift() const override { return true; }
  [[nodiscard]] bool has_dark_matter() const override { return true; }

  [[nodiscard]] std::optional<double> cosmic_mass_g(const Options& opts) const override {
    return opts.problem<PeakOptions>().filter_mass * cgs::M_sun;
  }

  [[nodiscard]] bool has_own_wall() const override { return true; }
  [[nodiscard]] double wall_radius(const Options& opts) const override {
    return peak_wall(opts, peak_parameters(opts));
  }

  [[nodiscard]] std::vector<KeySpec> keys() const override {
    using namespace keys;
    using PK = PeakOptions;
    const auto s = problem_section<PK>("peak");
    // clang-format off
    return {
      s.key(&PK::n, "n", above(-3), "-", "n, eq 37", "index of the power spectrum P(k) = A k^n exp(-k^2 R_f^2)"),
      s.key(&PK::nu, "nu", above(0), "-", "nu, eq 36", "peak height in units of the rms fluctuation"),
      // filter_mass: up to 1e20 M_sun, past any halo there is; at 1e300 the mass unit overflows.
      s.key(&PK::filter_mass, "filter_mass", between(excl(0), incl(1e20)), "M_sun", "M_f, eq 39", "mass inside 2 R_f"),
      s.key(&PK::z_c, "z_c", at_least(0), "-", "z_c", "redshift at which the 2 R_f shell would reach r = 0 without pressure"),
      s.key(&PK::delta_p, "delta_p", between(excl(0), excl(1)), "-", "delta_p, eq 41", "initial central contrast; fixes the initial redshift z_i"),
      s.key(&PK::mass, "mass", above(1), "M_f", "", "total (gas + dark) mass simulated, in shells of equal mass"),
      s.key(&PK::wall, "wall", between(excl(0), excl(1)), "-", "", "inner wall r_min as a fraction of the initial outer radius of the innermost shell (0.99 in §4.2)"),
      s.choice(&PK::velocity, "velocity", initial_velocity_names, {InitialVelocity::growing, InitialVelocity::hubble}, "-", "", "initial velocities: the linear growing mode v = H_i r (1 - f deltabar/3) (§4.1; f = dln D/dln a, 1 in Einstein-de Sitter) or the Hubble flow"),
      s.key(&PK::temperature, "temperature", at_least(0), "K", "", "initial gas temperature (through [gas] mu); 0: cold gas, u = 0"),
    };
    // clang-format on
  }

  // eq (41) needs z_i > z_c, i.e. filter_ratio delta_p < 1.69: the range of [peak] delta_p
  // (below 1) keeps every input there.
  void check(const Options& opts, const std::string& origin) const override {
    if (opts.boundary.r_min != 0.0)
      throw InputError(
          fmt::format("{}: [boundary] r_min = {}: the peak profile sets its inner wall from [peak] "
                      "wall; leave r_min at 0",
                      origin, keys::format_real(opts.boundary.r_min)));
  }

  void build(const Options& opts, State& state) const override {
    const PeakOptions& o = opts.problem<PeakOptions>();
    const PeakCollapse pc = peak_parameters(opts);
    const PeakPerturbation peak = peak_perturbation(opts, pc);
    const double r_outer = peak.radius_enclosing(o.mass * pc.filter_mass);
    build_shells(peak, layout_of(opts, peak_wall(opts, pc), r_outer, o.velocity, o.temperature),
                 state);
  }

  [[nodiscard]] std::optional<double> collapse_time(const Options& opts) const override {
    return peak_parameters(opts).t_c;
  }

  // The derived parameters in physical units: what eqs (39)-(41) made of the input.
  [[nodiscard]] nlohmann::ordered_json summary(const Options& opts) const override {
    const PeakCollapse pc = peak_parameters(opts);
    const Units units = run_units(opts);
    const std::unique_ptr<Cosmology> cosmology = run_cosmology(opts);
    const double yr = units.time_s() / cgs::yr, kpc = units.length_cm / cgs::kpc;
    nlohmann::ordered_json c;
    c["model"] = cosmology->name();
    c["h0_km_s_Mpc"] = opts.cosmology.h0;
    c["omega_m"] = opts.cosmology.omega_m;
    c["omega_lambda"] = opts.cosmology.omega_lambda;
    c["omega_b"] = opts.cosmology.omega_b;
    c["t0_yr"] = cosmology->age() * yr;
    c["z_i"] = pc.z_i;
    c["t_i_yr"] = pc.t_i * yr;
    c["z_c"] = pc.z_c;
    c["t_c_yr"] = pc.t_c * yr;
    c["delta_p"] = pc.delta_p;
    c["filter_ratio"] = pc.filter_ratio;
    c["filter_mass_msun"] = pc.filter_mass * units.mass_g / cgs::M_sun;
    c["filter_radius_kpc"] = pc.filter_radius * kpc;
    c["r_min_kpc"] = peak_wall(opts, pc) * kpc;
    nlohmann::ordered_json out;
    out["cosmology"] = std::move(c);
    return out;
  }
};

}  // namespace

PeakCollapse peak_parameters(const Options& opts) {
  const PeakOptions& o = opts.problem<PeakOptions>();
  const Units units = run_units(opts);
  const PeakProfile shape(o.n, o.nu);
  const double filter_mass = o.filter_mass * cgs::M_sun / units.mass_g;
  try {
    return peak_collapse(shape, *run_cosmology(opts), filter_mass, o.z_c, o.delta_p);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: [peak] z_c = {}, delta_p = {}: {}", opts.source_file, o.z_c,
                                 o.delta_p, e.what()));
  }
}

const Problem& peak_problem() {
  static const Peak problem;
  return problem;
}

}  // namespace onion::problems
