#pragma once
// A bucket of states as trees keep them: ids, and copies of the states laid
// out contiguously beside them (dim doubles each), so scans stream memory.

#include <algorithm>
#include <optional>
#include <vector>

#include "nncd/nn/neighbor.hpp"

namespace nncd {

/// Removes entry `slot` by moving the last entry into it. Returns the id
/// that now sits at `slot`, so the caller can update where it records it,
/// or nothing when `slot` was the last entry.
inline std::optional<Id> bucket_swap_remove(std::vector<Id>& ids, std::vector<double>& coords, int slot, int dim) {
  const int last = static_cast<int>(ids.size()) - 1;
  std::optional<Id> moved;
  if (slot != last) {
    ids[slot] = ids[last];
    std::copy_n(coords.begin() + static_cast<std::ptrdiff_t>(last) * dim, dim,
                coords.begin() + static_cast<std::ptrdiff_t>(slot) * dim);
    moved = ids[slot];
  }
  ids.pop_back();
  coords.resize(coords.size() - dim);
  return moved;
}

}  // namespace nncd
