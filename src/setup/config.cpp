#include "onion/setup/config.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <system_error>
#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <toml.hpp>

#include "../input/input_text.hpp"
#include "key_values.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/cosmology.hpp"
#include "onion/core/units.hpp"
#include "onion/energy/integrator.hpp"
#include "onion/problems/problem.hpp"

namespace onion {
namespace fs = std::filesystem;

namespace {

using keys::format_real;

// ---------------------------------------------------------------------------------------------
// The registry

// clang-format off
std::vector<KeySpec> make_registry() {
  using namespace keys;
  const auto run = options_section<&Options::run>("run");
  const auto units = options_section<&Options::units>("units");
  const auto gas = options_section<&Options::gas>("gas");
  const auto scheme = options_section<&Options::scheme>("scheme");
  const auto boundary = options_section<&Options::boundary>("boundary");
  const auto initial = options_section<&Options::initial>("initial");
  const auto dark = options_section<&Options::dark>("dark");
  const auto cosmology = options_section<&Options::cosmology>("cosmology");
  const auto output = options_section<&Options::output>("output");
  const auto cooling = options_section<&Options::cooling>("cooling");
  const auto energy = options_section<&Options::energy>("energy");
  using C = CoolingOptions;
  using R = RunOptions; using U = UnitOptions; using G = GasOptions; using S = SchemeOptions;
  using B = BoundaryOptions; using I = InitialOptions; using O = OutputOptions;
  using D = DarkOptions; using CO = CosmologyOptions; using E = EnergyOptions;
  std::vector<KeySpec> general = {
    run.key(&R::name, "name", anything(), "-", "", "name of the run, recorded in its outputs"),
    run.key(&R::t_end, "t_end", above(0), "code time", "", "time at which the run stops"),
    run.key(&R::max_steps, "max_steps", at_least(0), "steps", "", "largest number of steps; 0: no limit"),
    run.key(&R::gravity, "gravity", anything(), "-", "", "self-gravity on or off"),

    units.choice(&U::system, "system", unit_system_names, "-", "", "code units: length_cm and mass_g below, or (profile \"peak\" only) mass unit M_f and time unit t0, so that code time is t/t0"),
    units.key(&U::length_cm, "length_cm", above(0), "cm", "", "code length unit; the time unit follows from G = 1"),
    units.key(&U::mass_g, "mass_g", above(0), "g", "", "code mass unit"),

    gas.key(&G::gamma, "gamma", above(1), "-", "gamma", "adiabatic index of the gas"),
    gas.key(&G::mu, "mu", above(0), "-", "mu", "mean molecular weight relating T and u (T columns of tables, snapshots) until cooling sets it"),
    gas.key(&G::preheat_temperature, "preheat_temperature", at_least(0), "K", "", "gas that has not shocked yet is held at this temperature (through mu above), the pre-heating test of §5; 0: off"),

    scheme.key(&S::c_q, "c_q", at_least(0), "-", "c_q, eq 15", "artificial viscosity coefficient"),
    scheme.key(&S::c_dyn, "c_dyn", above(0), "-", "c_d, eq 19", "timestep factor of the dynamical time"),
    scheme.key(&S::c_courant, "c_courant", between(excl(0), incl(1)), "-", "c_C, eq 20", "Courant factor"),
    scheme.key(&S::c_cool, "c_cool", above(0), "-", "c_c, eq 21", "timestep factor of the cooling time"),
    scheme.key(&S::c_vel, "c_vel", above(0), "-", "c_v, eq 22", "timestep factor of the time for neighbouring edges to meet"),
    scheme.key(&S::c_acc, "c_acc", above(0), "-", "", "timestep factor of the time in which the edges' accelerations close a zone, (dr / -(a_k+1 - a_k))^(1/2): onion's addition to eqs 19-22, for zones at rest between very different pressures"),
    scheme.key(&S::dt_max, "dt_max", at_least(0), "code time", "", "upper bound on the timestep; 0: none"),
    scheme.choice(&S::energy_update, "energy_update", energy_update_names, "-", "eq 14", "paper: eq (14) as printed, first order in time; compatible: a midpoint step whose internal-energy change comes from the same forces and edge displacements as the kinetic energy's, so that without gravity and cooling the total energy is conserved to round-off; dark shells by drift-kick-drift. The examples and the paper's validations set paper"),

    scheme.choice(&S::timesteps, "timesteps", timesteps_names, "-", "§2.4", "global: one step for all shells, the smallest of eqs (18)-(22) (the paper's scheme); block: each gas edge, gas zone and dark shell on its own power-of-two fraction of a block's step, from its own criteria, neighbouring zones at most one level apart (needs energy_update = \"compatible\")"),
    scheme.key(&S::block_safety, "block_safety", between(excl(0), incl(1)), "-", "", "timesteps = \"block\": each edge and zone steps at most this fraction of its own limit from eqs (19)-(22); the paper's factors were set for one step for all, which the zones at the wall make far shorter than most zones' own limits (docs/block-timesteps.md)"),
    scheme.key(&S::block_levels, "block_levels", between(incl(0), incl(40)), "levels", "", "timesteps = \"block\": a block spans at most 2^block_levels of the shortest step at its start (and ends at the next snapshot); steps may fall to any finer level within it"),

    boundary.key(&B::r_min, "r_min", at_least(0), "code length", "", "radius of the rigid inner wall"),
    boundary.choice(&B::outer, "outer", outer_boundary_names, "-", "", "outer boundary: free surface (p = 0 outside) or external pressure p_ext"),
    boundary.key(&B::p_ext, "p_ext", at_least(0), "code pressure", "", "external pressure when outer = \"pressure\""),
    boundary.key(&B::accrete, "accrete", anything(), "-", "", "the wall absorbs cold gas (below 1.2e4 K) that has settled on it: its innermost zone joins the core mass when that cold and thinner than accrete_width r_min; for cooling runs without freezing"),
    boundary.key(&B::accrete_width, "accrete_width", between(excl(0), excl(1)), "-", "", "thickness below which a cold zone on the wall is absorbed, in units of r_min"),
    boundary.key(&B::cushion, "cushion", at_least(0), "zones", "", "gas below 1.2e4 K that rests (edges under 5% of free fall) as a sheet thinner than accrete_width r_min on at most this many innermost zones of lighter gas sinks through them to the wall (they move out by its volume), where it freezes or accretes; 0: off, as in the paper"),

    initial.key(&I::profile, "profile", one_of(problems::names()), "-", "", "initial profile: a relaxed polytrope, a table file, or a perturbation of an Einstein-de Sitter background (gas, dark matter or both): the top hat of eq 35, the Gaussian of eq 23 or the mean peak of eqs 36-41; or a shock test (noh, sedov)"),
    initial.key(&I::n_shells, "n_shells", between(incl(0), incl(1e8)), "-", "N_g", "number of gas shells; 0: no gas (a pure dark-matter top hat), else at least 2"),

    dark.key(&D::n_shells, "n_shells", between(incl(0), incl(1e8)), "-", "N_d", "number of collisionless dark-matter shells, of equal mass"),
    dark.key(&D::r_c, "r_c", anything(), "code length", "r_c, §2.4", "radius of the central sphere of the dark shells; negative: [boundary] r_min, as the paper adopts"),
    dark.choice(&D::centre, "centre", centre_rule_names, "-", "", "dark shells reaching r_c bounce off a hard sphere (§2.4), or are absorbed into a central point mass (§3.3)"),

    cosmology.key(&CO::model, "model", one_of({"eds", "lcdm", "open"}), "-", "", "background: Einstein-de Sitter (Omega_m = 1, the paper's), flat Lambda-CDM (Omega_Lambda = 1 - Omega_m), or open (Omega_m < 1, no Lambda); h0, omega_m and omega_lambda, where an input leaves them unset, take the model's values (lcdm: Planck 2018, H_0 = 67.66, Omega_m = 0.3111; open: H_0 = 70, Omega_m = 0.3; docs/physics.md)"),
    cosmology.key(&CO::h0, "h0", above(0), "km/s/Mpc", "H_0", "present Hubble rate (sets the age t0, and with it the redshifts of the peak profile)"),
    cosmology.key(&CO::omega_m, "omega_m", between(excl(0), incl(1)), "-", "Omega_m", "matter density today over the critical density (1 for eds)"),
    cosmology.key(&CO::omega_lambda, "omega_lambda", between(incl(0), excl(1)), "-", "Omega_Lambda", "cosmological constant today over the critical density (0 for eds and open, 1 - omega_m for lcdm)"),
    cosmology.key(&CO::omega_b, "omega_b", between(incl(0), incl(1)), "-", "Omega_b", "baryon density today over the critical density, at most omega_m: the gas is omega_b / omega_m of each initial mass profile, the dark shells the rest; unset: omega_m (gas alone; Planck 2018's is 0.04897)"),

    output.key(&O::dir, "dir", anything(), "-", "", "output directory"),
    output.key(&O::snapshot_every, "snapshot_every", at_least(0), "code time", "", "time between snapshots; 0: first and last only"),
    output.key(&O::history_every, "history_every", at_least(1), "steps", "", "steps between history rows"),
    output.key(&O::progress, "progress", anything(), "-", "", "progress line on stderr"),
    output.key(&O::checkpoint_every, "checkpoint_every", at_least(0), "wall s", "", "wall-clock seconds between checkpoints (DIR/checkpoint.h5); 0: none by time"),
    output.key(&O::checkpoint_every_steps, "checkpoint_every_steps", at_least(0), "steps", "", "steps between checkpoints; 0: none by steps"),

    cooling.key(&C::enabled, "enabled", anything(), "-", "", "radiative cooling and heating of the gas, integrated by [energy] integrator"),
    cooling.choice(&C::method, "method", cooling_method_names, "-", "", "cooling function: interpolated in tables built once per run, or the equilibrium solved at each call"),
    cooling.key(&C::hydrogen_fraction, "hydrogen_fraction", between(excl(0), incl(1)), "-", "X", "hydrogen mass fraction of the primordial gas; helium 1 - X"),
    cooling.key(&C::compton, "compton", anything(), "-", "", "Compton cooling off the CMB"),
    cooling.key(&C::t_cmb, "t_cmb", above(0), "K", "", "CMB temperature at z = 0, T_CMB = t_cmb (1 + z)"),
    cooling.key(&C::he_excitation, "he_excitation", anything(), "-", "", "collisional excitation of He (2^3S, Cen 1992), absent from KWH Table 2"),
    cooling.choice(&C::uvb, "uvb", uvb_kind_names, "-", "", "UV background: none, a power law J21 (nu/nu_L)^-alpha, a TREECOOL-layout table of the six photo rates, or a spectrum table J_nu(z) (see docs/input.md, UV background files)"),
    cooling.path(&C::uvb_file, "uvb_file", "when uvb = \"table\": TREECOOL-layout table of log10(1+z) and the six photo rates; when \"spectrum\": table of J_nu against nu/nu_L and z; relative to the input file"),
    cooling.key(&C::j21, "j21", at_least(0), "1e-21 erg s^-1 cm^-2 Hz^-1 sr^-1", "J_21", "power-law background: intensity at the H Lyman limit"),
    cooling.key(&C::alpha, "alpha", above(-1), "-", "alpha", "power-law background: spectral index, J ~ nu^-alpha"),
    cooling.key(&C::z_reion, "z_reion", at_least(0), "-", "", "power-law background: zero above this redshift"),
    cooling.path(&C::j21_file, "j21_file", "power-law background: table of z and J_21(z) replacing j21 and z_reion (zero above its last z); empty: j21 up to z_reion; relative to the input file"),
    cooling.choice(&C::uvb_effect, "uvb_effect", uvb_effect_names, "-", "", "what the UV background does: both its photoionization (the abundances, and with them the line cooling) and its photoheating; or heating alone (its photoheating, with the cooling of collisional equilibrium) or ionization alone (its abundances and cooling, no photoheating): which of the two suppresses cooling (Thoul & Weinberg 1996)"),
    cooling.choice(&C::cross_sections, "cross_sections", cooling::cross_sections_names, "-", "", "photoionization cross-sections: Osterbrock 1989 (as KWH) or Verner et al. 1996 fits"),
    cooling.key(&C::table_t_min, "table_t_min", above(0), "K", "", "cooling table: lowest temperature (of neutral gas)"),
    cooling.key(&C::table_t_max, "table_t_max", above(0), "K", "", "cooling table: highest temperature (of ionized gas)"),
    cooling.key(&C::table_points_per_dex, "table_points_per_dex", at_least(1), "-", "", "cooling table: nodes per decade of u"),
    cooling.key(&C::table_nh_min, "table_nh_min", above(0), "cm^-3", "", "cooling table with a UV background: lowest n_H"),
    cooling.key(&C::table_nh_max, "table_nh_max", above(0), "cm^-3", "", "cooling table with a UV background: highest n_H"),
    cooling.key(&C::table_nh_points_per_dex, "table_nh_points_per_dex", at_least(1), "-", "", "cooling table with a UV background: nodes per decade of n_H"),
    cooling.key(&C::table_max_dln_rate, "table_max_dln_rate", above(0), "-", "", "cooling table with a table background: largest change of ln(any rate) between its redshift slices"),

    energy.key(&E::integrator, "integrator", one_of(energy::energy_integrator_names()), "-", "", "with cooling on: eq 14 as printed with the cooling timestep eq 21, CVODE per zone, or ARKODE IMEX per zone"),
    energy.key(&E::rtol, "rtol", between(excl(0), excl(1)), "-", "", "relative tolerance of the stiff integrators"),
    energy.key(&E::atol, "atol", between(excl(0), excl(1)), "-", "", "absolute tolerance of each zone, as a fraction of its u at the start of the step"),
    energy.key(&E::max_internal_steps, "max_internal_steps", at_least(1), "steps", "", "internal steps a stiff integrator may take per zone and hydro step before the run fails"),
    energy.choice(&E::freezing, "freezing", freezing_names, "-", "", "freezing of shells whose cooling time falls below c_f t_dyn (§2.4); auto: on for explicit, off for the stiff integrators"),
    energy.key(&E::c_f, "c_f", between(excl(0), excl(1)), "-", "c_f, §2.4", "freezing threshold t_cool / t_dyn"),
    energy.key(&E::freeze_lapse, "freeze_lapse", anything(), "-", "", "a shell flagged to freeze that has not cooled, is above 1.2e4 K and has t_cool > t_dyn (heated by its shock after the flag) loses the flag until t_cool < c_f t_dyn again; false: the flag stays, as onion reads §2.4"),
  };
  // clang-format on
  // The problems' sections go after [initial], which names the problem.
  const auto after_initial = std::find_if(general.begin(), general.end(),
                                          [](const KeySpec& k) { return k.section == "dark"; });
  std::vector<KeySpec> all(general.begin(), after_initial);
  for (const problems::Problem* problem : problems::registry())
    for (KeySpec& key : problem->keys()) all.push_back(std::move(key));
  all.insert(all.end(), after_initial, general.end());
  return all;
}

// ---------------------------------------------------------------------------------------------
// Text

using input_text::fail;
using input_text::trim;

template <class Range>
std::string join(const Range& items, std::string_view separator = ", ") {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += separator;
    out += item;
  }
  return out;
}

std::string quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (std::iscntrl(static_cast<unsigned char>(c)))
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          out += c;
    }
  }
  return out + '"';
}

