#pragma once
#include <cstddef>
#include <vector>

#include "onion/core/enum_names.hpp"
#include "onion/core/state.hpp"

// How the edges of the test problems' uniform spheres are laid out: equal masses (the paper's
// choice for its collapses), equal widths in r (the usual one for Noh and Sedov tests), or
// widths growing outwards by a constant ratio (fine at the centre, where those tests are hard).
namespace onion::problems {

enum class ZoneSpacing { equal_mass, equal_radius, geometric };
inline constexpr EnumNames<ZoneSpacing, 3> zone_spacing_names{
    {"equal-mass", "equal-radius", "geometric"}};

// The n + 1 edge radii from r_inner to r_outer of n zones of a uniform density, the last
// exactly r_outer; `ratio` (> 0) is the ratio of neighbouring widths for `geometric`.
[[nodiscard]] std::vector<double> uniform_sphere_edges(ZoneSpacing spacing, double r_inner,
                                                       double r_outer, std::size_t n, double ratio);

// Gas at rest of uniform density and specific energy u on those edges, from the centre.
void fill_uniform_sphere(GasState& gas, ZoneSpacing spacing, double r_outer, std::size_t n,
                         double ratio, double density, double u);

}  // namespace onion::problems
