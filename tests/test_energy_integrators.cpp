// The energy integrators on equations with known solutions: a test cooling model whose net
// rate is linear in u makes eq (*) of integrator.hpp, du/dt = w/dt + (Gamma - Lambda)/rho,
// a linear ODE; plus the Jacobian against finite differences of the real cooling table,
// positivity under extreme cooling, failures reported with the zone, the zero-rate identity
// with the gas scheme's eq (14), statistics, checkpoint state and the registry.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "onion/cooling/cooling_model.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/core/units.hpp"
#include "onion/energy/integrator.hpp"
#include "onion/energy/parcel.hpp"
#include "onion/energy/zone_equation.hpp"
#include "onion/energy/zone_system.hpp"
#include "onion/input/options.hpp"

using namespace onion;
using namespace onion::energy;
using onion::cooling::CodeUnitScales;
using onion::cooling::NetRate;

namespace {

const std::string stiff[] = {"cvode", "arkode-imex"};
const std::string all[] = {"explicit", "cvode", "arkode-imex"};

// A cooling model given by a function of (rho, u), in whatever units the test chooses.
class TestCooling final : public cooling::CoolingModel {
 public:
  explicit TestCooling(std::function<NetRate(double, double)> rate) : rate_(std::move(rate)) {}
  void set_redshift(double z) override { z_ = z; }
  [[nodiscard]] double redshift() const override { return z_; }
  [[nodiscard]] NetRate net_rate(double rho, double u) const override {
    cooling::check_density_and_energy(rho, u);
    return rate_(rho, u);
  }
  [[nodiscard]] double temperature(double, double u) const override { return u; }
  [[nodiscard]] cooling::ThermalSummary evaluate(double rho, double u) const override {
    cooling::ThermalSummary s;
    s.T = u;
    s.net = net_rate(rho, u);
    return s;
  }
  [[nodiscard]] std::string_view name() const override { return "test"; }

 private:
  std::function<NetRate(double, double)> rate_;
  double z_ = 0.0;
};

// Gamma - Lambda = -k rho^power u: du/dt = w/dt - k rho^(power-1) u.
TestCooling linear_cooling(double k, double power = 1.0) {
  return TestCooling([k, power](double rho, double u) {
    const double a = k * std::pow(rho, power);
    return NetRate{-a * u, -a};
  });
}

// Zones with their own arrays, and the EnergyStep over them.
struct Zones {
  std::vector<double> u, rho_old, rho_new, work, dm;
  std::vector<std::uint8_t> active;