std::string format_bound(const KeySpec& key, double value) {
  return key.kind == KeyKind::integer ? fmt::format("{}", static_cast<long>(value))
                                      : fmt::format("{}", value);
}

std::string meaning_with_symbol(const KeySpec& key) {
  if (key.symbol.empty()) return std::string(key.meaning);
  return fmt::format("{} ({})", key.meaning, key.symbol);
}

std::string full_name(const KeySpec& key) {
  return fmt::format("[{}] {}", key.section, key.name);
}

// ---------------------------------------------------------------------------------------------
// Nearest names, for "did you mean"

char lower(char c) {
  return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
}

// Levenshtein distance, ignoring case.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (lower(a[i - 1]) == lower(b[j - 1]) ? 0u : 1u);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

// Far enough and the suggestion is noise: "xy" is not a typo of "mu".
bool close_enough(std::string_view typo, std::size_t distance) {
  return distance < typo.size() && distance <= std::max<std::size_t>(2, typo.size() / 2);
}

std::vector<std::string_view> section_names() {
  std::vector<std::string_view> names;
  for (const KeySpec& key : key_registry())
    if (names.empty() || names.back() != key.section) names.push_back(key.section);
  return names;
}

bool is_section(std::string_view name) {
  const auto names = section_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<std::string_view> key_names(std::string_view section) {
  std::vector<std::string_view> names;
  for (const KeySpec& key : key_registry())
    if (key.section == section) names.push_back(key.name);
  return names;
}

const KeySpec* nearest_key(std::string_view section, std::string_view name) {
  const KeySpec* best = nullptr;
  std::size_t best_score = std::numeric_limits<std::size_t>::max();
  for (const KeySpec& key : key_registry()) {
    // A key of the same section wins a tie: a typo is likelier than a misplaced key.
    const std::size_t score = 2 * edit_distance(name, key.name) + (key.section == section ? 0 : 1);
    if (score < best_score) {
      best = &key;
      best_score = score;
    }
  }
  return best && close_enough(name, best_score / 2) ? best : nullptr;
}

std::string section_hint(std::string_view section) {
  const std::string_view* best = nullptr;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  const auto names = section_names();
  for (const auto& candidate : names) {
    const std::size_t distance = edit_distance(section, candidate);
    if (distance < best_distance) {
      best = &candidate;
      best_distance = distance;
    }
  }
  if (best && close_enough(section, best_distance))
    return fmt::format("; did you mean [{}]?", *best);
  return fmt::format("; sections are {}", join(names));
}

std::string unknown_key(std::string_view section, std::string_view name) {
  std::string message = fmt::format("unknown key [{}] {}", section, name);
  if (const KeySpec* near = nearest_key(section, name))
    return message + (near->section == section
                          ? fmt::format("; did you mean {}?", near->name)
                          : fmt::format("; did you mean {}?", full_name(*near)));
  return message + fmt::format("; [{}] has {}", section, join(key_names(section)));
}

std::string key_outside_sections(std::string_view name) {
  std::string message = fmt::format("key {} is outside any section", name);
  if (const KeySpec* near = nearest_key("", name))
    return message + fmt::format("; did you mean {}?", full_name(*near));
  return message + fmt::format("; sections are {}", join(section_names()));
}

// ---------------------------------------------------------------------------------------------
// Values

bool is_text(KeyKind kind) {
  return kind == KeyKind::string || kind == KeyKind::choice || kind == KeyKind::path;
}

bool satisfies(const Allowed& allowed, double x) {
  const auto& lo = allowed.lower;
  const auto& hi = allowed.upper;
  return (!lo || x > lo->value || (lo->inclusive && x == lo->value)) &&
         (!hi || x < hi->value || (hi->inclusive && x == hi->value));
}

// What is wrong with a value of the right kind, or nothing.
std::optional<std::string> violation(const KeySpec& key, const KeyValue& value) {
  const std::string must = "must be " + describe_allowed(key);
  if (key.kind == KeyKind::choice) {
    const auto& choices = key.allowed.choices;
    if (std::find(choices.begin(), choices.end(), std::get<std::string>(value)) == choices.end())
      return must;
  }
  if (key.kind == KeyKind::real) {
    const double x = std::get<double>(value);
    if (!std::isfinite(x)) return "must be finite";
    // toml11 reads a literal beyond the range of a double (1e999) as the largest double.
    if (std::abs(x) == std::numeric_limits<double>::max()) return "out of range of a double";
    if (!satisfies(key.allowed, x)) return must;
  }
  if (key.kind == KeyKind::integer) {
    // ... and an integer beyond 64 bits as the largest (or smallest) one.
    const long n = std::get<long>(value);
    if (n == std::numeric_limits<long>::max() || n == std::numeric_limits<long>::min())
      return "out of range of a 64-bit integer";
    if (!satisfies(key.allowed, static_cast<double>(n))) return must;
  }
  return std::nullopt;
}

// Relative to `base`, absolute in the result so that to_toml reads back the same from anywhere.
std::string resolve_path(const fs::path& base, const std::string& path) {
  if (path.empty()) return path;
  return fs::absolute(base / path).lexically_normal().string();
}

// `label` names the value in a message: "input.toml:3: [gas] gamma = 0.5" or
// "--set gas.gamma=0.5".
void apply(Options& options, const KeySpec& key, KeyValue value, const std::string& label,
           const fs::path& base) {
  if (const auto problem = violation(key, value)) fail(label + ": " + *problem);
  if (key.kind == KeyKind::path) value = resolve_path(base, std::get<std::string>(value));
  key.set(options, value);
  options.given_keys.insert(fmt::format("{}.{}", key.section, key.name));
}

// ---------------------------------------------------------------------------------------------
// The input file

// No input file is nearly this large (the examples have a few kB); reading /dev/zero or a
// run's HDF5 output by mistake stops here rather than when memory runs out.
constexpr std::size_t max_input_bytes = 16 << 20;

std::string read_input_text(std::ifstream& in, const std::string& name) {
  std::string text;
  std::array<char, 65536> buffer{};
  while (in.read(buffer.data(), buffer.size()) || in.gcount() > 0) {
    text.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_input_bytes)
      fail(
          fmt::format("{}: larger than an input file may be ({} MB)", name, max_input_bytes >> 20));
  }
  if (in.bad())
    fail(fmt::format("cannot read input file '{}': {}", name,
                     std::generic_category().message(errno)));
  return text;
}

