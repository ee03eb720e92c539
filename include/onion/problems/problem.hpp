#pragma once
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "onion/core/cosmology.hpp"
#include "onion/core/state.hpp"
#include "onion/core/units.hpp"
#include "onion/gravity/shells.hpp"
#include "onion/hydro/gas_scheme.hpp"
#include "onion/hydro/timestep.hpp"
#include "onion/input/key_spec.hpp"
#include "onion/input/options.hpp"

// A problem is what `[initial] profile` names: an initial State and what the run derives from
// its keys. Each lives in one file of src/problems/ with its own input section and is listed
// once in problems/registry.cpp; adding a problem is one new file and one line there. Every
// answer is a pure function of the options, so that a restart derives the same values again.
namespace onion::problems {

class Problem {
 public:
  virtual ~Problem() = default;

  // The `[initial] profile` value and the name of its own input section.
  [[nodiscard]] virtual std::string_view name() const = 0;
  // The keys of its section.
  [[nodiscard]] virtual std::vector<KeySpec> keys() const = 0;

  // Whether code time maps to a redshift (the clock of a UV background and of the CMB).
  [[nodiscard]] virtual bool has_redshift() const { return false; }
  // Whether it can carry dark shells, and runs without gas ([dark], [cosmology] omega_b).
  [[nodiscard]] virtual bool has_dark_matter() const { return false; }
  // The mass unit of [units] system = "cosmic", in grams, and the key that sets it; nothing
  // for a problem without a mass scale of its own.
  [[nodiscard]] virtual std::optional<double> cosmic_mass_g(const Options& /*opts*/) const {
    return std::nullopt;
  }
  // Whether it sets the gas's inner wall from its own keys rather than [boundary] r_min.
  [[nodiscard]] virtual bool has_own_wall() const { return false; }
  // The radius of the gas's inner wall, code length.
  [[nodiscard]] virtual double wall_radius(const Options& opts) const {
    return opts.boundary.r_min;
  }
  // What its keys need of the others; throws InputError naming `origin`.
  virtual void check(const Options& /*opts*/, const std::string& /*origin*/) const {}
  // What the run derived from its keys, as members to add to summary.json; empty: nothing.
  [[nodiscard]] virtual nlohmann::ordered_json summary(const Options& /*opts*/) const {
    return nlohmann::ordered_json::object();
  }
  // The code time at which the problem's perturbation collapses (the peak's z_c), where runs
  // report their virial sphere; nothing for a problem without one.
  [[nodiscard]] virtual std::optional<double> collapse_time(const Options& /*opts*/) const {
    return std::nullopt;
  }
  // Fills the primitive gas arrays (r, v, dm, rho, u), the dark shells, the core mass and the
  // clock; initial_state completes the rest.
  virtual void build(const Options& opts, State& state) const = 0;
};

// Every problem, in the order of their sections in the key registry.
[[nodiscard]] const std::vector<const Problem*>& registry();
[[nodiscard]] std::vector<std::string_view> names();
// The problem `[initial] profile` names; throws InputError for an unknown one.
[[nodiscard]] const Problem& of(const Options& opts);

// [units] system = "given": length_cm and mass_g. "cosmic": the problem's mass unit, time unit
// the age t0 of the [cosmology] background, length (G M t0^2)^(1/3).
[[nodiscard]] Units run_units(const Options& opts);
// The [cosmology] background in the run's units. Throws InputError for a model it cannot build.
[[nodiscard]] std::unique_ptr<Cosmology> run_cosmology(const Options& opts);
[[nodiscard]] bool has_redshift(const Options& opts);
// The gas's inner wall: the problem's wall_radius.
[[nodiscard]] double wall_radius(const Options& opts);

hydro::SchemeParams scheme_params(const Options& opts);
hydro::TimestepParams timestep_params(const Options& opts);
// The central sphere of the dark shells: [dark] r_c (negative: the gas's inner wall) and
// centre.
gravity::DarkCentre dark_centre(const Options& opts);

// Derived arrays that every problem needs before the first step: edge masses (eq 13),
// interior masses, pressures (eq 4), q = 0 and the accelerations of eq (9) at t^0.
void complete_state(State& state, const hydro::SchemeParams& params);

// The state at t = 0 for `opts`: the problem's, completed.
[[nodiscard]] State initial_state(const Options& opts);

// What the shock tests at the centre (noh, sedov) need: no gravity and no inner wall. Throws
// InputError naming `origin`; `at_centre` says what the test does there ("falls onto the
// centre").
void check_centred_test(const Options& opts, const std::string& origin, std::string_view profile,
                        std::string_view at_centre);

// Specific internal energy of gas at temperature T, through [gas] mu (no cooling yet sets it).
[[nodiscard]] double specific_energy(double temperature, const Options& opts);

}  // namespace onion::problems
