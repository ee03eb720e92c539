// What the sweep reads back from each run (summary.json) and the table it writes of them.
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "../io/hdf5_file.hpp"
#include "onion/sweep/sweep.hpp"

namespace onion::sweep {
namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;

// The value at a JSON pointer ("/shell_masses/shocked"), or null where the document has none:
// a foreign file may hold a number where a summary has an object, which is no exception here.
const Json* value_at(const Json& json, const char* pointer) {
  const Json::json_pointer at(pointer);
  return json.contains(at) ? &json.at(at) : nullptr;
}

std::optional<double> number_at(const Json& json, const char* pointer) {
  const Json* value = value_at(json, pointer);
  if (value == nullptr || !value->is_number()) return std::nullopt;
  return value->get<double>();
}

// A CSV field: quoted when it holds a separator, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

// Doubles in the shortest text that reads back to the same double, as summary.json has them.
std::string csv_value(const KeyValue& value) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::string>)
          return csv_field(x);
        else if constexpr (std::is_same_v<T, bool>)
          return x ? "true" : "false";
        else
          return fmt::format("{}", x);
      },
      value);
}

}  // namespace

std::optional<RunRecord> read_run_record(const fs::path& summary_json) {
  std::ifstream in(summary_json, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  // A torn or foreign file is no record: the sweep runs that run again.
  const Json json = Json::parse(text.str(), nullptr, false);
  if (json.is_discarded()) return std::nullopt;
  const Json* status = value_at(json, "/status");
  if (status == nullptr || !status->is_string()) return std::nullopt;
  RunRecord r;
  r.status = status->get<std::string>();
  const auto steps = number_at(json, "/steps");
  const auto wall = number_at(json, "/wall_seconds");
  const auto energy = number_at(json, "/energy_error");
  const auto shocked = number_at(json, "/shell_masses/shocked");
  const auto cooled = number_at(json, "/shell_masses/cooled");
  const auto cooled_dyn = number_at(json, "/shell_masses/cooled_within_dynamical_time");
  const auto gas = number_at(json, "/shell_masses/gas");
  const auto unit = number_at(json, "/shell_masses/unit_msun");
  if (!steps || !wall || !shocked || !cooled || !cooled_dyn || !gas || !unit) return std::nullopt;
  r.steps = static_cast<long>(*steps);
  r.wall_seconds = *wall;
  // summary.json writes a non-finite energy error (a run that blew up) as null.
  r.energy_error = energy ? *energy : std::numeric_limits<double>::quiet_NaN();
  r.shocked = *shocked;
  r.cooled = *cooled;
  r.cooled_within_dynamical_time = *cooled_dyn;
  r.gas = *gas;
  r.unit_msun = *unit;
  r.z = number_at(json, "/z");
  r.v_c_collapse = number_at(json, "/virial/collapse/V_c_km_s");
  r.v_c_end = number_at(json, "/virial/end/V_c_km_s");
  return r;
}

std::optional<std::string> recorded_config(const fs::path& run_h5) {
  using io_detail::Handle;
  std::error_code ec;
  if (!fs::is_regular_file(run_h5, ec)) return std::nullopt;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // a missing dataset is an answer, not an error
  const hid_t id = H5Fopen(run_h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) return std::nullopt;
  const Handle file(id, H5Fclose);
  const Handle config(H5Dopen2(file.get(), "config", H5P_DEFAULT), H5Dclose);
  if (config.get() < 0) return std::nullopt;
  const Handle type(H5Dget_type(config.get()), H5Tclose);
  if (type.get() < 0 || H5Tis_variable_str(type.get()) <= 0) return std::nullopt;
  char* text = nullptr;
  if (H5Dread(config.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0 || !text)
    return std::nullopt;
  std::string value(text);
  H5free_memory(text);
  return value;
}

bool outputs_whole(const fs::path& dir) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  auto opens = [](const fs::path& file) {
    const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id >= 0) H5Fclose(id);
    return id >= 0;
  };
  if (!opens(dir / "run.h5")) return false;
  // The parts of a run that did not finish (and the history files of earlier versions).
  for (const char* part : {"snapshots", "history"}) {
    std::error_code ec;
    if (!fs::exists(dir / part, ec)) continue;
    for (const auto& entry : fs::directory_iterator(dir / part, ec))
      if (entry.path().extension() == ".h5" && !opens(entry.path())) return false;
    if (ec) return false;
  }
  return true;
}

std::string results_csv(const std::vector<Axis>& axes, const std::vector<Run>& runs,
                        const std::vector<ResultRow>& rows, bool with_z) {
  std::string out = "name";
  for (const Axis& axis : axes) out += fmt::format(",{}", csv_field(dotted_name(*axis.spec)));
  out +=
      ",status,origin,steps,wall_seconds,energy_error,M_s_msun,M_c_msun,M_c_dyn_msun,M_s,M_c,"
      "M_c_dyn,M_gas,unit_msun";
  out += with_z ? ",z,V_c_collapse_km_s,V_c_end_km_s\n" : "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    out += csv_field(runs[i].name);
    for (const KeyValue& value : runs[i].values) out += fmt::format(",{}", csv_value(value));
    const ResultRow& row = rows[i];
    out += fmt::format(",{},{}", row.status, row.origin);
    if (const auto& r = row.record) {
      out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{}", r->steps, r->wall_seconds,
                         r->energy_error, r->shocked * r->unit_msun, r->cooled * r->unit_msun,
                         r->cooled_within_dynamical_time * r->unit_msun, r->shocked, r->cooled,
                         r->cooled_within_dynamical_time, r->gas, r->unit_msun);
      if (with_z)
        for (const std::optional<double>& x : {r->z, r->v_c_collapse, r->v_c_end})
          out += x ? fmt::format(",{}", *x) : ",";
    } else {
      out += std::string(with_z ? 14 : 11, ',');
    }
    out += '\n';
  }
  return out;
}

}  // namespace onion::sweep