toml::value parse_file(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ignored;
  if (!fs::exists(file, ignored))
    fail(fmt::format("cannot open input file '{}': {}", name,
                     std::make_error_code(std::errc::no_such_file_or_directory).message()));
  if (fs::is_directory(file, ignored))
    fail(fmt::format("cannot open input file '{}': {}", name,
                     std::make_error_code(std::errc::is_a_directory).message()));
  std::ifstream in(file, std::ios::binary);
  if (!in)
    fail(fmt::format("cannot open input file '{}': {}", name,
                     std::generic_category().message(errno)));
  return input_text::parse_document(read_input_text(in, name), name);
}

// No section has nearly this many keys. toml11 finds a value's line by counting the file's
// lines up to it, so ordering n entries costs n scans of the file: a table this large is
// refused first.
constexpr std::size_t max_table_entries = 1000;

// So that the first error reported is the first in the file. `what` names the table.
std::vector<std::pair<std::string, const toml::value*>> in_file_order(const toml::table& table,
                                                                      const std::string& what) {
  if (table.size() > max_table_entries)
    fail(fmt::format("{} has {} entries, more than an input file may have ({})", what, table.size(),
                     max_table_entries));
  struct Placed {
    std::pair<std::size_t, std::size_t> at;  // line, column
    std::string name;
    const toml::value* value;
  };
  std::vector<Placed> placed;
  for (const auto& [name, value] : table) {
    const auto where = value.location();
    placed.push_back({{where.line(), where.column()}, name, &value});
  }
  std::sort(placed.begin(), placed.end(),
            [](const Placed& a, const Placed& b) { return a.at < b.at; });
  std::vector<std::pair<std::string, const toml::value*>> entries;
  for (Placed& p : placed) entries.emplace_back(std::move(p.name), p.value);
  return entries;
}

