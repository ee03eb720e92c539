#pragma once
#include <string>

#include "onion/core/enum_names.hpp"
#include "onion/problems/zone_spacing.hpp"

// The problem "table": gas read point by point from a file (table_profile.hpp).
namespace onion::problems {

// What the table's fourth column holds: the specific energy u (code units) or the temperature
// T (K).
enum class TableEnergy { specific_energy, temperature };
inline constexpr EnumNames<TableEnergy, 2> table_energy_names{{"u", "T"}};

// [table]
struct TableOptions {
  std::string file;  // path, relative to the input file
  TableEnergy energy = TableEnergy::specific_energy;
  ZoneSpacing spacing = ZoneSpacing::equal_mass;
  double ratio = 1.0;  // geometric: the ratio of neighbouring zones' widths
};

}  // namespace onion::problems
