#pragma once
// The parts of RandomGrid (nn/random_grid.hpp) that do not need the space's
// type, or need it only for canonicalize and distance_within: one grid's
// hash table of cells, the all-pairs join with its scratch, and the pair
// gaps that GridDesign::tuned_factor() weighs cell sides on
// (nn/random_grid_design.hpp).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "nncd/core/rng.hpp"
#include "nncd/nn/neighbor.hpp"
#include "nncd/nn/random_grid_design.hpp"
#include "nncd/nn/state_store.hpp"

namespace nncd::random_grid_detail {

inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;
inline constexpr double kMaxCell = 1e15;  // keeps floor() of wild coordinates in int64 range

/// One shifted grid. An entry is one (state, variant) pair, numbered
/// id * variants + v; its cell is found through an open-addressing table
/// from the cell's 64-bit key.
struct Grid {
  std::vector<double> shift;           // per coordinate, in cells (SO(2): plus pi * scale)
  std::vector<std::uint64_t> keys;     // open addressing table: key per slot
  std::vector<std::uint32_t> slots;    // cell id per slot, kNone if empty
  std::vector<std::uint32_t> head;     // per cell: the newest entry, a list through next
  std::vector<std::uint32_t> next;     // per entry
  std::vector<std::uint32_t> cell_of;  // per entry

  /// The cell of `key`, or kNone.
  std::uint32_t find(std::uint64_t key) const {
    const std::size_t mask = slots.size() - 1;
    for (std::size_t i = key & mask;; i = (i + 1) & mask) {
      if (slots[i] == kNone) return kNone;
      if (keys[i] == key) return slots[i];
    }
  }

  /// The cell of `key`, a new empty one if there is none.
  std::uint32_t find_or_add(std::uint64_t key) {
    std::size_t mask = slots.size() - 1;
    std::size_t i = key & mask;
    for (;; i = (i + 1) & mask) {
      if (slots[i] == kNone) break;
      if (keys[i] == key) return slots[i];
    }
    const auto cell = static_cast<std::uint32_t>(head.size());
    head.push_back(kNone);
    keys[i] = key;
    slots[i] = cell;
    if (2 * head.size() > slots.size()) {  // keep the load <= 1/2
      std::vector<std::uint64_t> new_keys(2 * slots.size(), 0);
      std::vector<std::uint32_t> new_slots(2 * slots.size(), kNone);
      mask = new_slots.size() - 1;
      for (std::size_t j = 0; j < slots.size(); ++j) {
        if (slots[j] == kNone) continue;
        std::size_t k = keys[j] & mask;
        while (new_slots[k] != kNone) k = (k + 1) & mask;
        new_keys[k] = keys[j];
        new_slots[k] = slots[j];
      }
      keys.swap(new_keys);
      slots.swap(new_slots);
    }
    return cell;
  }
};

/// The key of the cell of `grid` that holds x (state coordinates; scale and
/// period as GridDesign's).
inline std::uint64_t cell_key(const Grid& grid, const double* x, const double* scale, const int* period, int dim) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (int c = 0; c < dim; ++c) {
    double u = x[c] * scale[c] + grid.shift[c];
    if (!(u > -kMaxCell)) u = -kMaxCell;  // also NaN
    if (!(u < kMaxCell)) u = kMaxCell;
    auto cell = static_cast<std::int64_t>(u);  // floor, without a libm call on baseline x86-64
    cell -= u < static_cast<double>(cell);
    if (period[c] > 0) {
      cell %= period[c];
      if (cell < 0) cell += period[c];
    }
    h = (h ^ static_cast<std::uint64_t>(cell)) * 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
  }
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  return h;
}