// The value as written in the file, so that the message quotes the user's own text.
std::string source_text(const toml::value& value) {
  const toml::source_location where = value.location();
  const std::string& line = where.line_str();
  const std::size_t begin = where.column() - 1;
  if (begin >= line.size()) return "...";
  std::string text = line.substr(begin, where.region());
  if (text.size() < where.region()) text += " ...";  // a value spanning lines
  return input_text::excerpt(text);
}

std::string line_of(const std::string& file, const toml::value& value) {
  return fmt::format("{}:{}", file, value.location().line());
}

void apply_section(Options& options, const std::string& section, const toml::value& body,
                   const std::string& file, const fs::path& base) {
  for (const auto& [name, value] : in_file_order(body.as_table(), file + ": [" + section + "]")) {
    const std::string at = line_of(file, *value);
    const KeySpec* key = find_key(section, name);
    if (!key) fail(at + ": " + unknown_key(section, name));
    const std::string label = fmt::format("{}: {} = {}", at, full_name(*key), source_text(*value));
    const auto converted = from_toml(*value, key->kind);
    if (!converted) fail(label + ": " + expected(*key));
    apply(options, *key, *converted, label, base);
  }
}

void apply_file(Options& options, const toml::value& root, const std::string& file,
                const fs::path& base) {
  for (const auto& [section, body] : in_file_order(root.as_table(), file)) {
    const std::string at = line_of(file, *body);
    if (!is_section(section))
      fail(at + ": " +
           (body->is_table() ? "unknown section [" + section + "]" + section_hint(section)
                             : key_outside_sections(section)));
    if (!body->is_table()) fail(fmt::format("{}: [{}] must be one table of keys", at, section));
    apply_section(options, section, *body, file, base);
  }
}

