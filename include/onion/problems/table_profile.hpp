#pragma once
#include <cstddef>
#include <filesystem>
#include <vector>

#include "onion/core/state.hpp"
#include "onion/core/units.hpp"
#include "onion/problems/zone_spacing.hpp"

namespace onion::problems {

// An initial profile given point by point: radius, density and velocity in code units, and
// e, which is either the specific internal energy u in code units or the temperature in K.
struct ProfileTable {
  std::vector<double> r, rho, v, e;
};

// Reads a table with the four columns r rho v e on each row, separated by whitespace or
// commas; '#' starts a comment, blank lines are skipped. Requires at least 2 rows, all values
// finite, r >= 0 and strictly increasing, rho > 0, e >= 0. Any violation throws InputError
// with one line naming file, line and value, e.g. "profile.txt:12: column 2 (rho) = -1: must
// be > 0". energy_is_temperature only names column 4 in messages ("T" rather than "u").
ProfileTable read_profile_table(const std::filesystem::path& file, bool energy_is_temperature);

// Fills gas.r, v, dm, rho and u with n_shells zones between table.r.front() and
// table.r.back(), laid out by `spacing` (equal masses, equal widths, or widths in the
// constant ratio `ratio`), the mass being that of the table's density taken as piecewise
// linear in r. Zone density is the zone mass over its volume; v is interpolated linearly at the
// edges, e at each zone's mass midpoint (the radius enclosing half of the zone's mass). If
// energy_is_temperature, u = k_B T / ((gamma - 1) mu m_p). The other arrays are left zero.
// Expects a table as read_profile_table returns it; throws std::invalid_argument if the
// columns differ in length, there are fewer than 2 rows, or n_shells is 0.
void shells_from_table(const ProfileTable& table, std::size_t n_shells, bool energy_is_temperature,
                       double mu, double gamma, const Units& units, GasState& gas,
                       ZoneSpacing spacing = ZoneSpacing::equal_mass, double ratio = 1.0);

}  // namespace onion::problems