/// Per coordinate |x_c - y_c| in distance units for GridDesign::kTuningPairs
/// random pairs of `ids` (SO(2): the shorter way round; SO(3): canonical
/// quaternions), what GridDesign::tuned_factor() takes.
template <class S>
std::vector<double> pair_gaps(const S& space, const StateStore& store, std::span<const Id> ids,
                              const std::vector<Atom>& atoms, std::uint64_t seed) {
  const int dim = space.state_size();
  const std::size_t n = ids.size();
  std::vector<double> gaps(static_cast<std::size_t>(GridDesign::kTuningPairs) * dim);
  std::vector<double> x(dim), y(dim);
  Rng rng(seed ^ 0x9E3779B97F4A7C15ull);
  for (int k = 0; k < GridDesign::kTuningPairs; ++k) {
    const Id i = ids[rng.below(n)];
    Id j = ids[rng.below(n - 1)];
    if (j == i) j = ids[n - 1];
    std::copy_n(store[i], dim, x.begin());
    std::copy_n(store[j], dim, y.begin());
    space.canonicalize(x.data());
    space.canonicalize(y.data());
    double* gap = gaps.data() + static_cast<std::size_t>(k) * dim;
    for (const Atom& a : atoms)
      for (int c = a.offset; c < a.offset + a.state_size(); ++c) {
        double g = std::abs(x[c] - y[c]);
        if (a.kind == AtomKind::kSO2) g = std::min(g, 2.0 * std::numbers::pi - g);
        gap[c] = a.weight * g;
      }
  }
  return gaps;
}

/// The all-pairs self-join of RandomGrid::all_pairs_within, in four steps:
/// order(), collect_cells(), scan(), sort_pairs(). It works on ranks: the
/// states in a spatial order (the leaf order of a median-split tree over
/// the grid coordinates), so that a state's candidates lie near it in every
/// array the scan touches. Its arrays are kept between calls to spare the
/// allocations.
class GridPairJoin {
 public:
  /// Ranks `ids`: rank_id_[k] is the id of rank k; coords_ holds the states
  /// (as stored) in rank order.
  template <class S>
  void order(const S& space, const StateStore& store, const std::vector<Id>& ids, const std::vector<double>& scale) {
    dim_ = space.state_size();
    const std::size_t n = ids.size();
    rank_id_ = ids;
    keys_.resize(n * dim_);
    for (std::size_t k = 0; k < n; ++k) {
      std::copy_n(store[ids[k]], dim_, keys_.begin() + k * dim_);
      space.canonicalize(keys_.data() + k * dim_);
      for (int c = 0; c < dim_; ++c) keys_[k * dim_ + c] *= scale[c];
    }
    order_by_split(0, n);
    coords_.resize(n * dim_);
    for (std::size_t k = 0; k < n; ++k) std::copy_n(store[rank_id_[k]], dim_, coords_.begin() + k * dim_);
  }

  /// Per grid g, the entries (rank * variants + v) sorted by (cell, entry)
  /// into order_[g], cells numbered as ranks first meet them (so a cell's
  /// place in order_[g] follows its states' ranks); per entry its position
  /// there and the end of its cell in span_[g * stride + entry].
  /// variant_count: entries per id.
  void collect_cells(const std::vector<Grid>& grids, const std::vector<std::uint8_t>& variant_count,
                     std::uint32_t variants) {
    variants_ = variants;
    grid_count_ = grids.size();
    const std::size_t n = rank_id_.size(), stride = n * variants_;
    order_.resize(grid_count_);
    span_.resize(stride * grid_count_);
    entry_cell_.resize(stride);
    std::size_t entries = 0;
    for (Id id : rank_id_) entries += variant_count[id];
    for (std::size_t g = 0; g < grid_count_; ++g) {
      const Grid& grid = grids[g];
      renumber_.assign(grid.head.size(), kNone);
      cursor_.assign(1, 0);
      for (std::size_t k = 0; k < n; ++k) {
        const Id id = rank_id_[k];
        for (std::uint32_t v = 0; v < variant_count[id]; ++v) {
          std::uint32_t& cell = renumber_[grid.cell_of[id * variants_ + v]];
          if (cell == kNone) {
            cell = static_cast<std::uint32_t>(cursor_.size() - 1);
            cursor_.push_back(0);
          }
          entry_cell_[k * variants_ + v] = cell;
          ++cursor_[cell + 1];
        }
      }
      for (std::size_t c = 1; c < cursor_.size(); ++c) cursor_[c] += cursor_[c - 1];
      std::vector<std::uint32_t>& order = order_[g];
      order.resize(entries);
      Span* span = span_.data() + g * stride;
      for (std::size_t k = 0; k < n; ++k)
        for (std::uint32_t v = 0; v < variant_count[rank_id_[k]]; ++v) {
          const auto entry = static_cast<std::uint32_t>(k * variants_ + v);
          const std::uint32_t at = cursor_[entry_cell_[entry]]++;
          order[at] = entry;
          span[entry].position = at;
        }
      // cursor_[c] is now the end of cell c.
      for (std::size_t k = 0; k < n; ++k)
        for (std::uint32_t v = 0; v < variant_count[rank_id_[k]]; ++v) {
          const std::size_t entry = k * variants_ + v;
          span[entry].end = cursor_[entry_cell_[entry]];
        }
    }
  }

