#include "nncd/nn/neighbor_sort.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace nncd {

namespace {

// The upper 32 bits of a non-negative double: its order, to 20 bits of
// mantissa. Zero, -0 and NaN map to 0.
std::uint32_t key_of(double distance) {
  return distance > 0.0 ? static_cast<std::uint32_t>(std::bit_cast<std::uint64_t>(distance) >> 32) : 0u;
}

constexpr int kDigitBits = 8;
constexpr int kDigits = 32 / kDigitBits;
constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;

}  // namespace

void sort_closest_first(std::span<Neighbor> results) {
  const std::size_t n = results.size();
  // (The slot is packed in 32 bits, and the bucket counts are 32-bit.)
  if (n < kRadixSortMin || n > std::numeric_limits<std::uint32_t>::max()) {
    std::sort(results.begin(), results.end(), ClosestFirst{});
    return;
  }
  // (key << 32 | slot) in results, sorted on the key's digits, least
  // significant first; each pass is stable, so equal keys keep slot order.
  // Scratch per thread: one index per thread, as every query (index.hpp).
  thread_local std::vector<std::uint64_t> entries, spare;
  thread_local std::vector<Neighbor> sorted;
  entries.resize(n);
  spare.resize(n);
  std::array<std::array<std::uint32_t, kBuckets>, kDigits> counts{};
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t key = key_of(results[i].distance);
    entries[i] = std::uint64_t{key} << 32 | i;
    for (int d = 0; d < kDigits; ++d) ++counts[d][(key >> (d * kDigitBits)) & (kBuckets - 1)];
  }
  for (int d = 0; d < kDigits; ++d) {
    std::array<std::uint32_t, kBuckets>& count = counts[d];
    // A digit every key shares (the exponent's, mostly) moves nothing.
    if (std::any_of(count.begin(), count.end(), [n](std::uint32_t c) { return c == n; })) continue;
    std::uint32_t offset = 0;
    for (std::uint32_t& c : count) offset += std::exchange(c, offset);
    const int shift = 32 + d * kDigitBits;
    for (const std::uint64_t e : entries) spare[count[(e >> shift) & (kBuckets - 1)]++] = e;
    entries.swap(spare);
  }
  sorted.resize(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = results[entries[i] & 0xffffffffu];
  // Equal keys: distances equal to 20 bits of mantissa, in slot order.
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin + 1;
    while (end < n && entries[end] >> 32 == entries[begin] >> 32) ++end;
    if (end - begin > 1) std::sort(sorted.begin() + begin, sorted.begin() + end, ClosestFirst{});
    begin = end;
  }
  std::copy(sorted.begin(), sorted.end(), results.begin());
}

}  // namespace nncd
