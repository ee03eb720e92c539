#pragma once
// JSON as onion writes it: summary.json, `onion modes` and the benchmarks' figures.
#include <string>

#include <nlohmann/json.hpp>

namespace onion {

// Indented by two spaces. nlohmann::ordered_json keeps keys in the order they were set, and
// nlohmann writes a double in the shortest form that reads back to the same value, and NaN
// and infinities (which JSON cannot represent) as null. Bytes that are not UTF-8 (a file or
// run name in another encoding) become U+FFFD: nlohmann would otherwise throw, and a run
// would lose its summary.json at the very end.
inline std::string json_text(const nlohmann::ordered_json& json) {
  return json.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace onion
