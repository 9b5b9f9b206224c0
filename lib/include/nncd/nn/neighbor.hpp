#pragma once
// What nearest-neighbour queries return. Distances are true distances (never
// squared). Results are sorted by distance, ties broken by id, so every
// exact backend returns exactly what the linear oracle returns.

#include <cstdint>
#include <vector>

namespace nncd {

using Id = std::uint32_t;

struct Neighbor {
  Id id;
  double distance;
  friend bool operator==(const Neighbor&, const Neighbor&) = default;
};

/// The order of results: nearer first, then smaller id.
inline bool closer(const Neighbor& a, const Neighbor& b) {
  return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
}
/// closer() as a type, so that the sort and select calls given it inline it.
struct ClosestFirst {
  bool operator()(const Neighbor& a, const Neighbor& b) const { return closer(a, b); }
};

/// One pair of an all-pairs query, i < j.
struct NeighborPair {
  Id i, j;
  double distance;
  friend bool operator==(const NeighborPair&, const NeighborPair&) = default;
};

/// The order of all-pairs results: by i, then j.
inline bool pair_before(const NeighborPair& a, const NeighborPair& b) { return a.i < b.i || (a.i == b.i && a.j < b.j); }

/// Machine-independent work counters every backend reports.
struct NnStats {
  std::uint64_t dist_evals = 0;     // calls of the space's distance
  std::uint64_t nodes_visited = 0;  // tree nodes or grid cells touched
  std::uint64_t reported = 0;       // neighbours or pairs returned
};

}  // namespace nncd
