#pragma once
// Random grids for all-pairs r-near neighbours (AP): the structure of Aiger,
// Kaplan and Sharir ("Reporting neighbors in high-dimensional Euclidean
// space", SODA 2013 / SIAM J. Comput. 2014) that the paper (Sec. 2.3, Table 1)
// cites for AP. Approximate: it may miss neighbours, never reports a false one.
//
// Method.
//  * L uniform grids of cell side w = cell_side_factor * r over the state
//    coordinates, each randomly shifted. Coordinates are scaled by their
//    atom's weight, so one grid unit is one unit of the space's weighted
//    distance. States are hashed to cells (a 64-bit key of the integer cell
//    coordinates, an open-addressing table per grid). A pair sharing a cell
//    in some grid is a candidate; every candidate is checked with the space's
//    own distance, so no false pair is reported, and each is reported once.
//  * Axis-aligned, not rotated. Aiger-Kaplan-Sharir analyse both: shifts
//    alone cost (0.484 sqrt d)^d, shifts and rotations about 6.74^d, so
//    shifts alone win for every d below ~190 (the paper's range is 2..32),
//    and a rotation costs O(d^2) per state per grid instead of O(d). Rotating
//    only makes the worst direction as good as the average one; the default
//    recall model averages over directions, which uniformly sampled data
//    supply.
//  * Non-Euclidean atoms: SO(2) angles get a periodic grid (an integer number
//    of cells round the circle, each at least w wide). SO(3) quaternions are
//    gridded as points of R^4 with qw >= 0 (canonicalize), and a state whose
//    qw is within r / weight of 0 is also entered with that quaternion
//    negated: if q1.q2 < 0 with both qw >= 0, the nearer representative is
//    -q2 and both qw are at most the distance. The chord |q1 - q2| never
//    exceeds the distance acos|q1.q2|. Every kind of atom is supported; at
//    most 4 SO(3) factors (2^4 entries per state).
//  * Shifts are stratified across grids: in coordinate c grid g is shifted
//    by (pi_c(g) + U) / L cells, pi_c a random permutation. Each grid alone
//    is uniformly shifted, so the recall model holds grid by grid, and
//    stratification provably only lowers a pair's chance of being missed by
//    all grids (see GridDesign::draw_shifts()): measured, 3-10 times fewer
//    misses than the design value and far less spread from seed to seed.
//
// Design. The recall models that pick L, and the choice of the cell side,
// are GridDesign's (nn/random_grid_design.hpp, with RandomGridOptions).
// grids() and expected_recall() report the design.
//
// Radius. The grids are designed for RandomGridOptions::radius. Queries with
// r <= radius use them (recall only improves for smaller r); a larger r
// throws std::invalid_argument (kThrow, default) or is answered exactly by a
// linear scan (kLinearScan). set_radius() re-designs and re-hashes.
//
// Queries. nearest and nearest_k are not what this structure is for:
// supports() says no and they throw. insert() hashes the state into every
// grid, remove() unlinks it. within(q, r) scans q's cell in every grid. AP
// puts the states in a spatial order (so that neighbours sit close in
// memory), lays each grid's cells out flat (a counting sort), and for each
// state scans the members after it in each of its cells; a stamp per state
// drops repeats across grids, so each candidate is measured once. Pairs come
// out sorted by (i, j) from two counting sorts (random_grid_detail::
// GridPairJoin, nn/random_grid_detail.hpp). Stats: dist_evals,
// nodes_visited (cells touched), reported.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nncd/nn/index.hpp"
#include "nncd/nn/neighbor_sort.hpp"
#include "nncd/nn/random_grid_design.hpp"
#include "nncd/nn/random_grid_detail.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