// ---------------------------------------------------------------------------------------------
// Overrides from the command line

// The value of an override as TOML; override_value has checked that it is UTF-8 and shallow.
std::optional<toml::value> parse_toml_value(const std::string& text) {
  if (text.find('\n') != std::string::npos) return std::nullopt;  // one value, not a document
  std::istringstream in("value = " + text);
  try {
    const toml::value document = toml::parse(in, "--set");
    return document.at("value");
  } catch (const toml::exception&) {
    return std::nullopt;
  }
}

// TOML syntax, except that a string key also takes a bare word: the shell has already eaten
// the quotes of --set run.name="x".
KeyValue override_value(const KeySpec& key, const std::string& text, const std::string& label) {
  if (input_text::first_invalid_utf8_line(text) > 0) fail(label + ": not valid UTF-8");
  input_text::check_nesting(text, label);
  if (is_text(key.kind) && !text.starts_with('"') && !text.starts_with('\'')) return text;
  if (const auto parsed = parse_toml_value(text))
    if (auto value = from_toml(*parsed, key.kind)) return *value;
  fail(label + ": " + expected(key));
}

void apply_override(Options& options, const std::string& text) {
  const std::string label = "--set " + input_text::excerpt(text);
  const auto equals = text.find('=');
  const auto dot = text.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot > equals)
    fail(label + ": malformed override; expected --set section.key=value");
  const std::string section = trim(std::string_view(text).substr(0, dot));
  const std::string name = trim(std::string_view(text).substr(dot + 1, equals - dot - 1));
  if (section.empty() || name.empty())
    fail(label + ": malformed override; expected --set section.key=value");
  if (!is_section(section))
    fail(label + ": unknown section [" + section + "]" + section_hint(section));
  const KeySpec* key = find_key(section, name);
  if (!key) fail(label + ": " + unknown_key(section, name));
  const std::string value = trim(std::string_view(text).substr(equals + 1));
  // A path typed on the command line is relative to where the command runs.
  apply(options, *key, override_value(*key, value, label), label, fs::current_path());
}

