#pragma once
// A space-filling-curve numbering of points: genesis numbers the bodies of a large specimen in
// this order so that contact partners are near each other in memory (Genesis::placement_order).

#include <cstdint>
#include <vector>

namespace demcal {

// Indices 0..n-1 of the points (x[k], y[k]) (x, y >= 0 [m]) sorted along a Morton (Z-order)
// curve over square cells of side `cell` [m]; points of one cell keep their input order.
std::vector<std::uint32_t> morton_order(const std::vector<double>& x, const std::vector<double>& y, double cell);

}  // namespace demcal
