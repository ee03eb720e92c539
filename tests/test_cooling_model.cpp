// The direct model: u <-> T with mu from the equilibrium, the process rates, the net rate
// and its derivative, the registry of models, and bad input.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "onion/cooling/cooling_model.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"
#include "onion/core/units.hpp"
#include "onion/input/options.hpp"
#include "onion/setup/config.hpp"

using namespace onion;
using namespace onion::cooling;

namespace {

double rho_of(double n_H) {
  return n_H * cgs::m_p / 0.76;
}

PrimordialGas gas_with(UVBackground uvb, bool compton = false, bool he = false) {
  CoolingPhysics p;
  p.compton = compton;
  p.he_excitation = he;
  return PrimordialGas(p, std::move(uvb));
}

UVBackground power_law(double j21 = 1.0) {
  return UVBackground::power_law(j21, 1.0, 6.0, CrossSections::osterbrock);
}

}  // namespace

TEST_CASE("u -> T -> u round trip, through the 1e4 K ionization edge") {
  for (const bool uv : {false, true}) {
    const PrimordialGas gas = gas_with(uv ? power_law() : UVBackground{});
    for (const double n_H : {1e-6, 1e-2, 1e2}) {
      double u_prev = 0.0;
      for (double lt = 1.0; lt <= 9.0 + 1e-9; lt += 0.01) {
        const double T = std::pow(10.0, lt);
        const double u = gas.specific_energy(rho_of(n_H), T);
        INFO("uvb ", uv, ", n_H ", n_H, ", T ", T);
        CHECK(u > u_prev);  // u(T) increasing: T(u) is a function
        u_prev = u;
        CHECK(gas.temperature(rho_of(n_H), u) == doctest::Approx(T).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("u = k_B T / ((gamma - 1) mu m_p) with the equilibrium mu") {
  const PrimordialGas gas = gas_with(UVBackground{});
  const double rho = rho_of(1.0);
  // Neutral at 3000 K (x_e ~ 1e-20), ionized at 1e7 K (x_HI ~ 1e-7).
  CHECK(gas.specific_energy(rho, 3e3) ==
        doctest::Approx(1.5 * cgs::k_B * 3e3 / (gas.mu_neutral() * cgs::m_p)).epsilon(1e-14));
  CHECK(gas.specific_energy(rho, 1e7) ==
        doctest::Approx(1.5 * cgs::k_B * 1e7 / (gas.mu_ionized() * cgs::m_p)).epsilon(1e-6));
  const ThermalState s = gas.at_temperature(rho, 1.5e4);
  CHECK(s.mu == doctest::Approx(1.0 / (0.76 * (1.0 + 0.24 / (4.0 * 0.76) + s.x.e))).epsilon(1e-14));
  CHECK(s.mu < gas.mu_neutral());
  CHECK(s.mu > gas.mu_ionized());
}

TEST_CASE("process rates: the densities they multiply") {
  const PrimordialGas gas = gas_with(power_law(), true, true);
  const double n_H = 0.1, T = 3e4;
  const ThermalState s = gas.at_temperature(rho_of(n_H), T);
  const RateCoefficients k = rate_coefficients(T);
  const double ne = s.x.e * n_H;
  CHECK(s.rates.ex_HI == doctest::Approx(k.ex_HI * ne * s.x.HI * n_H).epsilon(1e-14));
  CHECK(s.rates.ex_HeII == doctest::Approx(k.ex_HeII * ne * s.x.HeII * n_H).epsilon(1e-14));
  CHECK(s.rates.ex_HeI == doctest::Approx(k.ex_HeI * ne * ne * s.x.HeII * n_H).epsilon(1e-14));
  CHECK(s.rates.ff ==
        doctest::Approx(k.ff * ne * n_H * (s.x.HII + s.x.HeII + 4.0 * s.x.HeIII)).epsilon(1e-14));
  CHECK(s.rates.compton ==
        doctest::Approx(compton_cooling_per_electron(T, 0.0) * ne).epsilon(1e-14));
  const PhotoRates& p = gas.photo_rates();
  CHECK(s.rates.heat_HI == doctest::Approx(p.heat_HI * s.x.HI * n_H).epsilon(1e-14));
  CHECK(s.rates.heating() ==
        doctest::Approx((p.heat_HI * s.x.HI + p.heat_HeI * s.x.HeI + p.heat_HeII * s.x.HeII) * n_H)
            .epsilon(1e-14));
  CHECK(s.net() == doctest::Approx(s.rates.heating() - s.rates.cooling()).epsilon(1e-14));
  // Without the background and the options: no heating, no Compton, no He excitation.
  const ThermalState plain = gas_with(UVBackground{}).at_temperature(rho_of(n_H), T);
  CHECK(plain.rates.heating() == 0.0);
  CHECK(plain.rates.compton == 0.0);
  CHECK(plain.rates.ex_HeI == 0.0);
  // Lambda / n_H^2 does not depend on density in collisional equilibrium.
  const ThermalState dense = gas_with(UVBackground{}).at_temperature(rho_of(1e3), T);
  CHECK(dense.rates.cooling() / 1e6 ==
        doctest::Approx(plain.rates.cooling() / (n_H * n_H)).epsilon(1e-13));
}

TEST_CASE("net rate, its derivative and the cooling time") {
  const PrimordialGas gas = gas_with(power_law());
  const double rho = rho_of(1e-2);
  for (const double T : {3e3, 1e4, 1.3e4, 2e4, 1e5, 1e6, 1e8}) {
    const double u = gas.specific_energy(rho, T);
    const NetRate n = gas.net_rate(rho, u);
    const ThermalState s = gas.at_energy(rho, u);
    INFO("T ", T);
    CHECK(n.rate == doctest::Approx(s.net()).epsilon(1e-14));
    // A second difference with a larger step agrees with the derivative to its truncation.
    const double h = 1e-3;
    const double fd =
        (gas.at_energy(rho, u * (1 + h)).net() - gas.at_energy(rho, u * (1 - h)).net()) /
        (2 * h * u);
    CHECK(n.d_rate_du == doctest::Approx(fd).epsilon(1e-4));
    CHECK(gas.cooling_time(rho, u) == doctest::Approx(rho * u / std::abs(s.net())).epsilon(1e-14));
  }
}

TEST_CASE("bad input gives a clear error, not NaN") {
  const PrimordialGas gas = gas_with(UVBackground{});
  const auto message = [&](double rho, double u) -> std::string {
    try {
      (void)gas.net_rate(rho, u);
    } catch (const NumericalError& e) {
      return e.what();
    }
    return "";
  };
  CHECK(message(-1e-24, 1e12).find("rho = -1e-24") != std::string::npos);
  CHECK(message(1e-24, std::nan("")).find("u = nan") != std::string::npos);
  CHECK(message(1e-24, 0.0).find("must be finite and > 0") != std::string::npos);
  CHECK_THROWS_AS((void)gas.temperature(0.0, 1e12), NumericalError);
  CHECK_THROWS_AS((void)gas.at_temperature(1e-24, -5.0), NumericalError);
  PrimordialGas moving = gas_with(UVBackground{});
  CHECK_THROWS(moving.set_redshift(-1.0));

  CoolingOptions o;
  o.uvb = UvbKind::table;
  o.uvb_file = "/nonexistent/TREECOOL";
  try {
    (void)make_cooling_model(o, 5.0 / 3.0);
    FAIL("no error for a missing UV table");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("[cooling] uvb_file") != std::string::npos);
    CHECK(m.find("/nonexistent/TREECOOL") != std::string::npos);
    CHECK(m.find('\n') == std::string::npos);
  }
  for (const bool spectrum : {true, false}) {  // a spectrum table, a J_21 history
    o = CoolingOptions{};
    o.uvb = spectrum ? UvbKind::spectrum : UvbKind::power_law;
    (spectrum ? o.uvb_file : o.j21_file) = "/nonexistent/uvb.txt";
    try {
      (void)make_cooling_model(o, 5.0 / 3.0);
      FAIL("no error for a missing UV background file");
    } catch (const InputError& e) {
      const std::string m = e.what();
      CHECK(m.find(spectrum ? "[cooling] uvb_file" : "[cooling] j21_file") != std::string::npos);
      CHECK(m.find("/nonexistent/uvb.txt") != std::string::npos);
      CHECK(m.find('\n') == std::string::npos);
    }
  }
}

TEST_CASE("each method builds its model; both agree") {
  CoolingOptions o;
  o.method = CoolingMethod::direct;
  const auto direct = make_cooling_model(o, 5.0 / 3.0);
  o.method = CoolingMethod::table;
  const auto table = make_cooling_model(o, 5.0 / 3.0);
  CHECK(direct->name() == "direct");
  CHECK(table->name() == "table");
  const double rho = rho_of(1.0), u = 1e13;
  CHECK(table->net_rate(rho, u).rate ==
        doctest::Approx(direct->net_rate(rho, u).rate).epsilon(1e-3));
  CHECK(table->temperature(rho, u) == doctest::Approx(direct->temperature(rho, u)).epsilon(1e-4));
}

TEST_CASE("code-unit scales") {
  const Units units = Units::from_cgs(3.0856775814913673e21, 1.98847e43);  // kpc, 1e10 M_sun
  const CodeUnitScales s = CodeUnitScales::from(units);
  CHECK(s.density == doctest::Approx(units.density_g_cm3()));
  CHECK(s.rate == doctest::Approx(units.pressure_cgs() / units.time_s()));
}

TEST_CASE("[cooling] keys: checked ranges and consistency, one-line errors") {
  const auto error = [](std::vector<std::string> sets) -> std::string {
    try {
      (void)default_options(sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  CHECK(error({"cooling.uvb=table"}).find("[cooling] uvb = \"table\" needs [cooling] uvb_file") !=
        std::string::npos);
  CHECK(error({"cooling.uvb=spectrum"})
            .find("[cooling] uvb = \"spectrum\" needs [cooling] uvb_file") != std::string::npos);
  CHECK(error({"cooling.uvb=tabel"}).find("must be one of none, powerlaw, table, spectrum") !=
        std::string::npos);
  CHECK(error({"cooling.hydrogen_fraction=0"}).find("must be in (0, 1]") != std::string::npos);
  CHECK(error({"cooling.alpha=-2"}).find("must be > -1") != std::string::npos);
  CHECK(
      error({"cooling.table_t_min=1e9"}).find("table_t_min = 1000000000.0 must be < table_t_max") !=
      std::string::npos);
  const Options o =
      default_options({"cooling.uvb=powerlaw", "cooling.j21=0.5", "cooling.method=direct"});
  CHECK(o.cooling.j21 == 0.5);
  const auto model = make_cooling_model(o.cooling, o.gas.gamma);
  CHECK(model->name() == "direct");
}

TEST_CASE("uvb_effect: the background's heating alone, or its ionization alone") {
  // heating: its heating with the cooling of collisional equilibrium; ionization: its
  // abundances and cooling without its heating.
  const UVBackground uvb = power_law();
  const PrimordialGas both = gas_with(uvb);
  CoolingPhysics heating_only, ionization_only;
  heating_only.uvb_effect = UvbEffect::heating;
  ionization_only.uvb_effect = UvbEffect::ionization;
  const PrimordialGas heated(heating_only, uvb), ionized(ionization_only, uvb);
  PrimordialGas with = both;
  with.set_redshift(3.0);
  const PhotoRates photo = with.photo_rates();
  const PrimordialGas dark = gas_with(UVBackground{});
  REQUIRE(photo.heat_HI > 0.0);
  for (const double n_H : {1e-4, 1e-2, 1.0}) {
    for (const double T : {5e3, 2e4, 1e5, 1e6}) {
      INFO("n_H ", n_H, ", T ", T);
      const ThermalState b = both.state(n_H, T, photo, std::nan(""));
      const ThermalState h = heated.state(n_H, T, photo, std::nan(""));
      const ThermalState i = ionized.state(n_H, T, photo, std::nan(""));
      const ThermalState d = dark.state(n_H, T, PhotoRates{}, std::nan(""));
      // heating alone: the background's abundances, mu and photoheating ...
      CHECK(h.x.HI == b.x.HI);
      CHECK(h.mu == b.mu);
      CHECK(h.rates.heating() == b.rates.heating());
      // ... with the cooling of no background
      CHECK(h.rates.cooling() == d.rates.cooling());
      CHECK(h.rates.cooling() != b.rates.cooling());
      // ionization alone: the background's abundances and cooling, no heating
      CHECK(i.x.HI == b.x.HI);
      CHECK(i.rates.cooling() == b.rates.cooling());
      CHECK(i.rates.heating() == 0.0);
      CHECK(b.rates.heating() > 0.0);
    }
  }
}
