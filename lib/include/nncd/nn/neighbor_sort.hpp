#pragma once
// Puts query results in closer() order (distance, then id): what every
// backend's results end with (docs/DESIGN.md, "Contracts").
//
// Short results (the planners' k_n and R-NN at r_n: tens) take std::sort.
// Long ones (OMPL's RRTstar asks for every state of its tree, sorted, each
// iteration) take a radix sort on a 32-bit key of the distance, then
// std::sort within each run of equal keys. The key is the distance's upper
// 32 bits: for non-negative doubles, the bits order as the values do, and
// a truncation keeps that order (a < b gives key(a) <= key(b)), so the runs
// of equal keys are all that is left out of order: short, unless many
// distances are equal (duplicate states), which std::sort then orders by id.

#include <span>

#include "nncd/nn/neighbor.hpp"

namespace nncd {

/// Below this many results, std::sort (the radix passes cost more).
inline constexpr std::size_t kRadixSortMin = 256;

/// Sorts by closer(): by distance, then id, as std::sort would. Distances
/// are distances (>= 0; -0 sorts as 0); where one is NaN the order is
/// unspecified, as closer() is then no order.
void sort_closest_first(std::span<Neighbor> results);

}  // namespace nncd
