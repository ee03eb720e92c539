#pragma once
#include <string>

// The problem "table": gas read point by point from a file (table_profile.hpp).
namespace onion::problems {

// [table]
struct TableOptions {
  std::string file;          // path, relative to the input file
  std::string energy = "u";  // fourth column: "u" (code specific energy) or "T" (kelvin)
};

}  // namespace onion::problems