// ---------------------------------------------------------------------------------------------
// Consistency between keys

// "\"tophat\", \"gaussian\" or \"peak\"": the problems for which `has` holds.
template <class Predicate>
std::string quoted_names(Predicate has) {
  std::vector<std::string> names;
  for (const problems::Problem* p : problems::registry())
    if (has(*p)) names.push_back(fmt::format("\"{}\"", p->name()));
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

// The [cosmology] keys the input left unset take the model's values (the key table's defaults
// are Einstein-de Sitter's).
void apply_model_defaults(Options& options) {
  CosmologyOptions& c = options.cosmology;
  const CosmologyDefaults d = cosmology_defaults(c.model);
  const auto unset = [&](const char* key) {
    return !options.given_keys.contains(std::string("cosmology.") + key);
  };
  if (unset("h0")) c.h0 = d.h0_km_s_Mpc;
  if (unset("omega_m")) c.omega_m = d.omega_m;
  if (unset("omega_lambda")) c.omega_lambda = c.model == "lcdm" ? 1.0 - c.omega_m : d.omega_lambda;
  if (unset("omega_b")) c.omega_b = c.omega_m;  // gas alone, as the paper's pure-fluid runs
}

// The background model and its density parameters.
void check_cosmology(const Options& options, const std::string& origin) {
  const CosmologyOptions& c = options.cosmology;
  if (c.omega_b > c.omega_m)
    fail(fmt::format("{}: [cosmology] omega_b = {} must be <= omega_m = {}", origin,
                     format_real(c.omega_b), format_real(c.omega_m)));
  if (c.model != "eds" && !problems::has_redshift(options))
    fail(fmt::format(
        "{}: [cosmology] model = \"{}\" needs [initial] profile = \"peak\", whose clock is the "
        "background's; the other profiles start in Einstein-de Sitter",
        origin, c.model));
  try {
    (void)make_cosmology({c.model, c.h0, c.omega_m, c.omega_lambda},
                         Units::from_cgs(cgs::kpc, cgs::M_sun));
  } catch (const std::invalid_argument& e) {
    fail(fmt::format("{}: [cosmology] model = \"{}\": {}", origin, c.model, e.what()));
  }
}

// Gas and dark shells: which of them a run has must agree with the mass share of each.
void check_dark_consistency(const Options& options, const std::string& origin) {
  const long n_gas = options.initial.n_shells, n_dark = options.dark.n_shells;
  const double omega_b = options.cosmology.omega_b, omega_m = options.cosmology.omega_m;
  const std::string ob = format_real(omega_b), om = format_real(omega_m);
  if (n_gas == 1) fail(origin + ": [initial] n_shells = 1: must be 0 (no gas) or at least 2");
  if (n_dark > 0 && omega_b == omega_m)
    fail(fmt::format(
        "{}: [dark] n_shells = {} needs [cosmology] omega_b < omega_m = {}: with omega_b = "
        "omega_m the dark shells carry no mass",
        origin, n_dark, om));
  if (n_dark == 0 && omega_b < omega_m)
    fail(fmt::format(
        "{}: [cosmology] omega_b = {} needs [dark] n_shells > 0 to carry the dark share "
        "omega_m - omega_b (omega_m = {}), or omega_b = omega_m for gas alone",
        origin, ob, om));
  if (n_gas == 0 && omega_b > 0.0)
    fail(fmt::format("{}: [initial] n_shells = 0 (no gas) needs [cosmology] omega_b = 0, not {}",
                     origin, ob));
  if (n_gas > 0 && omega_b == 0.0)
    fail(fmt::format("{}: [cosmology] omega_b = 0 (no gas) needs [initial] n_shells = 0, not {}",
                     origin, n_gas));
  const problems::Problem& problem = problems::of(options);
  if (!problem.has_dark_matter() && (n_dark > 0 || n_gas == 0))
    fail(fmt::format(
        "{}: [initial] profile = \"{}\" is gas only; dark shells ([dark] n_shells > 0) and runs "
        "without gas need profile = {}",
        origin, problem.name(), quoted_names([](const auto& p) { return p.has_dark_matter(); })));
  if (problem.has_own_wall()) return;  // its wall, and with it r_c, is its own
  const double r_c = options.dark.r_c < 0.0 ? options.boundary.r_min : options.dark.r_c;
  if (n_dark > 0 && !(r_c > 0.0))
    fail(fmt::format(
        "{}: [dark] r_c = {}{}: dark shells need a central sphere r_c > 0 (§2.4); set "
        "[dark] r_c or [boundary] r_min",
        origin, format_real(r_c), options.dark.r_c < 0.0 ? " (from [boundary] r_min)" : ""));
}

// [units] system = "cosmic" takes its mass unit from the problem.
void check_units(const Options& options, const std::string& origin) {
  const problems::Problem& problem = problems::of(options);
  if (options.units.system == UnitSystem::cosmic && !problem.cosmic_mass_g(options))
    fail(fmt::format(
        "{}: [units] system = \"cosmic\" needs [initial] profile = {} (its mass "
        "unit is the problem's), not \"{}\"",
        origin, quoted_names([&](const auto& p) { return p.cosmic_mass_g(options).has_value(); }),
        problem.name()));
}

// What block timesteps stand on: the compatible update's work booking (sim/block_step.cpp).
void check_block_timesteps(const Options& options, const std::string& origin) {
  if (options.scheme.timesteps != Timesteps::block) return;
  if (options.scheme.energy_update != EnergyUpdate::compatible)
    fail(origin +
         ": [scheme] timesteps = \"block\" needs [scheme] energy_update = \"compatible\", not "
         "\"paper\": its edges and zones book the same work on their own steps");
}

void check_consistency(const Options& options, const std::string& origin) {
  const auto& boundary = options.boundary;
  if (boundary.outer == OuterBoundary::free && boundary.p_ext != 0.0)
    fail(
        fmt::format("{}: [boundary] p_ext = {} needs [boundary] outer = \"pressure\", not \"free\"",
                    origin, format_real(boundary.p_ext)));
  const auto& cooling = options.cooling;
  if (cooling.uvb == UvbKind::table && cooling.uvb_file.empty())
    fail(origin + ": [cooling] uvb = \"table\" needs [cooling] uvb_file, a TREECOOL-layout table");
  if (cooling.uvb == UvbKind::spectrum && cooling.uvb_file.empty())
    fail(origin + ": [cooling] uvb = \"spectrum\" needs [cooling] uvb_file, a spectrum table");
  if (cooling.table_t_min >= cooling.table_t_max)
    fail(fmt::format("{}: [cooling] table_t_min = {} must be < table_t_max = {}", origin,
                     format_real(cooling.table_t_min), format_real(cooling.table_t_max)));
  if (cooling.table_nh_min >= cooling.table_nh_max)
    fail(fmt::format("{}: [cooling] table_nh_min = {} must be < table_nh_max = {}", origin,
                     format_real(cooling.table_nh_min), format_real(cooling.table_nh_max)));
  check_cosmology(options, origin);
  check_dark_consistency(options, origin);
  check_units(options, origin);
  check_block_timesteps(options, origin);
  const problems::Problem& problem = problems::of(options);
  problem.check(options, origin);
  // A UV background and the CMB depend on the redshift, which only a problem with a
  // cosmological clock defines; without one the rates would silently be those of z = 0.
  if (cooling.enabled && (cooling.uvb != UvbKind::none || cooling.compton) &&
      !problem.has_redshift())
    fail(fmt::format(
        "{}: [cooling] {} needs a run with a redshift ([initial] profile = {}), not profile = "
        "\"{}\"",
        origin,
        cooling.uvb != UvbKind::none ? fmt::format("uvb = \"{}\"", uvb_kind_names[cooling.uvb])
                                     : std::string("compton = true"),
        quoted_names([](const auto& p) { return p.has_redshift(); }), problem.name()));
}

}  // namespace