template <BoxBoundedSpace S>
class RandomGrid final : public NearestNeighbors {
 public:
  RandomGrid(S space, const StateStore& store, RandomGridOptions options)
      : NearestNeighbors(store), space_(std::move(space)), dim_(space_.state_size()) {
    if (store.state_size() != dim_) throw std::invalid_argument("RandomGrid: store and space disagree on state size");
    design_ = GridDesign(space_.atoms(), options);
    const std::vector<Atom>& atoms = design_.atoms();
    if (state_size_of(atoms) != dim_)
      throw std::invalid_argument("RandomGrid: the space's atoms do not cover its state");
    int so3 = 0;
    for (const Atom& a : atoms) so3 += a.kind == AtomKind::kSO3;
    if (so3 > kMaxSo3Atoms)
      throw std::invalid_argument("RandomGrid: at most " + std::to_string(kMaxSo3Atoms) + " SO(3) factors (got " +
                                  std::to_string(so3) + ")");
    variants_ = 1u << so3;
    single_l2_ = atoms.size() == 1 && atoms[0].kind == AtomKind::kEuclideanL2;
    design(options.radius, design_.initial_factor());
  }

  std::string name() const override { return "random_grid"; }
  bool exact() const override { return false; }
  bool supports(NnQuery q) const override { return q != NnQuery::kNearest && q != NnQuery::kNearestK; }

  // Grid by grid, so that one grid's table stays in cache.
  void build(std::span<const Id> ids) override {
    clear();
    Id top = 0;
    for (Id id : ids) {
      if (id >= store().size())
        throw std::out_of_range("RandomGrid: id " + std::to_string(id) + " is not in the store");
      top = std::max(top, id);
    }
    if (ids.empty()) return;
    const RandomGridOptions& options = design_.options();
    if (options.cell_side_factor == 0.0 && options.grids == 0 && options.model == GridRecallModel::kUniformPairs &&
        ids.size() >= kAutoMinStates) {
      const std::vector<double> gaps =
          random_grid_detail::pair_gaps(space_, store(), ids, design_.atoms(), options.seed);
      const double factor = design_.tuned_factor(gaps, ids.size());
      design(design_.radius(), factor);  // also restores the geometry tuned_factor() tried on
    }
    reserve_ids(top + 1);
    std::vector<Id> fresh;
    fresh.reserve(ids.size());
    for (Id id : ids)
      if (!present_[id]) {
        present_[id] = 1;
        fresh.push_back(id);
      }
    size_ = fresh.size();
    // Every entry's coordinates, entry by entry.
    std::vector<double> coords;
    coords.reserve(fresh.size() * dim_);
    for (Id id : fresh) {
      const int count = make_variants(store()[id], design_.radius());
      variant_count_[id] = static_cast<std::uint8_t>(count);
      coords.insert(coords.end(), variant_.begin(), variant_.begin() + count * dim_);
    }
    for (Grid& grid : grids_) {
      const double* x = coords.data();
      for (Id id : fresh)
        for (std::uint32_t v = 0; v < variant_count_[id]; ++v, x += dim_) link(grid, id * variants_ + v, x);
    }
  }

  void insert(Id id) override {
    if (id >= store().size()) throw std::out_of_range("RandomGrid: id " + std::to_string(id) + " is not in the store");
    if (id < present_.size() && present_[id]) return;
    if (id >= present_.size()) reserve_ids(id + 1);
    present_[id] = 1;
    ++size_;
    const int count = make_variants(store()[id], design_.radius());
    variant_count_[id] = static_cast<std::uint8_t>(count);
    for (Grid& grid : grids_)
      for (int v = 0; v < count; ++v) link(grid, id * variants_ + v, variant_.data() + v * dim_);
  }

  bool remove(Id id) override {
    if (id >= present_.size() || !present_[id]) return false;
    for (Grid& grid : grids_)
      for (std::uint32_t v = 0; v < variant_count_[id]; ++v) {
        const std::uint32_t entry = id * variants_ + v;
        std::uint32_t* link = &grid.head[grid.cell_of[entry]];
        while (*link != entry) link = &grid.next[*link];
        *link = grid.next[entry];
      }
    present_[id] = 0;
    --size_;
    return true;
  }

  void clear() override {
    for (Grid& grid : grids_) {
      grid.keys.assign(16, 0);
      grid.slots.assign(16, kNone);
      grid.head.clear();
      grid.next.clear();
      grid.cell_of.clear();
    }
    present_.clear();
    variant_count_.clear();
    size_ = 0;
  }