  /// For each rank a: the members after a's entries in each of their cells
  /// have larger entries, so larger ranks. A stamp per rank keeps one
  /// distance per candidate; the scan appends every member and advances
  /// only past new ones (no branch to mispredict). Pairs go to pairs_ as
  /// ids, unordered. kOne: one entry per state (no SO(3) factors).
  /// single_l2: R^d with L2, whose squared distances screen candidates.
  template <int kOne, class S>
  void scan(const S& space, double r, bool single_l2, const std::vector<std::uint8_t>& variant_count, NnStats& stats) {
    const std::size_t n = rank_id_.size(), grids = grid_count_, stride = n * variants_;
    stamp_.assign(n, kNone);
    pairs_.clear();
    // One L2 atom: squared distances screen candidates (with a margin far
    // above rounding), and the space's distance decides the rest.
    const double screen = r * r * (1.0 + 1e-9);
    std::uint64_t evals = 0;
    for (std::uint32_t a = 0; a < n; ++a) {
      const Id id = rank_id_[a];
      const std::uint32_t count = kOne ? 1 : variant_count[id];
      std::size_t most = 0;
      for (std::uint32_t v = 0; v < count; ++v)
        for (std::size_t g = 0; g < grids; ++g) {
          const Span& span = span_[g * stride + a * variants_ + v];
          most += span.end - span.position - 1;
        }
      if (candidates_.size() < most + 1) candidates_.resize(2 * most + 1);
      std::uint32_t* candidate = candidates_.data();
      std::size_t found = 0;
      stamp_[a] = a;  // a's own other entries are no candidates
      for (std::uint32_t v = 0; v < count; ++v)
        for (std::size_t g = 0; g < grids; ++g) {
          const Span& span = span_[g * stride + a * variants_ + v];
          const std::uint32_t* order = order_[g].data();
          for (std::uint32_t t = span.position + 1; t < span.end; ++t) {
            const std::uint32_t b = kOne ? order[t] : order[t] / variants_;
            candidate[found] = b;
            found += stamp_[b] != a;
            stamp_[b] = a;
          }
        }
      stats.nodes_visited += count * grids;
      evals += found;
      const double* x = coords_.data() + static_cast<std::size_t>(a) * dim_;
      for (std::size_t k = 0; k < found; ++k) {
        const double* y = coords_.data() + static_cast<std::size_t>(candidate[k]) * dim_;
        if (single_l2 && squared_distance(x, y) > screen) continue;
        const double d = space.distance_within(x, y, r);
        if (d <= r) {
          const Id other = rank_id_[candidate[k]];
          pairs_.push_back({std::min(id, other), std::max(id, other), d});
        }
      }
    }
    stats.dist_evals += evals;
  }