// The value readers shared with the sweep file (key_values.hpp).

std::string expected(const KeySpec& key) {
  switch (key.kind) {
    case KeyKind::real:
      return "expected a real number";
    case KeyKind::integer:
      return "expected an integer";
    case KeyKind::boolean:
      return "expected true or false";
    case KeyKind::choice:
      return "expected a string, " + describe_allowed(key);
    case KeyKind::string:
    case KeyKind::path:
      break;
  }
  return "expected a string";
}

std::optional<KeyValue> from_toml(const toml::value& value, KeyKind kind) {
  switch (kind) {
    case KeyKind::real:
      if (value.is_floating()) return value.as_floating();
      if (value.is_integer()) return static_cast<double>(value.as_integer());
      break;
    case KeyKind::integer:
      if (value.is_integer()) return static_cast<long>(value.as_integer());
      break;
    case KeyKind::boolean:
      if (value.is_boolean()) return value.as_boolean();
      break;
    case KeyKind::string:
    case KeyKind::choice:
    case KeyKind::path:
      if (value.is_string()) return value.as_string().str;
      break;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Public interface

const std::vector<KeySpec>& key_registry() {
  static const std::vector<KeySpec> registry = make_registry();
  return registry;
}

const KeySpec* find_key(std::string_view section, std::string_view name) {
  for (const KeySpec& key : key_registry())
    if (key.section == section && key.name == name) return &key;
  return nullptr;
}

std::string format_key_value(const KeyValue& value) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) {
          return x ? "true" : "false";
        } else if constexpr (std::is_same_v<T, long>) {
          return fmt::format("{}", x);
        } else if constexpr (std::is_same_v<T, double>) {
          return format_real(x);
        } else {
          return quote(x);
        }
      },
      value);
}