  std::size_t size() const override { return size_; }

  void list(std::vector<Id>& out) const override {
    out.clear();
    for (Id id = 0; id < present_.size(); ++id)
      if (present_[id]) out.push_back(id);
  }

  std::optional<Neighbor> nearest(const double*) const override { unsupported("nearest"); }
  void nearest_k(const double*, std::size_t, std::vector<Neighbor>&) const override { unsupported("nearest_k"); }

  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    out.clear();
    const bool scan = beyond(r, "within");
    if (size_ == 0 || !(r >= 0.0)) return;
    if (scan) {
      for (Id id = 0; id < present_.size(); ++id)
        if (present_[id]) offer(q, id, r, out);
    } else {
      // Stored entries cover both signs of near-boundary quaternions, so the
      // query needs only its canonical form.
      query_.assign(q, q + dim_);
      space_.canonicalize(query_.data());
      if (seen_.size() < present_.size()) seen_.resize(present_.size(), 0);
      if (++epoch_ == 0) {  // wrapped: forget every old mark
        std::fill(seen_.begin(), seen_.end(), 0);
        epoch_ = 1;
      }
      for (const Grid& grid : grids_) {
        const std::uint32_t cell = grid.find(cell_key(grid, query_.data()));
        if (cell == kNone) continue;
        ++stats_.nodes_visited;
        for (std::uint32_t e = grid.head[cell]; e != kNone; e = grid.next[e]) {
          const Id id = e / variants_;
          if (seen_[id] == epoch_) continue;
          seen_[id] = epoch_;
          offer(q, id, r, out);
        }
      }
    }
    sort_closest_first(out);
    stats_.reported += out.size();
  }

  void all_pairs_within(double r, std::vector<NeighborPair>& out) const override {
    out.clear();
    const bool scan = beyond(r, "all_pairs_within");
    if (size_ < 2 || !(r >= 0.0)) return;
    std::vector<Id>& ids = ids_;
    list(ids);
    if (scan) {
      for (std::size_t a = 0; a < ids.size(); ++a)
        for (std::size_t b = a + 1; b < ids.size(); ++b) {
          const double d = space_.distance_within(store()[ids[a]], store()[ids[b]], r);
          ++stats_.dist_evals;
          if (d <= r) out.push_back({ids[a], ids[b], d});
        }
    } else {
      join_.order(space_, store(), ids, design_.scale());
      join_.collect_cells(grids_, variant_count_, variants_);
      if (variants_ == 1)
        join_.scan<1>(space_, r, single_l2_, variant_count_, stats_);
      else
        join_.scan<0>(space_, r, single_l2_, variant_count_, stats_);
      join_.sort_pairs(present_.size(), out);
    }
    stats_.reported += out.size();
  }

  /// Re-designs for r when it is not the radius of the design.
  void expect_radius(double r) override {
    if (r != design_.radius()) set_radius(r);
  }

  /// Re-designs the grids for radius r (cell side, number of grids, shifts
  /// from the same seed) and re-hashes every indexed state.
  void set_radius(double r) {
    std::vector<Id> ids;
    list(ids);
    design(r, design_.initial_factor());
    build(ids);
  }

  const S& space() const { return space_; }
  double radius() const { return design_.radius(); }
  double cell_side() const { return design_.cell_side(); }
  /// cell_side() / radius(): the option, or the automatic choice.
  double cell_side_factor() const { return design_.factor(); }
  /// L, the number of grids.
  int grids() const { return static_cast<int>(grids_.size()); }
  /// GridDesign::expected_recall(): the recall the model promises for L grids.
  double expected_recall() const { return design_.expected_recall(); }
  /// GridDesign::single_grid_probability(): one grid's chance for a pair.
  double single_grid_probability() const { return design_.single_grid_probability(); }

 private:
  using Grid = random_grid_detail::Grid;
  static constexpr std::uint32_t kNone = random_grid_detail::kNone;
  static constexpr int kMaxSo3Atoms = 4;
  static constexpr std::size_t kAutoMinStates = 512;  // smaller builds keep the static default

  // Designs for radius r and cell side factor `factor` (GridDesign::design),
  // makes one grid per shift, and empties the index.
  void design(double r, double factor) {
    design_.design(r, factor);
    std::vector<std::vector<double>> shifts = design_.draw_shifts();
    grids_.assign(shifts.size(), Grid{});
    for (std::size_t g = 0; g < shifts.size(); ++g) grids_[g].shift = std::move(shifts[g]);
    clear();
  }

  // --- hashing -------------------------------------------------------------

  std::uint64_t cell_key(const Grid& grid, const double* x) const {
    return random_grid_detail::cell_key(grid, x, design_.scale().data(), design_.period().data(), dim_);
  }

  // Puts entry (coordinates x) at the head of its cell's list.
  void link(Grid& grid, std::uint32_t entry, const double* x) const {
    const std::uint32_t cell = grid.find_or_add(cell_key(grid, x));
    grid.next[entry] = grid.head[cell];
    grid.head[cell] = entry;
    grid.cell_of[entry] = cell;
  }

  // The canonical state and, for each SO(3) factor with qw <= r / weight,
  // copies with that quaternion negated, into variant_; returns how many.
  int make_variants(const double* state, double r) const {
    variant_.resize(static_cast<std::size_t>(variants_) * dim_);
    std::copy_n(state, dim_, variant_.begin());
    space_.canonicalize(variant_.data());
    int count = 1;
    for (const auto& [offset, weight] : design_.so3()) {
      if (!(variant_[offset + 3] <= r / weight)) continue;
      for (int v = 0; v < count; ++v) {
        double* copy = variant_.data() + (count + v) * dim_;
        std::copy_n(variant_.data() + v * dim_, dim_, copy);
        for (int k = 0; k < 4; ++k) copy[offset + k] = -copy[offset + k];
      }
      count *= 2;
    }
    return count;
  }

  void reserve_ids(std::size_t ids) {
    if (ids <= present_.size()) return;
    if (ids * variants_ >= kNone) throw std::length_error("RandomGrid: too many ids for 32-bit entries");
    present_.resize(ids, 0);
    variant_count_.resize(ids, 0);
    for (Grid& grid : grids_) {
      grid.next.resize(ids * variants_, kNone);
      grid.cell_of.resize(ids * variants_, kNone);
    }
  }

  // --- queries -------------------------------------------------------------

  bool beyond(double r, const char* query) const {
    const double radius = design_.radius();
    if (!(r > radius)) return false;  // also NaN, which then finds nothing
    if (design_.options().beyond_radius == GridBeyondRadius::kLinearScan) return true;
    throw std::invalid_argument("RandomGrid::" + std::string(query) + ": radius " + std::to_string(r) +
                                " exceeds the radius " + std::to_string(radius) +
                                " the grids were designed for (RandomGridOptions::radius; set_radius() re-designs)");
  }

  void offer(const double* q, Id id, double r, std::vector<Neighbor>& out) const {
    const double d = space_.distance_within(q, store()[id], r);
    ++stats_.dist_evals;
    if (d <= r) out.push_back({id, d});
  }

  S space_;
  int dim_;
  GridDesign design_;
  std::uint32_t variants_ = 1;  // entries per state: 2^(SO(3) factors)
  bool single_l2_ = false;      // R^d with L2: squared distances screen candidates
  // Contents.
  std::vector<Grid> grids_;
  std::vector<std::uint8_t> present_, variant_count_;
  std::size_t size_ = 0;
  // Query scratch.
  mutable std::vector<double> variant_, query_;
  mutable std::vector<std::uint32_t> seen_;  // within: epoch that measured each id
  mutable std::uint32_t epoch_ = 0;
  mutable std::vector<Id> ids_;
  mutable random_grid_detail::GridPairJoin join_;  // AP, with its scratch kept between calls
};

}  // namespace nncd