  void add(double u0, double rho0, double rho1, double w, double mass = 1.0) {
    u.push_back(u0);
    rho_old.push_back(rho0);
    rho_new.push_back(rho1);
    work.push_back(w);
    dm.push_back(mass);
  }
  EnergyStep step(double dt, double z = 0.0) {
    return {0.0, dt, z, u, rho_old, rho_new, work, dm, active, {}, {}};
  }
};

IntegratorOptions options_for(const std::string& name, double rtol = 1e-6, double atol_rel = 1e-8) {
  IntegratorOptions o;
  o.name = name;
  o.rtol = rtol;
  o.atol_rel = atol_rel;
  return o;
}

// u(dt) for du/dt = -k u + w/dt from u0.
double linear_solution(double u0, double w, double k, double dt) {
  const double decay = std::exp(-k * dt);
  return u0 * decay + w / (k * dt) * -std::expm1(-k * dt);
}

// The error a tolerance-controlled integration may leave on a contractive equation (one whose
// perturbations decay, as here): at most the sum of its local errors, each held below the
// tolerance rtol |u| + atol by the error test, so steps times the largest tolerance met.
double tolerance_bound(const SolverStats& s, const IntegratorOptions& o, double u_max, double u0) {
  return static_cast<double>(std::max(s.steps, 1L)) * (o.rtol * u_max + o.atol_rel * u0);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("stiff integrators on du/dt = -k u + w/dt hold their tolerance at any k dt") {
  for (const std::string& name : stiff) {
    for (const double k_dt : {1e-3, 0.1, 1.0, 30.0, 1e4}) {
      for (const double w_frac : {0.0, 0.5, -0.5}) {
        // One zone per integrator, so that its step count bounds this zone's error; energies
        // far apart, to exercise the per-zone tolerance.
        for (const double u0 : {1e-12, 1.0, 1e12}) {
          INFO(name, ": k dt = ", k_dt, ", w = ", w_frac, " u0, u0 = ", u0);
          const double dt = 2.0, k = k_dt / dt, w = w_frac * u0;
          const double exact = linear_solution(u0, w, k, dt);
          if (!(exact > 0.0)) continue;  // expansion beyond the energy there is
          TestCooling model = linear_cooling(k);
          const IntegratorOptions o = options_for(name, 1e-8, 1e-10);
          auto integrator = make_energy_integrator(o, model, CodeUnitScales{});
          Zones z;
          z.add(u0, 1.0, 1.0, w);
          integrator->advance(z.step(dt));
          const double bound = tolerance_bound(integrator->stats(), o, std::max(u0, exact), u0);
          CHECK(std::abs(z.u[0] - exact) <= bound);
          CHECK(z.u[0] > 0.0);
        }
      }
    }
  }
}

TEST_CASE("zones with steps of their own: each as if advanced alone over its step") {
  // du/dt = -k u + w/dt, three zones with three step lengths in one call against each zone in
  // a call of its own. Every integrator solves zone by zone, so they give the same bits.
  const double k = 0.3;  // k dt <= 0.6: within what eq (14) can take in one step
  const std::vector<double> dts = {0.5, 2.0, 0.5}, u0s = {1.0, 2.0, 3.0}, ws = {0.1, -0.2, 0.0};
  for (const std::string& name : all) {
    INFO(name);
    TestCooling model = linear_cooling(k);
    const IntegratorOptions o = options_for(name, 1e-8, 1e-10);
    auto together = make_energy_integrator(o, model, CodeUnitScales{});
    Zones z;
    for (std::size_t i = 0; i < dts.size(); ++i) z.add(u0s[i], 1.0, 1.0, ws[i]);
    EnergyStep step = z.step(0.5);
    step.dt_zone = dts;
    const double radiated = together->advance(step);
    double radiated_alone = 0.0;
    for (std::size_t i = 0; i < dts.size(); ++i) {
      auto alone = make_energy_integrator(o, model, CodeUnitScales{});
      Zones one;
      one.add(u0s[i], 1.0, 1.0, ws[i]);
      radiated_alone += alone->advance(one.step(dts[i]));
      CHECK(z.u[i] == one.u[0]);
      if (name != "explicit")
        CHECK(std::abs(z.u[i] - linear_solution(u0s[i], ws[i], k, dts[i])) <= 1e-6 * z.u[i]);
    }
    CHECK(radiated == radiated_alone);
  }
  // A step length that is not positive is refused like dt.
  TestCooling model = linear_cooling(k);
  auto integrator = make_energy_integrator(options_for("cvode"), model, CodeUnitScales{});
  Zones z;
  z.add(1.0, 1.0, 1.0, 0.0);
  EnergyStep step = z.step(0.5);
  const std::vector<double> bad = {0.0};
  step.dt_zone = bad;
  CHECK_THROWS_AS(integrator->advance(step), NumericalError);
}

TEST_CASE("slow cooling takes the explicit 3(2) step, held to rtol of the cooling change") {
  // integrator.hpp, Slow cooling: on du/dt = -k u the pair's estimate is z^3 (1 + z)/48 u0
  // (z = -k dt) against the tolerance rtol k dt u0, so at rtol = 1e-6 the step is kept up to
  // k dt = 6.9e-3 and its error is then below the tolerance; above, the solver takes the zone;
  // at k dt >= 1/4 the step is not tried (at k dt = 1 the estimate vanishes while the result
  // is 3% off).
  for (const std::string& name : stiff) {
    for (const double k_dt : {1e-6, 1e-4, 5e-3, 1e-2, 1.0}) {
      for (const double w_frac : {0.0, 1e-3, -1e-3}) {
        INFO(name, ": k dt = ", k_dt, ", w = ", w_frac, " u0");
        const double dt = 2.0, k = k_dt / dt, u0 = 3.0, w = w_frac * u0;
        TestCooling model = linear_cooling(k);
        const IntegratorOptions o = options_for(name);
        auto integrator = make_energy_integrator(o, model, CodeUnitScales{});
        Zones z;
        z.add(u0, 1.0, 1.0, w);
        integrator->advance(z.step(dt));
        CHECK(integrator->stats().explicit_zones == (k_dt <= 5e-3 ? 1 : 0));
        // The zone's tolerance (integrator.hpp, Tolerances): rtol and atol times the cooling
        // change c = dt max |rate| over the step's ends, relative to u.
        const double change = k_dt * std::max(u0, u0 + w);
        const double exact = linear_solution(u0, w, k, dt);
        CHECK(std::abs(z.u[0] - exact) <= o.rtol * change + o.atol_rel * change);
      }
    }
  }
}

TEST_CASE("the density moves linearly in 1/rho through the step") {
  // Gamma - Lambda = -k rho^2 u: du/dt = -k rho(t) u, u(dt) = u0 exp(-k int rho dt), and
  // with 1/rho = (1 - s)/rho^n + s/rho^{n+1}, int_0^dt rho dt = dt ln(v1/v0)/(v1 - v0).
  // (rho linear in t would give dt (rho^n + rho^{n+1})/2: 2.5 here against 1.848.)
  const double k = 0.7, dt = 1.5, rho0 = 1.0, rho1 = 4.0, v0 = 1.0 / rho0, v1 = 1.0 / rho1;
  const double exact = std::exp(-k * dt * std::log(v1 / v0) / (v1 - v0));
  for (const std::string& name : stiff) {
    INFO(name);
    TestCooling model = linear_cooling(k, 2.0);
    const IntegratorOptions o = options_for(name, 1e-9, 1e-12);
    auto integrator = make_energy_integrator(o, model, CodeUnitScales{});
    Zones z;
    z.add(1.0, rho0, rho1, 0.0);
    integrator->advance(z.step(dt));
    CHECK(std::abs(z.u[0] - exact) <= tolerance_bound(integrator->stats(), o, 1.0, 1.0));
  }
  // The equation the solvers see: ZoneEquation at the two ends and in the middle.
  TestCooling model = linear_cooling(k, 2.0);
  ZoneEquation eq(model, CodeUnitScales{});
  eq.set_zone(rho0, rho1, 0.3, dt);
  CHECK(eq.specific_volume(0.0) == v0);
  CHECK(eq.specific_volume(dt) == v1);
  CHECK(eq.specific_volume(0.5 * dt) == doctest::Approx(0.5 * (v0 + v1)).epsilon(1e-15));
  CHECK(eq.work_rate() == doctest::Approx(0.3 / dt).epsilon(1e-15));
  CHECK(eq.cooling(0.0, 2.0).rate == doctest::Approx(-k * rho0 * 2.0).epsilon(1e-15));
}

TEST_CASE("explicit is eq (14) as printed, first order in dt") {
  const double k = 0.3, dt = 0.1;
  TestCooling model = linear_cooling(k);
  auto integrator = make_energy_integrator(options_for("explicit"), model, CodeUnitScales{});
  CHECK(integrator->needs_cooling_timestep());
  Zones z;
  z.add(2.0, 1.5, 1.8, 0.25);
  integrator->advance(z.step(dt));
  // eq (14): u^n + w + (Gamma - Lambda)(rho^n, u^n) / rho^{n+1} dt, evaluated in that order.
  CHECK(z.u[0] == (2.0 + 0.25) + (-k * 1.5 * 2.0) / 1.8 * dt);

  // N steps over a fixed time: the error of (1 - k h)^N against exp(-k T) halves with h.
  auto error_with = [&](int n) {
    Zones zn;
    zn.add(1.0, 1.0, 1.0, 0.0);
    for (int s = 0; s < n; ++s) integrator->advance(zn.step(4.0 / n));
    return std::abs(zn.u[0] - std::exp(-k * 4.0));
  };
  for (const int n : {100, 200, 400}) {
    INFO("N = ", n);
    CHECK(error_with(n) / error_with(2 * n) == doctest::Approx(2.0).epsilon(0.02));
  }
}

TEST_CASE("with no cooling every integrator returns u^n + w of the gas scheme, bit for bit") {
  // The gas scheme's eq (14) without cooling: u -= (p + q) (1/rho^{n+1} - 1/rho^n).
  TestCooling zero([](double, double) { return NetRate{0.0, 0.0}; });
  for (const std::string& name : all) {
    INFO(name);
    auto integrator = make_energy_integrator(options_for(name), zero, CodeUnitScales{});
    Zones z;
    std::vector<double> expected;
    for (int i = 0; i < 6; ++i) {
      const double u = 0.37 * (i + 1), p = 0.11 * u * (1 + i), q = i % 2 ? 0.013 * i : 0.0;
      const double rho0 = 1.0 + 0.1 * i, rho1 = rho0 * (i % 3 == 0 ? 1.07 : 0.93);
      const double vol_old = 1.0 / rho0, vol_new = 1.0 / rho1;
      expected.push_back(u - (p + q) * (vol_new - vol_old));
      z.add(u, rho0, rho1, -((p + q) * (vol_new - vol_old)));
    }
    const double radiated = integrator->advance(z.step(0.01));
    for (std::size_t i = 0; i < expected.size(); ++i) CHECK(z.u[i] == expected[i]);
    CHECK(radiated == 0.0);
  }
}

TEST_CASE("positivity under cooling a million times faster than the step") {
  const double dt = 1.0, k = 1e6;  // t_cool = dt / 1e6
  for (const std::string& name : stiff) {
    INFO(name);
    const IntegratorOptions o = options_for(name);
    // Pure decay: the exact answer underflows to 0; the solver must stay positive, within
    // its absolute tolerance of it.
    {
      TestCooling model = linear_cooling(k);
      auto integrator = make_energy_integrator(o, model, CodeUnitScales{});
      Zones z;
      z.add(1.0, 1.0, 1.0, 0.0);
      integrator->advance(z.step(dt));
      CHECK(z.u[0] > 0.0);
      CHECK(z.u[0] <= tolerance_bound(integrator->stats(), o, 1.0, 1.0));
    }
    // Compression heating against it: u -> w / (k dt), a millionth of u0.
    {
      TestCooling model = linear_cooling(k);
      auto integrator = make_energy_integrator(o, model, CodeUnitScales{});
      Zones z;
      z.add(1.0, 1.0, 1.0, 1.0);
      integrator->advance(z.step(dt));
      CHECK(z.u[0] > 0.0);
      CHECK(std::abs(z.u[0] - linear_solution(1.0, 1.0, k, dt)) <=
            tolerance_bound(integrator->stats(), o, 1.0, 1.0));
    }
    // Cooling that stops at a floor u_f (as primordial gas stops at 1e4 K): u -> u_f.
    {
      const double u_f = 1e-3;
      TestCooling model([k, u_f](double rho, double u) {
        return u > u_f ? NetRate{-k * rho * (u - u_f), -k * rho} : NetRate{0.0, 0.0};
      });
      auto integrator = make_energy_integrator(o, model, CodeUnitScales{});
      Zones z;
      z.add(1.0, 1.0, 1.0, 0.0);
      integrator->advance(z.step(dt));
      CHECK(z.u[0] > 0.0);
      CHECK(std::abs(z.u[0] - u_f) <= tolerance_bound(integrator->stats(), o, 1.0, 1.0));
    }
  }
  // The explicit update cannot stay positive without the cooling timestep: it says so.
  TestCooling model = linear_cooling(k);
  auto integrator = make_energy_integrator(options_for("explicit"), model, CodeUnitScales{});
  Zones z;
  z.add(1.0, 1.0, 1.0, 0.0);
  z.add(1.0, 1.0, 1.0, 0.0);
  try {
    integrator->advance(z.step(dt));
    FAIL("expected a NumericalError");
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    CHECK(contains(m, "zone 0"));
    CHECK(contains(m, "eq 21"));
  }
}

namespace {

// Four zones of u = 1 at densities 1, 1.5, 2.5 and 1, advanced by `name` over dt with `model`;
// returns the message of the NumericalError that must come.
std::string failure_message(const std::string& name, TestCooling& model, double dt) {
  auto integrator = make_energy_integrator(options_for(name), model, CodeUnitScales{});
  Zones z;
  for (const double rho : {1.0, 1.5, 2.5, 1.0}) z.add(1.0, rho, rho, 0.0);
  try {
    integrator->advance(z.step(dt));
  } catch (const NumericalError& e) {
    return e.what();
  }
  FAIL("expected a NumericalError");
  return "";
}

void check_names_state(const std::string& m, const std::string& name, const char* zone) {
  CHECK(contains(m, zone));
  CHECK(contains(m, "rho^n = "));
  CHECK(contains(m, "u^n = "));
  CHECK(contains(m, "nan"));
  if (name == "cvode") CHECK(contains(m, "CV_"));
  if (name == "arkode-imex") CHECK(contains(m, "ARK_"));
}

}  // namespace

TEST_CASE("heating from far below equilibrium, with a long step carried over: the first step") {
  // Gamma/rho = C u^-1/2 (photoheating of cold gas rises as it turns neutral): u(t) =
  // (u0^3/2 + 3/2 C t)^2/3 from u0 = 1e-12, a heating time u0 / (C u0^-1/2) = 1e-18 against a
  // step of 0.1 carried over from the last hydro step (restore), as both carry each zone's. Before
  // the first step was bounded by the heating time, Newton did not converge at any step tried: both
  // stopped after 9 cuts by 4, at h = 3.8e-7 (ARK_CONV_FAILURE, CV_CONV_FAILURE); see first_step in
  // src/energy/arkode_imex_integrator.cpp.
  const double C = 1.0, u0 = 1e-12, dt = 1.0;
  TestCooling model([C](double, double u) {
    const double f = C / std::sqrt(u);
    return NetRate{f, -0.5 * f / u};
  });
  for (const std::string& name : stiff) {
    INFO(name);
    const IntegratorOptions o = options_for(name);
    auto integrator = make_energy_integrator(o, model, CodeUnitScales{});
    integrator->restore(std::vector<double>{0.1}, SolverStats{});
    Zones z;
    z.add(u0, 1.0, 1.0, 0.0);
    integrator->advance(z.step(dt));
    const double exact = std::pow(std::pow(u0, 1.5) + 1.5 * C * dt, 2.0 / 3.0);
    CHECK(std::abs(z.u[0] - exact) <= tolerance_bound(integrator->stats(), o, exact, u0));
  }
}

TEST_CASE("cold gas under a UV background: photoheated from the seed, then a carried step") {
  // examples/collapse.toml with uvb = "powerlaw" at its steps 130 and 131 (z = 4.4), in its
  // code units (mass M_f = 1e12 M_sun, time t0): zone 0 at 3.3e4 K; zone 1 cold gas (u = 0 from
  // the initial conditions) that a shock warms by w. Left at u = 0 (the work alone), cold gas
  // stayed at 0 K under the background until its shock; it starts from kColdSeed (10 K) and is
  // photoheated to near its photoionization equilibrium within the step. The second step
  // starts from the step size carried over from the first, which arkode-imex failed
  // (ARK_CONV_FAILURE) before its first step was bounded by the heating time.
  const double m_f = 1e12 * cgs::M_sun, t0 = 13037229622.41 * cgs::yr;
  const Units units = Units::from_cgs(std::cbrt(cgs::G * m_f * t0 * t0), m_f);
  const CodeUnitScales scales = CodeUnitScales::from(units);
  CoolingOptions copts;
  copts.enabled = true;
  copts.uvb = UvbKind::power_law;
  std::vector<std::vector<double>> results;
  for (const std::string& name : all) {
    INFO(name);
    const auto model = cooling::make_cooling_model(copts, 5.0 / 3.0);
    auto integrator = make_energy_integrator(options_for(name), *model, scales);
    auto temperature = [&](const Zones& z, std::size_t i) {
      return model->temperature(z.rho_new[i] * scales.density, z.u[i] * scales.specific_energy);
    };
    Zones z;
    z.add(0.141303, 29.7617, 29.9010, 6.16652e-4);
    z.add(0.0, 48.9980, 49.1639, 3.43298e-7);
    const EnergyStep first = z.step(1.00641e-3, 4.40);
    if (name == "explicit") {  // eq (21) bounds the step that seeds the cold zone
      GasState gas;
      gas.resize(2);
      gas.rho = z.rho_old;
      gas.u = z.u;
      const hydro::Timestep dt = integrator->cooling_timestep(gas, 4.40, 0.1);
      CHECK(dt.index == 1);
      CHECK(dt.dt < 1e-8);
      continue;
    }
    const double radiated = integrator->advance(first);
    CHECK(temperature(z, 1) > 1e4);  // photoheated, from 0 K
    CHECK(temperature(z, 1) < 3e4);
    CHECK(radiated < 0.0);  // the seed and the heating are booked as negative radiation
    if (name == "arkode-imex") CHECK(integrator->state().at(1) > 0.0);  // carried over
    z.rho_old = z.rho_new;
    z.rho_new = {30.0540, 49.3863};
    z.work = {7.34286e-4, 3.11180e-6};
    integrator->advance(z.step(1.00408e-3, 4.35));
    CHECK(temperature(z, 1) > 1e4);
    CHECK(temperature(z, 1) < 3e4);
    CHECK(temperature(z, 0) > 3e4);
    results.push_back(z.u);
  }
  // The two solvers agree, each held to rtol = 1e-6 over some 100 steps.
  for (std::size_t i = 0; i < 2; ++i) CHECK(std::abs(results[0][i] / results[1][i] - 1.0) < 1e-4);
}

TEST_CASE("a solver failure names the zone and its state, and does not crash") {
  // NaN where the density is above 2, zone 2 alone, from the start of the step.
  TestCooling nan_dense([](double rho, double u) {
    return rho > 2.0 ? NetRate{std::nan(""), 0.0} : NetRate{-rho * u, -rho};
  });
  for (const std::string& name : all) {
    INFO(name);
    check_names_state(failure_message(name, nan_dense, 0.1), name, "zone 2:");
  }
  // NaN once a zone has cooled below half its energy (Gamma - Lambda = -rho^2 u, so that
  // du/dt = -rho u): over a step of 5 cooling times every zone gets there, and the solver meets
  // it on the way. Both, zone by zone, meet it in zone 0.
  TestCooling nan_cold([](double rho, double u) {
    return u < 0.5 ? NetRate{std::nan(""), -rho * rho} : NetRate{-rho * rho * u, -rho * rho};
  });
  check_names_state(failure_message("cvode", nan_cold, 5.0), "cvode", "zone 0:");
  check_names_state(failure_message("arkode-imex", nan_cold, 5.0), "arkode-imex", "zone 0:");
}

TEST_CASE("statistics are counted, and a restored integrator continues bit for bit") {
  for (const std::string& name : all) {
    INFO(name);
    TestCooling model = linear_cooling(3.0);
    const IntegratorOptions o = options_for(name);
    auto make_zones = [] {
      Zones z;
      for (int i = 0; i < 5; ++i) z.add(1.0 + i, 1.0, 1.0 + 0.01 * i, 0.01 * i);
      return z;
    };
    auto first = make_energy_integrator(o, model, CodeUnitScales{});
    Zones a = make_zones();
    first->advance(a.step(0.02));
    const std::vector<double> saved = first->state();
    const SolverStats after_one = first->stats();
    Zones b = a;
    first->advance(b.step(0.03));

    const SolverStats& s = first->stats();
    CHECK(s.advances == 2);
    CHECK(s.zone_steps == 10);
    CHECK(s.explicit_zones == 0);
    CHECK(s.steps > 0);
    CHECK(s.rate_evals > 0);
    if (name == "explicit") {
      CHECK(s.steps == 10);
      CHECK(saved.empty());
    } else {
      CHECK(s.rhs_evals > 0);
      CHECK(s.jac_evals > 0);
      CHECK(s.nonlinear_iters > 0);
      CHECK(!saved.empty());
    }
    // Another integrator, given the state and counts after the first step, repeats the second.
    auto second = make_energy_integrator(o, model, CodeUnitScales{});
    second->restore(saved, after_one);
    Zones c = a;
    second->advance(c.step(0.03));
    CHECK(c.u == b.u);
    for (std::size_t k = 0; k < SolverStats::count; ++k) {
      INFO(s.named()[k].first);
      CHECK(second->stats().named()[k].second == s.named()[k].second);
    }
    std::array<long, SolverStats::count> values{};
    for (std::size_t k = 0; k < SolverStats::count; ++k) values[k] = s.named()[k].second;
    CHECK(SolverStats::from_values(values).named() == s.named());
  }
}

TEST_CASE("inactive zones are left alone; the radiated energy closes the budget") {
  for (const std::string& name : all) {
    INFO(name);
    TestCooling model = linear_cooling(2.0);
    auto integrator = make_energy_integrator(options_for(name), model, CodeUnitScales{});
    Zones z;
    z.add(1.0, 1.0, 1.0, 0.1, 2.0);
    z.add(3.0, 1.0, 1.0, 0.0, 5.0);
    z.add(2.0, 1.0, 1.1, 0.05, 3.0);
    z.active = {1, 0, 1};
    const std::vector<double> before = z.u;
    const double radiated = integrator->advance(z.step(0.01, 2.5));
    CHECK(z.u[1] == 3.0);
    CHECK(integrator->stats().zone_steps == 2);
    CHECK(model.redshift() == 2.5);
    const double budget = 2.0 * (before[0] + 0.1 - z.u[0]) + 3.0 * (before[2] + 0.05 - z.u[2]);
    CHECK(radiated == doctest::Approx(budget).epsilon(1e-14));
    CHECK(radiated > 0.0);  // the gas cooled
  }
}

TEST_CASE("the explicit integrator's cooling timestep is eq (21)") {
  TestCooling model = linear_cooling(4.0);
  auto integrator = make_energy_integrator(options_for("explicit"), model, CodeUnitScales{});
  GasState gas;
  gas.resize(3);
  gas.rho = {1.0, 2.0, 3.0};
  gas.u = {1.0, 1.0, 1.0};
  // t_cool = u rho / |Gamma - Lambda| = 1/k for every zone: the first one binds.
  hydro::Timestep dt = integrator->cooling_timestep(gas, 0.0, 0.1);
  CHECK(dt.dt == doctest::Approx(0.1 / 4.0).epsilon(1e-15));
  CHECK(dt.limiter == hydro::Limiter::cooling);
  CHECK(dt.index == 0);
  // Zone 1 cooling twice as fast, but frozen: zone 2 binds.
  gas.u = {1.0, 1.0, 0.9};
  TestCooling uneven([](double rho, double u) {
    const double k = rho == 2.0 ? 8.0 : 4.0;
    return NetRate{-k * rho * u, -k * rho};
  });
  auto other = make_energy_integrator(options_for("explicit"), uneven, CodeUnitScales{});
  const std::vector<std::uint8_t> active = {1, 0, 1};
  dt = other->cooling_timestep(gas, 0.0, 0.1, active);
  CHECK(dt.dt == doctest::Approx(0.025).epsilon(1e-15));
  CHECK(dt.index == 0);
  CHECK(other->cooling_timestep(gas, 0.0, 0.1).index == 1);
  for (const std::string& name : stiff) {
    TestCooling m = linear_cooling(1.0);
    CHECK(
        !make_energy_integrator(options_for(name), m, CodeUnitScales{})->needs_cooling_timestep());
  }
}

TEST_CASE("code units: the rates are converted through CodeUnitScales") {
  // Gamma - Lambda = -k rho u in cgs, k in s^-1: du/dt = -k u per second, so a code step dt
  // decays u by exp(-k dt t_unit) whatever the units.
  const Units units = Units::from_cgs(3.086e21, 1.989e43);  // kpc, 1e10 M_sun
  const CodeUnitScales scales = CodeUnitScales::from(units);
  const double k = 2.0 / units.time_s();
  for (const std::string& name : stiff) {
    INFO(name);
    TestCooling model = linear_cooling(k);
    const IntegratorOptions o = options_for(name, 1e-9, 1e-12);
    auto integrator = make_energy_integrator(o, model, scales);
    Zones z;
    z.add(0.3, 1e-5, 1e-5, 0.0);
    integrator->advance(z.step(1.0));
    CHECK(std::abs(z.u[0] - 0.3 * std::exp(-2.0)) <=
          tolerance_bound(integrator->stats(), o, 0.3, 0.3));
  }
}

TEST_CASE("the Jacobian of the real cooling table against finite differences") {
  // d/du (Gamma - Lambda)/rho from the table's continuous d/du, against central differences
  // D(h) of its rate. The error of D(h/2) is estimated by |D(h) - D(h/2)| (Richardson: it is
  // 1/3 of that for a smooth rate, all of it where a table node lies within h, the table being
  // C1), so |J - D(h/2)| must stay below twice that, plus rounding of the differences.
  const Units units = Units::from_cgs(3.086e21, 1.989e43);
  const CodeUnitScales scales = CodeUnitScales::from(units);
  CoolingOptions copts;
  const auto model = cooling::make_cooling_model(copts, 5.0 / 3.0);
  ZoneEquation eq(*model, scales);
  for (const double n_H : {1e-3, 1.0, 1e3}) {
    const double rho = n_H * 1.6726e-24 / 0.76 / scales.density;  // code density
    eq.set_zone(rho, 1.3 * rho, 0.0, 1.0);
    for (const double T : {2e4, 6e4, 3e5, 1e6, 1e7}) {
      // u from T at mu = 0.6 is good enough to land between the ionization edges.
      const double u = 1.380649e-16 * T / (2.0 / 3.0 * 0.6 * 1.6726e-24) / scales.specific_energy;
      for (const double t : {0.0, 0.4, 1.0}) {
        INFO("n_H = ", n_H, ", T = ", T, ", t = ", t);
        const double J = eq.cooling(t, u).d_rate_du;
        auto difference = [&](double h) {
          return (eq.cooling(t, u + h).rate - eq.cooling(t, u - h).rate) / (2.0 * h);
        };
        const double h = 1e-3 * u, d1 = difference(h), d2 = difference(0.5 * h);
        const double rounding = 1e-13 * std::abs(eq.cooling(t, u).rate) * u / (0.5 * h) / u;
        CHECK(std::abs(J - d2) <= 2.0 * std::abs(d1 - d2) + rounding + 1e-12 * std::abs(J));
      }
    }
  }
}

TEST_CASE("the registry: names, unknown names and bad tolerances") {
  const auto names = energy_integrator_names();
  CHECK(names.size() == 3);
  TestCooling model = linear_cooling(1.0);
  for (const auto name : names) {
    IntegratorOptions o;
    o.name = std::string(name);
    CHECK(make_energy_integrator(o, model, CodeUnitScales{})->name() == name);
  }
  IntegratorOptions o;
  o.name = "rk4";
  try {
    (void)make_energy_integrator(o, model, CodeUnitScales{});
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(contains(e.what(), "explicit, cvode, arkode-imex"));
  }
  o = options_for("cvode", 0.0);
  CHECK_THROWS_AS((void)make_energy_integrator(o, model, CodeUnitScales{}), InputError);
  o = options_for("cvode", 1e-6, -1.0);
  CHECK_THROWS_AS((void)make_energy_integrator(o, model, CodeUnitScales{}), InputError);
}

TEST_CASE("onion parcel: rows from T0 down to T_end, the budget closed, bad requests refused") {
  for (const ParcelMode mode : {ParcelMode::isochoric, ParcelMode::isobaric}) {
    INFO(parcel_mode_names[mode]);
    ParcelRequest r;
    r.T0 = 1e6;
    r.mode = mode;
    r.integrator = options_for("cvode");
    r.dt = 0.1;
    std::ostringstream out;
    write_parcel(out, r);
    std::istringstream in(out.str());
    std::string line, stats;
    std::vector<std::vector<double>> rows;  // t, T, u, rho, t_cool, e_rad, work
    while (std::getline(in, line)) {
      if (line.rfind("# stats: ", 0) == 0) stats = line;
      if (line.empty() || line[0] == '#' || line[0] == 't') continue;
      std::istringstream fields(line);
      rows.emplace_back();
      for (std::string f; std::getline(fields, f, ',');) rows.back().push_back(std::stod(f));
      REQUIRE(rows.back().size() == 7);
    }
    REQUIRE(rows.size() > 2);
    CHECK(contains(stats, "advances=" + std::to_string(rows.size() - 1)));
    const auto& first = rows.front();
    const auto& last = rows.back();
    CHECK(last[1] <= r.T_end);
    CHECK(last[1] > 5e3);  // cooling stops at the 1e4 K edge
    CHECK(last[2] + last[5] - last[6] == doctest::Approx(first[2]).epsilon(1e-11));
    if (mode == ParcelMode::isochoric) CHECK(last[3] == first[3]);
    if (mode == ParcelMode::isobaric) CHECK(last[3] > 10.0 * first[3]);  // compressed as it cooled
  }
  ParcelRequest bad;
  bad.n_H = -1.0;
  std::ostringstream out;
  CHECK_THROWS_AS(write_parcel(out, bad), InputError);
  bad = ParcelRequest{};
  bad.T_end = 2e6;  // above T0
  CHECK_THROWS_AS(write_parcel(out, bad), InputError);
}
