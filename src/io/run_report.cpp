#include "onion/io/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "onion/core/build_info.hpp"
#include "onion/core/constants.hpp"
#include "onion/problems/problem.hpp"

namespace onion::io {

namespace {

// The outer radius in the history: the outermost gas edge, or in a run without gas the
// outermost dark shell.
double outer_radius(const State& state) {
  if (state.gas.edges() > 0) return state.gas.r.back();
  if (state.dark.size() > 0) return state.dark.r.back();  // sorted by radius
  return 0.0;
}

// v^{n-1/2} + a^n dt^{n-1/2} / 2: the velocity at t^n.
std::vector<double> velocity_at_t(std::span<const double> v, std::span<const double> accel,
                                  double dt_prev) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = v[i] + 0.5 * dt_prev * accel[i];
  return out;
}

template <class Ids>
std::vector<double> as_doubles(const Ids& ids) {
  return std::vector<double>(ids.begin(), ids.end());
}

nlohmann::ordered_json inputs_json(const Options& o, std::string_view input_file) {
  nlohmann::ordered_json inputs;
  inputs["profile"] = o.initial.profile;
  inputs["n_shells"] = o.initial.n_shells;
  inputs["n_dark_shells"] = o.dark.n_shells;
  inputs["omega_b"] = o.cosmology.omega_b;
  inputs["gamma"] = o.gas.gamma;
  inputs["t_end"] = o.run.t_end;
  inputs["input_file"] = std::string(input_file);
  return inputs;
}

nlohmann::ordered_json wall_parts_json(const RunSummary::Parts& p) {
  nlohmann::ordered_json parts;
  parts["timestep"] = p.timestep;
  parts["dynamics"] = p.dynamics;
  parts["energy"] = p.energy;
  parts["shells"] = p.shells;
  parts["output"] = p.output;
  return parts;
}

// Block timesteps: one entry per level, from the block's step (level 0) down.
nlohmann::ordered_json levels_json(const RunSummary& s) {
  auto levels = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < s.levels.size(); ++k) {
    const RunSummary::Level& l = s.levels[k];
    levels.push_back({{"level", static_cast<long>(k)},
                      {"steps", l.steps},
                      {"zone_updates", l.zone_updates},
                      {"edge_updates", l.edge_updates},
                      {"dark_updates", l.dark_updates},
                      {"zone_time", l.zone_time},
                      {"wall_seconds", l.wall_seconds}});
  }
  return levels;
}

nlohmann::ordered_json limiter_steps_json(const RunSummary& s) {
  auto limiters = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < hydro::limiter_names.size(); ++k)
    limiters[std::string(hydro::limiter_names[k])] = s.limiter_steps[k];
  return limiters;
}

// The mass of the zones no longer in the gas: frozen or accreted at the wall.
double removed_mass(std::span<const double> dm0, std::span<const std::size_t> zone_ids) {
  std::vector<bool> left(dm0.size(), true);
  for (const std::size_t id : zone_ids) left[id] = false;
  double removed = 0.0;
  for (std::size_t z = 0; z < dm0.size(); ++z)
    if (left[z]) removed += dm0[z];
  return removed;
}

nlohmann::ordered_json shell_masses_json(const SummaryInputs& in) {
  nlohmann::ordered_json masses;
  masses["shocked"] = in.events.shocked_mass(in.dm0);
  masses["cooled"] = in.events.cooled_mass(in.dm0);
  masses["cooled_within_dynamical_time"] = in.events.cooled_mass_within_dynamical_time(in.dm0);
  masses["frozen"] = in.events.frozen_mass(in.dm0);
  masses["accreted"] = removed_mass(in.dm0, in.zone_ids) - in.events.frozen_mass(in.dm0);
  masses["gas"] = std::accumulate(in.dm0.begin(), in.dm0.end(), 0.0);
  masses["unit_msun"] = in.units.mass_g / cgs::M_sun;
  return masses;
}

// The code units in cgs, so that any code value of the summary converts.
nlohmann::ordered_json code_units_json(const Units& units) {
  return {{"length_cm", units.length_cm},
          {"mass_g", units.mass_g},
          {"time_s", units.time_s()},
          {"velocity_cm_s", units.velocity_cm_s()},
          {"density_g_cm3", units.density_g_cm3()},
          {"energy_erg", units.energy_erg()}};
}

// The summary's dimensional values again in physical units, beside the code ones: times in s
// and Gyr, energies in erg, masses in g and M_sun.
nlohmann::ordered_json physical_json(const nlohmann::ordered_json& s, const Units& units) {
  const double t = s["t"].get<double>() * units.time_s();
  nlohmann::ordered_json out = {{"t_s", t}, {"t_gyr", t / (1e9 * cgs::yr)}};
  for (const char* energy : {"radiated_energy", "frozen_energy"})
    out[std::string(energy) + "_erg"] = s[energy].get<double>() * units.energy_erg();
  out["core_mass_g"] = s["core_mass"].get<double>() * units.mass_g;
  nlohmann::ordered_json masses;
  for (const auto& [name, value] : s["shell_masses"].items())
    if (name != "unit_msun") masses[name] = value.get<double>() * units.mass_g / cgs::M_sun;
  out["shell_masses_msun"] = masses;
  return out;
}