std::string describe_allowed(const KeySpec& key) {
  const Allowed& a = key.allowed;
  if (!a.choices.empty()) return "one of " + join(a.choices);
  if (a.lower && a.upper)
    return fmt::format("in {}{}, {}{}", a.lower->inclusive ? '[' : '(',
                       format_bound(key, a.lower->value), format_bound(key, a.upper->value),
                       a.upper->inclusive ? ']' : ')');
  if (a.lower)
    return fmt::format("{} {}", a.lower->inclusive ? ">=" : ">", format_bound(key, a.lower->value));
  if (a.upper)
    return fmt::format("{} {}", a.upper->inclusive ? "<=" : "<", format_bound(key, a.upper->value));
  return key.kind == KeyKind::boolean ? "true or false" : "any";
}

Options load_options(const fs::path& file, const std::vector<std::string>& overrides) {
  const std::string name = file.string();
  const toml::value root = parse_file(file);
  Options options;
  options.source_file = name;
  apply_file(options, root, name, file.parent_path());
  for (const std::string& text : overrides) apply_override(options, text);
  apply_model_defaults(options);
  validate_options(options);
  return options;
}

Options default_options(const std::vector<std::string>& overrides) {
  Options options;
  for (const std::string& text : overrides) apply_override(options, text);
  apply_model_defaults(options);
  validate_options(options);
  return options;
}

void validate_options(const Options& options) {
  const std::string origin = options.source_file.empty() ? "options" : options.source_file;
  for (const KeySpec& key : key_registry()) {
    const KeyValue value = key.get(options);
    if (const auto problem = violation(key, value))
      fail(fmt::format("{}: {} = {}: {}", origin, full_name(key), format_key_value(value),
                       *problem));
  }
  check_consistency(options, origin);
}

std::string to_toml(const Options& options) {
  std::string out;
  std::string_view section;
  for (const KeySpec& key : key_registry()) {
    if (key.section != section) {
      section = key.section;
      out += fmt::format("{}[{}]\n", out.empty() ? "" : "\n", section);
    }
    const std::string assignment =
        fmt::format("{} = {}", key.name, format_key_value(key.get(options)));
    out += fmt::format("{:<30}  # [{}] {}\n", assignment, key.unit, meaning_with_symbol(key));
  }
  return out;
}

std::string key_table_markdown() {
  std::string out =
      "| section | key | meaning | unit | default | allowed |\n"
      "|---|---|---|---|---|---|\n";
  for (const KeySpec& key : key_registry()) {
    out += fmt::format("| {} | `{}` | {} | {} | `{}` | {} |\n", key.section, key.name,
                       meaning_with_symbol(key), key.unit, format_key_value(key.default_value()),
                       describe_allowed(key));
  }
  return out;
}

bool changes_physics(const KeySpec& key) {
  if (key.section == "output") return false;
  return !(key.section == "run" &&
           (key.name == "name" || key.name == "t_end" || key.name == "max_steps"));
}

std::vector<std::string> physics_differences(const Options& checkpoint, const Options& requested) {
  std::vector<std::string> out;
  for (const KeySpec& key : key_registry()) {
    if (!changes_physics(key)) continue;
    const std::string was = format_key_value(key.get(checkpoint));
    const std::string now = format_key_value(key.get(requested));
    if (was != now)
      out.push_back(fmt::format("[{}] {} = {} (checkpoint: {})", key.section, key.name, now, was));
  }
  return out;
}

}  // namespace onion
