#include "onion/cooling/cooling_curve.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "onion/cooling/cooling_model.hpp"
#include "onion/cooling/cooling_table.hpp"
#include "onion/cooling/primordial_gas.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/error.hpp"

namespace onion::cooling {

namespace {

void check(bool ok, const std::string& what) {
  if (!ok) throw InputError(what);
}

std::string number(double x) {
  return fmt::format("{:.10g}", x);
}

// The header's note on the UV background: its file, or the parameters of the power law.
std::string uvb_details(const CoolingOptions& c) {
  const std::string_view set = cross_sections_names[c.cross_sections];
  switch (c.uvb) {
    case UvbKind::none:
      break;
    case UvbKind::table:
    case UvbKind::spectrum:
      return fmt::format(" ({})", c.uvb_file);
    case UvbKind::power_law:
      if (!c.j21_file.empty())
        return fmt::format(" (j21_file = {}, alpha = {}, {})", c.j21_file, number(c.alpha), set);
      return fmt::format(" (j21 = {}, alpha = {}, z_reion = {}, {})", number(c.j21),
                         number(c.alpha), number(c.z_reion), set);
  }
  return "";
}

}  // namespace

void write_cooling_curve(std::ostream& out, const CoolingCurveRequest& r) {
  check(r.n_H >= min_n_H && r.n_H <= max_n_H,
        fmt::format("--nH {}: must be in [{:g}, {:g}]", r.n_H, min_n_H, max_n_H));
  check(r.z > -1.0 && std::isfinite(r.z), fmt::format("--z {}: must be finite and > -1", r.z));
  // The cosmic microwave background alone keeps gas above 1 K (2.7 K today).
  check(r.t_min >= 1.0 && r.t_max > r.t_min && r.t_max <= max_temperature_K,
        fmt::format("--T-min {} --T-max {}: need 1 <= T-min < T-max <= {:g}", r.t_min, r.t_max,
                    max_temperature_K));
  check(r.points_per_dex >= 1.0 && r.points_per_dex <= 1e5,
        fmt::format("--points-per-dex {}: must be in [1, 100000]", r.points_per_dex));

  // The direct evaluation is the reference; the method's model is asked alongside it.
  CoolingOptions direct_options = r.cooling;
  direct_options.method = CoolingMethod::direct;
  const std::unique_ptr<CoolingModel> direct_model = make_cooling_model(direct_options, r.gamma);
  auto& gas = dynamic_cast<PrimordialGas&>(*direct_model);
  gas.set_redshift(r.z);
  std::unique_ptr<CoolingModel> model;
  if (r.cooling.method != CoolingMethod::direct) {
    model = make_cooling_model(r.cooling, r.gamma);
    model->set_redshift(r.z);
  }

  const double rho = r.n_H * cgs::m_p / r.cooling.hydrogen_fraction;
  out << fmt::format(
      "# onion cooling-curve: n_H = {} cm^-3 (rho = {} g cm^-3), z = {}, X = {}, uvb = {}{}, "
      "compton = {}, he_excitation = {}, method = {}\n",
      number(r.n_H), number(rho), number(r.z), number(r.cooling.hydrogen_fraction),
      uvb_kind_names[r.cooling.uvb], uvb_details(r.cooling), r.cooling.compton,
      r.cooling.he_excitation, cooling_method_names[r.cooling.method]);
  const PhotoRates& p = gas.photo_rates();
  out << fmt::format(
      "# photo rates at z: gamma_HI = {}, gamma_HeI = {}, gamma_HeII = {} s^-1; heat_HI = {}, "
      "heat_HeI = {}, heat_HeII = {} erg s^-1\n",
      number(p.gamma_HI), number(p.gamma_HeI), number(p.gamma_HeII), number(p.heat_HI),
      number(p.heat_HeI), number(p.heat_HeII));
  out << "# units: T K; u erg g^-1; x_* n_X/n_H; cooling, heating, net and the processes "
         "erg cm^3 s^-1 (rates per unit volume over n_H^2; net = heating - cooling); t_cool s; "
         "dnet_du (d net/du at fixed rho)/n_H^2, erg cm^3 s^-1 per erg g^-1\n";

  std::vector<std::string> columns = {"T",     "u",      "mu",      "x_e",     "x_HI",    "x_HII",
                                      "x_HeI", "x_HeII", "x_HeIII", "cooling", "heating", "net"};
  for (const auto name : process_names) columns.emplace_back(name);
  columns.emplace_back("t_cool");
  columns.emplace_back("dnet_du");
  if (model)
    for (const char* c : {"T", "mu", "x_e", "cooling", "heating", "net", "dnet_du"})
      columns.push_back(std::string(c) + "_table");
  std::string header;
  for (const auto& c : columns) header += (header.empty() ? "" : ",") + c;
  out << header << '\n';

  // Exactly 1/points_per_dex dex apart from t_min, up to the last point at or below t_max
  // (t_max itself where the decades are a whole number of steps, to rounding).
  const double steps = std::log10(r.t_max / r.t_min) * r.points_per_dex;
  const auto n = static_cast<std::size_t>(std::floor(steps + 1e-9)) + 1;
  const double n2 = r.n_H * r.n_H;
  for (std::size_t i = 0; i < n; ++i) {
    const double T = r.t_min * std::pow(10.0, static_cast<double>(i) / r.points_per_dex);
    const ThermalState s = gas.at_temperature(rho, T);
    const NetRate d = gas.net_rate(rho, s.u);
    std::vector<double> row = {s.T,
                               s.u,
                               s.mu,
                               s.x.e,
                               s.x.HI,
                               s.x.HII,
                               s.x.HeI,
                               s.x.HeII,
                               s.x.HeIII,
                               s.rates.cooling() / n2,
                               s.rates.heating() / n2,
                               s.net() / n2};
    for (const double v : process_values(s.rates)) row.push_back(v / n2);
    row.push_back(s.cooling_time());
    row.push_back(d.d_rate_du / n2);
    if (model) {
      const ThermalSummary t = model->evaluate(rho, s.u);
      for (const double v : {t.T, t.mu, t.x_e, t.cooling / n2, t.heating / n2, t.net.rate / n2,
                             t.net.d_rate_du / n2})
        row.push_back(v);
    }
    std::string line;
    for (const double v : row) {
      if (!line.empty()) line += ',';
      line += fmt::format("{:.10e}", v);
    }
    out << line << '\n';
  }
}

}  // namespace onion::cooling