// One virial sphere, in code and physical units; null values where it was not reached or not
// found.
nlohmann::ordered_json virial_json(const RunSummary::Virial& v, const Units& units) {
  const auto number = [](double x) -> nlohmann::ordered_json {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
  };
  return {{"t", number(v.t)},
          {"z", number(v.z)},
          {"delta_vir", number(v.delta)},
          {"r_vir", number(v.r)},
          {"M_vir", number(v.m)},
          {"V_c", number(v.v_c)},
          {"r_vir_kpc", number(v.r * units.length_cm / cgs::kpc)},
          {"M_vir_msun", number(v.m * units.mass_g / cgs::M_sun)},
          {"V_c_km_s", number(v.v_c * units.velocity_cm_s() / cgs::km)}};
}

}  // namespace

std::vector<FieldGroup> snapshot_groups(const State& state, std::span<const double> temperatures,
                                        std::span<const std::size_t> zone_ids, bool has_dark,
                                        bool synchronous, const Units& units,
                                        ComputedArrays& computed) {
  const double dt_prev = synchronous ? 0.0 : state.dt_prev;
  const GasState& gas = state.gas;
  const UnitOf L = code_unit("length", units.length_cm, "cm");
  const UnitOf V = code_unit("velocity", units.velocity_cm_s(), "cm/s");
  const UnitOf M = code_unit("mass", units.mass_g, "g");
  const UnitOf D = code_unit("density", units.density_g_cm3(), "g/cm**3");
  const UnitOf E = code_unit("specific energy", units.specific_energy_cgs(), "erg/g");
  const UnitOf P = code_unit("pressure", units.pressure_cgs(), "erg/cm**3");
  const UnitOf number = cgs_unit("");
  std::vector<FieldGroup> groups;
  if (gas.edges() > 0) {
    const auto v = computed.keep(velocity_at_t(gas.v, gas.accel, dt_prev));
    groups.push_back({"gas",
                      {{"r", gas.r, L},
                       {"v", v, V},
                       {"m", gas.m, M},
                       {"dm", gas.dm, M},
                       {"rho", gas.rho, D},
                       {"u", gas.u, E},
                       {"p", gas.p, P},
                       {"q", gas.q, P},
                       {"T", temperatures, cgs_unit("K")},
                       {"id", computed.keep(as_doubles(zone_ids)), number}}});
  }
  if (has_dark) {
    // In order of radius, as the arrays are kept; `id` is each shell's index at t = 0.
    const DarkShells& dark = state.dark;
    groups.push_back({"dark",
                      {{"r", dark.r, L},
                       {"v", computed.keep(velocity_at_t(dark.v, dark.accel, dt_prev)), V},
                       {"m", dark.m, M},
                       {"m_int", dark.m_int, M},
                       {"id", computed.keep(as_doubles(dark.id)), number}}});
  }
  return groups;
}

std::vector<Field> shell_fields(std::span<const double> dm0, double core_mass,
                                const analysis::ShellEvents& events, const Units& units,
                                ComputedArrays& computed) {
  std::vector<double> m(dm0.size());
  double inside = core_mass;  // the mass inside the wall at t = 0 is in the core
  for (std::size_t z = 0; z < dm0.size(); ++z) m[z] = (inside += dm0[z]);
  const UnitOf M = code_unit("mass", units.mass_g, "g");
  const UnitOf T = code_unit("time", units.time_s(), "s");
  return {{"m", computed.keep(std::move(m)), M},
          {"dm", dm0, M},
          {"t_shock", events.t_shock(), T},
          {"t_cool", events.t_cool(), T},
          {"t_frozen", events.t_frozen(), T},
          {"rho_mean_shock", events.rho_mean_shock(),
           code_unit("density", units.density_g_cm3(), "g/cm**3")}};
}

std::vector<HistoryColumn> history_columns(const Units& units, bool has_redshift) {
  const UnitOf T = code_unit("time", units.time_s(), "s");
  const UnitOf E = code_unit("energy", units.energy_erg(), "erg");
  const UnitOf M = code_unit("mass", units.mass_g, "g");
  const UnitOf number = cgs_unit("");
  std::vector<HistoryColumn> columns = {{"t", T, {}}};
  if (has_redshift) columns.push_back({"z", number, {}});
  columns.push_back({"step", number, {}});
  columns.push_back({"dt", T, {}});
  columns.push_back({"limiter",
                     {"code, see attribute codes", "", 1.0},
                     {hydro::limiter_names.begin(), hydro::limiter_names.end()}});
  for (const char* name : {"E_kin", "E_th", "E_pot", "E_rad", "E_frozen", "E_tot"})
    columns.push_back({name, E, {}});
  // sum dm ln(p / rho^gamma) / (gamma - 1) in code units: in cgs it differs by a constant
  // times the gas mass, which drops out of its changes at fixed mass.
  UnitOf S = M;
  S.label += " times k_B/(mu m_H), up to a constant";
  columns.push_back({"S", S, {}});
  columns.push_back({"limiter_shell", number, {}});
  columns.push_back({"r_out", code_unit("length", units.length_cm, "cm"), {}});
  columns.push_back({"M_s", M, {}});
  columns.push_back({"M_c", M, {}});
  return columns;
}