  /// The pairs of scan() into out, sorted by (i, j): stable counting sorts
  /// by j, then by i. Every id is below id_limit.
  void sort_pairs(std::size_t id_limit, std::vector<NeighborPair>& out) {
    out.resize(pairs_.size());
    auto pass = [&](const std::vector<NeighborPair>& from, std::vector<NeighborPair>& to, auto key) {
      cursor_.assign(id_limit + 1, 0);
      for (const NeighborPair& p : from) ++cursor_[key(p) + 1];
      for (std::size_t i = 1; i < cursor_.size(); ++i) cursor_[i] += cursor_[i - 1];
      for (const NeighborPair& p : from) to[cursor_[key(p)]++] = p;
    };
    pass(pairs_, out, [](const NeighborPair& p) { return p.j; });
    pass(out, pairs_, [](const NeighborPair& p) { return p.i; });
    out.swap(pairs_);
  }

 private:
  struct Span {
    std::uint32_t position, end;
  };

  // Reorders rank_id_ and keys_ over [begin, end): halves at the median of
  // the coordinate of widest spread, down to a few states.
  void order_by_split(std::size_t begin, std::size_t end) {
    while (end - begin > 16) {
      int axis = 0;
      double widest = -1.0;
      for (int c = 0; c < dim_; ++c) {
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t k = begin; k < end; k += 1 + (end - begin) / 64) {  // a sample suffices
          lo = std::min(lo, keys_[k * dim_ + c]);
          hi = std::max(hi, keys_[k * dim_ + c]);
        }
        if (hi - lo > widest) widest = hi - lo, axis = c;
      }
      permutation_.resize(end - begin);
      for (std::size_t k = begin; k < end; ++k) permutation_[k - begin] = static_cast<std::uint32_t>(k);
      const std::size_t mid = (end - begin) / 2;
      std::nth_element(
          permutation_.begin(), permutation_.begin() + mid, permutation_.end(),
          [&](std::uint32_t a, std::uint32_t b) { return keys_[a * dim_ + axis] < keys_[b * dim_ + axis]; });
      scratch_ids_.resize(end - begin);
      scratch_keys_.resize((end - begin) * dim_);
      for (std::size_t k = 0; k < end - begin; ++k) {
        scratch_ids_[k] = rank_id_[permutation_[k]];
        std::copy_n(keys_.begin() + permutation_[k] * dim_, dim_, scratch_keys_.begin() + k * dim_);
      }
      std::copy(scratch_ids_.begin(), scratch_ids_.end(), rank_id_.begin() + begin);
      std::copy(scratch_keys_.begin(), scratch_keys_.end(), keys_.begin() + begin * dim_);
      order_by_split(begin, begin + mid);
      begin += mid;
    }
  }

  // Four partial sums: short dependency chains, and the compiler may pair them.
  double squared_distance(const double* x, const double* y) const {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int c = 0;
    for (; c + 4 <= dim_; c += 4) {
      const double d0 = x[c] - y[c], d1 = x[c + 1] - y[c + 1], d2 = x[c + 2] - y[c + 2], d3 = x[c + 3] - y[c + 3];
      s0 += d0 * d0;
      s1 += d1 * d1;
      s2 += d2 * d2;
      s3 += d3 * d3;
    }
    for (; c < dim_; ++c) {
      const double d0 = x[c] - y[c];
      s0 += d0 * d0;
    }
    return (s0 + s1) + (s2 + s3);
  }

  int dim_ = 0;
  std::uint32_t variants_ = 1;
  std::size_t grid_count_ = 0;
  std::vector<Id> rank_id_, scratch_ids_;
  std::vector<double> keys_, scratch_keys_, coords_;
  std::vector<std::uint32_t> permutation_, renumber_, entry_cell_, candidates_;
  std::vector<std::uint32_t> stamp_, cursor_;  // stamp_: the last rank that measured each rank
  std::vector<std::vector<std::uint32_t>> order_;
  std::vector<Span> span_;
  std::vector<NeighborPair> pairs_;
};

}  // namespace nncd::random_grid_detail