void declare_history(RunOutput& out, const std::vector<HistoryColumn>& columns) {
  for (const HistoryColumn& c : columns) {
    if (c.codes.empty())
      out.declare_history({{c.name, c.unit}});
    else
      out.declare_history_code(c.name, c.codes);
  }
}

std::vector<double> history_row(const HistoryPoint& p) {
  const State& state = p.state;
  std::vector<double> row = {state.t};
  if (p.z) row.push_back(*p.z);
  const analysis::Energies& e = p.energies;
  row.insert(row.end(),
             {static_cast<double>(state.step), p.dt.dt, static_cast<double>(p.dt.limiter),
              e.kinetic, e.thermal, e.potential, p.radiated, p.frozen, p.total(), p.entropy,
              static_cast<double>(p.dt.index), outer_radius(state), p.shocked_mass, p.cooled_mass});
  return row;
}

nlohmann::ordered_json summary_json(const SummaryInputs& in) {
  const RunSummary& summary = in.summary;
  nlohmann::ordered_json s;
  s["name"] = in.options.run.name;
  s["onion_version"] = std::string(ONION_VERSION);
  s["status"] = summary.status;
  if (!summary.failure.empty()) s["failure"] = summary.failure;
  if (!summary.note.empty()) s["note"] = summary.note;
  s["inputs"] = inputs_json(in.options, in.input_file);
  const bool cooling = !in.integrator.empty();
  s["cooling"] = cooling;
  s["integrator"] = cooling ? std::string(in.integrator) : std::string("adiabatic");
  s["radiated_energy"] = in.radiated;
  s["freezing"] = in.freezing;
  s["frozen_energy"] = in.frozen_energy;
  // The zones removed at the wall were frozen (§2.4) or, with [boundary] accrete, absorbed.
  const auto& t_frozen = in.events.t_frozen();
  const auto frozen =
      std::count_if(t_frozen.begin(), t_frozen.end(), [](double t) { return !std::isnan(t); });
  const auto removed = static_cast<long>(in.dm0.size() - in.zone_ids.size());
  s["frozen_zones"] = static_cast<long>(frozen);
  s["accreted_zones"] = removed - static_cast<long>(frozen);
  s["sunk_zones"] = in.sunk_zones;
  if (cooling) {
    auto stats = nlohmann::ordered_json::object();
    for (const auto& [name, value] : in.solver_stats.named()) stats[std::string(name)] = value;
    s["solver_stats"] = stats;
  }
  s["steps"] = summary.steps;
  s["t"] = summary.t;
  s["wall_seconds"] = summary.wall_seconds;
  s["wall_seconds_parts"] = wall_parts_json(summary.wall_parts);
  s["energy_error"] = summary.energy_error;
  s["entropy_change_per_mass"] = summary.entropy_change;
  s["limiter_steps"] = limiter_steps_json(summary);
  s["zone_updates"] = summary.zone_updates;
  s["edge_updates"] = summary.edge_updates;
  s["dark_updates"] = summary.dark_updates;
  if (!summary.levels.empty()) s["levels"] = levels_json(summary);
  s["core_mass"] = in.state.core_mass;
  s["dark_shells"] = static_cast<long>(in.state.dark.size());
  s["shell_masses"] = shell_masses_json(in);
  if (in.z) s["z"] = *in.z;
  if (in.z) {
    s["virial"] = {
        {"definition",
         "r_vir: the largest radius within which the mean density of all the mass is Delta_vir "
         "(Bryan & Norman 1998) times the critical density 3 H^2 / (8 pi G); M_vir the mass "
         "within it, V_c = (G M_vir / r_vir)^(1/2)"},
        {"collapse", virial_json(summary.virial_collapse, in.units)},
        {"end", virial_json(summary.virial_end, in.units)}};
  }
  s["code_units"] = code_units_json(in.units);
  s["physical"] = physical_json(s, in.units);
  const nlohmann::ordered_json derived = problems::of(in.options).summary(in.options);
  for (const auto& [key, value] : derived.items()) s[key] = value;
  const BuildInfo& build = build_info();
  s["build"] = {{"git_commit", build.git_commit},
                {"build_type", build.build_type},
                {"compiler", build.compiler},
                {"sanitizers", build.sanitizers},
                {"libraries", library_versions()}};
  return s;
}

}  // namespace onion::io
