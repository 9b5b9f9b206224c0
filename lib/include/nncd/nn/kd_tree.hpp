#pragma once
// An exact kd-tree over the coordinates of any BoxBoundedSpace: R^d (L2,
// L1), SO(2) across its seam, SO(3) through its double cover, and weighted
// products and powers of them.
//
//  * Cells are boxes in state coordinates (quaternions as points of R^4,
//    stored with qw >= 0). Queries bound the distance to a cell from below
//    incrementally, as nanoflann does for R^d but atom by atom: descending
//    across a split changes one coordinate's gap, so only that atom's bound
//    is recomputed (L2: w sqrt(sum gap^2), L1: w sum gap, SO(2): the gap
//    round the circle, SO(3): w 2 asin(|gap| / 2) for q and for -q, the
//    double cover). Pruning is exact; a space with one L2 atom works in
//    squared distances. Leaves are scanned with distance_within(), which
//    stops summing once past the bound.
//  * Nodes also keep the tight bounding box of their states, for the
//    box-to-box pruning of the all-pairs self-join.
//  * Splits: the median along the coordinate of largest weighted spread.
//  * Leaves hold up to leaf_size states, copied contiguously, so a leaf scan
//    streams through memory.
//  * Dynamic: insert() descends to a leaf, widening boxes on the way, and
//    splits full leaves. A subtree that one child dominates (more than
//    kBalance of its states) is rebuilt in place (scapegoat style), so any
//    insertion order keeps depth O(log n) at amortised O(log^2 n) per insert,
//    with no full rebuilds.
//  * remove() takes a state out of its leaf; boxes stay as they were (still
//    valid, slightly loose).

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "nncd/nn/bucket.hpp"
#include "nncd/nn/id_set.hpp"
#include "nncd/nn/index.hpp"
#include "nncd/nn/k_best.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

/// How queries bound the distance to a cell: incrementally from the split
/// planes crossed (cheap per node, nanoflann's way), or from each node's
/// tight bounding box (tighter, O(state size) per node: it pays on SO(3),
/// whose states fill a thin shell of R^4 that split cells describe poorly).
enum class KdBounds { kAuto, kSplitPlanes, kTightBoxes };

struct KdTreeOptions {
  int leaf_size = 12;                 // most states in a leaf; >= 1
  KdBounds bounds = KdBounds::kAuto;  // kAuto: tight boxes iff an SO(3) atom
};

template <BoxBoundedSpace S>
class KdTree final : public NearestNeighbors {
 public:
  KdTree(S space, const StateStore& store, KdTreeOptions options = {})
      : NearestNeighbors(store), space_(std::move(space)), options_(options), dim_(space_.state_size()) {
    if (options_.leaf_size < 1) throw std::invalid_argument("KdTree: leaf_size must be >= 1");
    if (store.state_size() != dim_) throw std::invalid_argument("KdTree: store and space disagree on state size");
    // How much one unit along each coordinate can move the distance: the
    // weight of the atom it belongs to. Splits follow weighted spread.
    coordinate_weight_.assign(dim_, 1.0);
    coord_atom_.assign(dim_, 0);
    const std::vector<Atom> atoms = space_.atoms();
    for (std::size_t k = 0; k < atoms.size(); ++k) {
      const Atom& a = atoms[k];
      atom_kind_.push_back(a.kind);
      atom_weight_.push_back(a.weight);
      for (int i = 0; i < a.state_size(); ++i) {
        coordinate_weight_[a.offset + i] = a.weight;
        coord_atom_[a.offset + i] = static_cast<int>(k);
      }
    }
    squared_ = atoms.size() == 1 && atoms[0].kind == AtomKind::kEuclideanL2;
    tight_ = options_.bounds == KdBounds::kTightBoxes;
    if (options_.bounds == KdBounds::kAuto)
      for (const Atom& a : atoms) tight_ = tight_ || a.kind == AtomKind::kSO3;
  }

  std::string name() const override { return "kd_tree"; }

  void build(std::span<const Id> ids) override {
    clear();
    std::vector<Id> unique = ids_.add_all(ids, store().size(), "KdTree");
    location_.resize(store().size());
    if (unique.empty()) return;
    std::vector<double> coords = canonical_coords(unique);
    root_ = build_subtree(unique, coords, 0, unique.size(), kNone);
  }

  void insert(Id id) override {
    if (!mark_present(id)) return;
    std::vector<double>& x = insert_scratch_;  // no allocation per insert (trees grow one state at a time)
    x.assign(store()[id], store()[id] + dim_);
    space_.canonicalize(x.data());
    if (root_ == kNone) {
      root_ = new_leaf(kNone);
      set_box_to_point(root_, x.data());
    }
    int node = root_;
    for (;;) {
      Node& n = nodes_[node];
      ++n.count;
      widen_box(node, x.data());
      if (n.leaf != kNone) break;
      node = x[n.split_dim] < n.split ? n.left : n.right;
    }
    Leaf& leaf = leaves_[nodes_[node].leaf];
    locate(id) = {nodes_[node].leaf, static_cast<int>(leaf.ids.size())};
    leaf.ids.push_back(id);
    leaf.coords.insert(leaf.coords.end(), x.begin(), x.end());
    const int parent = nodes_[node].parent;
    if (static_cast<int>(leaf.ids.size()) > options_.leaf_size) rebuild(node);
    rebalance_from(parent);
  }

  bool remove(Id id) override {
    if (!ids_.erase(id)) return false;
    const Location at = location_[id];
    Leaf& leaf = leaves_[at.leaf];
    if (const auto moved = bucket_swap_remove(leaf.ids, leaf.coords, at.slot, dim_)) location_[*moved].slot = at.slot;
    for (int node = leaf.node; node != kNone; node = nodes_[node].parent) --nodes_[node].count;
    return true;
  }

  void clear() override {
    nodes_.clear();
    leaves_.clear();
    boxes_.clear();
    free_nodes_.clear();
    free_leaves_.clear();
    ids_.clear();
    location_.clear();
    root_ = kNone;
  }

  std::size_t size() const override { return ids_.size(); }
  void list(std::vector<Id>& out) const override { ids_.list(out); }

  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    KBest best(k, out);
    if (k > 0 && root_ != kNone) search_k(root_, q, best);
    best.finish();
    stats_.reported += out.size();
  }

  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    out.clear();
    if (root_ != kNone) search_r(root_, q, r, out);
    std::sort(out.begin(), out.end(), closer);
    stats_.reported += out.size();
  }

  /// A self-join: every leaf against the tree, pruned box to box.
  void all_pairs_within(double r, std::vector<NeighborPair>& out) const override {
    out.clear();
    for (int a = 0; a < static_cast<int>(leaves_.size()); ++a)
      if (leaves_[a].node != kNone && !leaves_[a].ids.empty()) join(a, root_, r, out);
    std::sort(out.begin(), out.end(), pair_before);
    stats_.reported += out.size();
  }

  const S& space() const { return space_; }
  /// Depth of the deepest leaf (for tests of balance).
  int depth() const { return root_ == kNone ? 0 : depth_below(root_); }

 private:
  static constexpr int kNone = -1;
  static constexpr double kBalance = 0.75;
  // R^d with L2 is one atom known at compile time: its descent needs no
  // per-node look-up of the atom and works in squared distances.
  template <class T>
  struct IsL2 : std::false_type {};
  template <int D>
  struct IsL2<Euclidean<D, Norm::kL2>> : std::true_type {};
  static constexpr bool kSingleL2 = IsL2<S>::value;
  static constexpr bool kSingleAtom = kSingleL2;

  struct Node {
    int parent = kNone, left = kNone, right = kNone;
    int leaf = kNone;  // index in leaves_ for a leaf node
    int split_dim = 0;
    double split = 0.0;
    std::size_t count = 0;  // states below
  };
  struct Leaf {
    int node = kNone;  // kNone when free
    std::vector<Id> ids;
    std::vector<double> coords;  // ids.size() * dim_, canonical
  };
  struct Location {
    int leaf = kNone, slot = 0;
  };

  // --- storage -------------------------------------------------------------

  bool mark_present(Id id) {
    if (!ids_.add(id, store().size(), "KdTree")) return false;
    if (id >= location_.size()) location_.resize(id + 1);
    return true;
  }
  Location& locate(Id id) { return location_[id]; }

  int new_node(int parent) {
    int index;
    if (!free_nodes_.empty()) {
      index = free_nodes_.back();
      free_nodes_.pop_back();
      nodes_[index] = Node{};
    } else {
      index = static_cast<int>(nodes_.size());
      nodes_.emplace_back();
      boxes_.resize(boxes_.size() + 2 * dim_);
    }
    nodes_[index].parent = parent;
    return index;
  }
  int new_leaf(int parent) {
    const int node = new_node(parent);
    int index;
    if (!free_leaves_.empty()) {
      index = free_leaves_.back();
      free_leaves_.pop_back();
    } else {
      index = static_cast<int>(leaves_.size());
      leaves_.emplace_back();
    }
    leaves_[index] = Leaf{node, {}, {}};
    nodes_[node].leaf = index;
    return node;
  }
  void free_subtree(int node) {
    Node& n = nodes_[node];
    if (n.leaf != kNone) {
      leaves_[n.leaf] = Leaf{};
      free_leaves_.push_back(n.leaf);
    } else {
      free_subtree(n.left);
      free_subtree(n.right);
    }
    free_nodes_.push_back(node);
  }

  double* lo(int node) { return boxes_.data() + static_cast<std::size_t>(node) * 2 * dim_; }
  double* hi(int node) { return lo(node) + dim_; }
  const double* lo(int node) const { return boxes_.data() + static_cast<std::size_t>(node) * 2 * dim_; }
  const double* hi(int node) const { return lo(node) + dim_; }

  void set_box_to_point(int node, const double* x) {
    std::copy_n(x, dim_, lo(node));
    std::copy_n(x, dim_, hi(node));
  }
  void widen_box(int node, const double* x) {
    double* l = lo(node);
    double* h = hi(node);
    for (int i = 0; i < dim_; ++i) {
      l[i] = std::min(l[i], x[i]);
      h[i] = std::max(h[i], x[i]);
    }
  }

  std::vector<double> canonical_coords(const std::vector<Id>& ids) const {
    std::vector<double> coords(ids.size() * dim_);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      std::copy_n(store()[ids[i]], dim_, coords.begin() + i * dim_);
      space_.canonicalize(coords.data() + i * dim_);
    }
    return coords;
  }

  // --- building ------------------------------------------------------------

  // Builds the subtree over ids[begin, end) (coords parallel to ids) and
  // returns its root. Reorders both ranges.
  int build_subtree(std::vector<Id>& ids, std::vector<double>& coords, std::size_t begin, std::size_t end, int parent) {
    const std::size_t count = end - begin;
    // The box and the coordinate of largest weighted spread.
    std::vector<double> box_lo(dim_, std::numeric_limits<double>::infinity());
    std::vector<double> box_hi(dim_, -std::numeric_limits<double>::infinity());
    for (std::size_t i = begin; i < end; ++i)
      for (int c = 0; c < dim_; ++c) {
        const double v = coords[i * dim_ + c];
        box_lo[c] = std::min(box_lo[c], v);
        box_hi[c] = std::max(box_hi[c], v);
      }
    int split_dim = 0;
    double widest = 0.0;
    for (int c = 0; c < dim_; ++c) {
      const double spread = coordinate_weight_[c] * (box_hi[c] - box_lo[c]);
      if (spread > widest) widest = spread, split_dim = c;
    }
    if (count <= static_cast<std::size_t>(options_.leaf_size) || widest == 0.0) {
      const int node = new_leaf(parent);
      Leaf& leaf = leaves_[nodes_[node].leaf];
      leaf.ids.assign(ids.begin() + begin, ids.begin() + end);
      leaf.coords.assign(coords.begin() + begin * dim_, coords.begin() + end * dim_);
      for (std::size_t i = 0; i < count; ++i) locate(leaf.ids[i]) = {nodes_[node].leaf, static_cast<int>(i)};
      finish_node(node, box_lo, box_hi, count);
      return node;
    }
    // Median split; every state equal to the split value goes right, and if
    // that leaves the left empty (many states at the minimum), split just
    // above the minimum instead.
    std::vector<std::size_t> order(count);
    std::iota(order.begin(), order.end(), begin);
    auto value = [&](std::size_t i) { return coords[i * dim_ + split_dim]; };
    const std::size_t mid = count / 2;
    std::nth_element(order.begin(), order.begin() + mid, order.end(),
                     [&](std::size_t a, std::size_t b) { return value(a) < value(b); });
    double split = value(order[mid]);
    auto left_end = std::partition(order.begin(), order.end(), [&](std::size_t i) { return value(i) < split; });
    if (left_end == order.begin()) {
      double next = std::numeric_limits<double>::infinity();
      for (std::size_t i : order)
        if (value(i) > split) next = std::min(next, value(i));
      split = next;
      left_end = std::partition(order.begin(), order.end(), [&](std::size_t i) { return value(i) < split; });
    }
    permute(ids, coords, begin, order);
    const std::size_t cut = begin + static_cast<std::size_t>(left_end - order.begin());

    const int node = new_node(parent);
    nodes_[node].split_dim = split_dim;
    nodes_[node].split = split;
    const int left = build_subtree(ids, coords, begin, cut, node);
    const int right = build_subtree(ids, coords, cut, end, node);
    nodes_[node].left = left;
    nodes_[node].right = right;
    finish_node(node, box_lo, box_hi, count);
    return node;
  }

  void finish_node(int node, const std::vector<double>& box_lo, const std::vector<double>& box_hi, std::size_t count) {
    std::copy(box_lo.begin(), box_lo.end(), lo(node));
    std::copy(box_hi.begin(), box_hi.end(), hi(node));
    nodes_[node].count = count;
  }

  // Puts ids/coords[begin...] in the order `order` (absolute indices).
  void permute(std::vector<Id>& ids, std::vector<double>& coords, std::size_t begin,
               const std::vector<std::size_t>& order) const {
    std::vector<Id> new_ids(order.size());
    std::vector<double> new_coords(order.size() * dim_);
    for (std::size_t i = 0; i < order.size(); ++i) {
      new_ids[i] = ids[order[i]];
      std::copy_n(coords.begin() + order[i] * dim_, dim_, new_coords.begin() + i * dim_);
    }
    std::copy(new_ids.begin(), new_ids.end(), ids.begin() + begin);
    std::copy(new_coords.begin(), new_coords.end(), coords.begin() + begin * dim_);
  }

  // Rebuilds the subtree at `node` from the states below it, in place.
  void rebuild(int node) {
    std::vector<Id> ids;
    std::vector<double> coords;
    collect(node, ids, coords);
    const int parent = nodes_[node].parent;
    free_subtree(node);
    const int fresh = ids.empty() ? new_leaf(parent) : build_subtree(ids, coords, 0, ids.size(), parent);
    if (ids.empty()) nodes_[fresh].count = 0;
    if (parent == kNone)
      root_ = fresh;
    else if (nodes_[parent].left == node)
      nodes_[parent].left = fresh;
    else
      nodes_[parent].right = fresh;
  }

  void collect(int node, std::vector<Id>& ids, std::vector<double>& coords) const {
    const Node& n = nodes_[node];
    if (n.leaf != kNone) {
      const Leaf& leaf = leaves_[n.leaf];
      ids.insert(ids.end(), leaf.ids.begin(), leaf.ids.end());
      coords.insert(coords.end(), leaf.coords.begin(), leaf.coords.end());
      return;
    }
    collect(n.left, ids, coords);
    collect(n.right, ids, coords);
  }

  // After an insert below `node`: rebuild the highest node from `node` up
  // that one child dominates.
  void rebalance_from(int node) {
    int scapegoat = kNone;
    for (int n = node; n != kNone; n = nodes_[n].parent) {
      const Node& at = nodes_[n];
      if (at.count < static_cast<std::size_t>(4 * options_.leaf_size)) continue;
      const std::size_t larger = std::max(nodes_[at.left].count, nodes_[at.right].count);
      if (larger > kBalance * at.count) scapegoat = n;
    }
    if (scapegoat != kNone) rebuild(scapegoat);
  }

  int depth_below(int node) const {
    const Node& n = nodes_[node];
    return n.leaf != kNone ? 1 : 1 + std::max(depth_below(n.left), depth_below(n.right));
  }

  // --- queries -------------------------------------------------------------

  // The running lower bound of a query to the current cell: per coordinate
  // the gap from q (and from -q, for SO(3) coordinates) to the cell, per
  // atom the accumulated gaps and its weighted bound; and, for SO(2)
  // coordinates, the cell's arc.
  struct Cursor {
    const double* q = nullptr;
    std::vector<double> gap_plus, gap_minus, so2_lo, so2_hi;
    std::vector<double> acc_plus, acc_minus, part;
  };

  Cursor& cursor(const double* q) const {
    Cursor& c = cursor_;
    c.q = q;
    c.gap_plus.assign(dim_, 0.0);
    c.gap_minus.assign(dim_, 0.0);
    c.so2_lo.assign(dim_, -std::numbers::pi);
    c.so2_hi.assign(dim_, std::numbers::pi);
    c.acc_plus.assign(atom_kind_.size(), 0.0);
    c.acc_minus.assign(atom_kind_.size(), 0.0);
    c.part.assign(atom_kind_.size(), 0.0);
    return c;
  }

  // Whether a cell whose bound is `total` can hold nothing within `bound`.
  // The margins absorb the rounding of incremental sums.
  bool beyond(double total, double bound) const {
    return squared_ ? total > bound * bound * (1.0 + 1e-12) : total * (1.0 - 1e-12) > bound;
  }

  double atom_bound(int a, double acc_plus, double acc_minus) const {
    if constexpr (kSingleL2) return acc_plus;
    switch (atom_kind_[a]) {
      case AtomKind::kEuclideanL2:
        return squared_ ? acc_plus : atom_weight_[a] * std::sqrt(acc_plus);
      case AtomKind::kEuclideanL1:
      case AtomKind::kSO2:
        return atom_weight_[a] * acc_plus;
      case AtomKind::kSO3: {
        const double chord = std::sqrt(std::max(0.0, std::min(acc_plus, acc_minus)));
        return atom_weight_[a] * std::max(0.0, 2.0 * std::asin(std::min(1.0, 0.5 * chord)) - 5e-8);
      }
    }
    return 0.0;
  }

  static double circle_gap(double x, double lo, double hi) {
    if (x >= lo && x <= hi) return 0.0;
    auto circ = [](double a, double b) {
      const double d = std::abs(a - b);
      return d > std::numbers::pi ? 2.0 * std::numbers::pi - d : d;
    };
    return std::min(circ(x, lo), circ(x, hi));
  }

  // Depth-first, nearer child first; `bound()` is the current pruning radius
  // (the k-th best so far, or r), `scan(leaf)` handles a leaf.
  template <class Bound, class Scan>
  void descend(int node, double total, Cursor& c, const Bound& bound, const Scan& scan) const {
    ++stats_.nodes_visited;
    const Node& n = nodes_[node];
    if (n.leaf != kNone) {
      scan(leaves_[n.leaf]);
      return;
    }
    if (tight_) {
      const double bl = space_.box_lower_bound(c.q, lo(n.left), hi(n.left));
      const double br = space_.box_lower_bound(c.q, lo(n.right), hi(n.right));
      const bool left_first = bl <= br;
      const double b1 = left_first ? bl : br, b2 = left_first ? br : bl;
      if (b1 > bound()) return;
      descend(left_first ? n.left : n.right, b1, c, bound, scan);
      if (b2 > bound()) return;
      descend(left_first ? n.right : n.left, b2, c, bound, scan);
      return;
    }
    const int dim = n.split_dim, a = kSingleAtom ? 0 : coord_atom_[dim];
    const double s = n.split, x = c.q[dim];
    const AtomKind kind = kSingleL2 ? AtomKind::kEuclideanL2 : atom_kind_[a];
    if (kind == AtomKind::kEuclideanL2 || kind == AtomKind::kEuclideanL1) {
      // The near side keeps its bound; the far side's gap becomes |x - s|.
      const int near = x < s ? n.left : n.right, far = x < s ? n.right : n.left;
      descend(near, total, c, bound, scan);
      const double old_gap = c.gap_plus[dim], old_acc = c.acc_plus[a], old_part = c.part[a];
      const double gap = std::abs(x - s);
      const double acc = kind == AtomKind::kEuclideanL2 ? std::max(0.0, old_acc - old_gap * old_gap + gap * gap)
                                                        : std::max(0.0, old_acc - old_gap + gap);
      const double part = atom_bound(a, acc, 0.0);
      const double far_total = total - old_part + part;
      if (beyond(far_total, bound())) return;
      c.gap_plus[dim] = gap, c.acc_plus[a] = acc, c.part[a] = part;
      descend(far, far_total, c, bound, scan);
      c.gap_plus[dim] = old_gap, c.acc_plus[a] = old_acc, c.part[a] = old_part;
      return;
    }
    // SO(2) and SO(3): both children may change, so bound both.
    struct Side {
      int node;
      double gap_plus, gap_minus, acc_plus, acc_minus, part, total;
    };
    auto side = [&](int child, bool left) {
      Side sd{child, c.gap_plus[dim], c.gap_minus[dim], c.acc_plus[a], c.acc_minus[a], 0.0, 0.0};
      if (kind == AtomKind::kSO2) {
        sd.gap_plus = left ? circle_gap(x, c.so2_lo[dim], s) : circle_gap(x, s, c.so2_hi[dim]);
        sd.acc_plus = sd.gap_plus;
      } else {
        auto moved = [&](double v, double old) { return (v < s) == left ? old : std::abs(v - s); };
        sd.gap_plus = moved(x, c.gap_plus[dim]);
        sd.gap_minus = moved(-x, c.gap_minus[dim]);
        sd.acc_plus = std::max(0.0, c.acc_plus[a] - c.gap_plus[dim] * c.gap_plus[dim] + sd.gap_plus * sd.gap_plus);
        sd.acc_minus =
            std::max(0.0, c.acc_minus[a] - c.gap_minus[dim] * c.gap_minus[dim] + sd.gap_minus * sd.gap_minus);
      }
      sd.part = atom_bound(a, sd.acc_plus, sd.acc_minus);
      sd.total = total - c.part[a] + sd.part;
      return sd;
    };
    Side first = side(n.left, true), second = side(n.right, false);
    if (second.total < first.total) std::swap(first, second);
    for (const Side* sd : {&first, &second}) {
      if (beyond(sd->total, bound())) return;  // sides are in increasing order
      const double saved[] = {c.gap_plus[dim], c.gap_minus[dim], c.acc_plus[a], c.acc_minus[a],
                              c.part[a],       c.so2_lo[dim],    c.so2_hi[dim]};
      c.gap_plus[dim] = sd->gap_plus, c.gap_minus[dim] = sd->gap_minus;
      c.acc_plus[a] = sd->acc_plus, c.acc_minus[a] = sd->acc_minus, c.part[a] = sd->part;
      if (sd->node == n.left)
        c.so2_hi[dim] = s;
      else
        c.so2_lo[dim] = s;
      descend(sd->node, sd->total, c, bound, scan);
      c.gap_plus[dim] = saved[0], c.gap_minus[dim] = saved[1];
      c.acc_plus[a] = saved[2], c.acc_minus[a] = saved[3], c.part[a] = saved[4];
      c.so2_lo[dim] = saved[5], c.so2_hi[dim] = saved[6];
    }
  }

  void search_k(int node, const double* q, KBest& best) const {
    descend(
        node, 0.0, cursor(q), [&] { return best.bound(); },
        [&](const Leaf& leaf) {
          const double* x = leaf.coords.data();
          double bound = best.bound();
          for (std::size_t i = 0; i < leaf.ids.size(); ++i, x += dim_) {
            const double d = space_.distance_within(q, x, bound);
            if (d <= bound) {  // most candidates fail here, before the heap
              best.offer(leaf.ids[i], d);
              bound = best.bound();
            }
          }
          stats_.dist_evals += leaf.ids.size();
        });
  }

  void search_r(int node, const double* q, double r, std::vector<Neighbor>& out) const {
    descend(
        node, 0.0, cursor(q), [r] { return r; },
        [&](const Leaf& leaf) {
          const double* x = leaf.coords.data();
          for (std::size_t i = 0; i < leaf.ids.size(); ++i, x += dim_) {
            const double d = space_.distance_within(q, x, r);
            if (d <= r) out.push_back({leaf.ids[i], d});
          }
          stats_.dist_evals += leaf.ids.size();
        });
  }

  // Pairs between leaf a and the leaves below `node` with index >= a.
  void join(int a, int node, double r, std::vector<NeighborPair>& out) const {
    ++stats_.nodes_visited;
    const int a_node = leaves_[a].node;
    if (space_.box_box_lower_bound(lo(a_node), hi(a_node), lo(node), hi(node)) > r) return;
    const Node& n = nodes_[node];
    if (n.leaf == kNone) {
      join(a, n.left, r, out);
      join(a, n.right, r, out);
      return;
    }
    if (n.leaf < a) return;
    const Leaf& la = leaves_[a];
    const Leaf& lb = leaves_[n.leaf];
    for (std::size_t i = 0; i < la.ids.size(); ++i) {
      const double* x = la.coords.data() + i * dim_;
      for (std::size_t j = n.leaf == a ? i + 1 : 0; j < lb.ids.size(); ++j) {
        const double d = space_.distance(x, lb.coords.data() + j * dim_);
        ++stats_.dist_evals;
        if (d <= r) out.push_back({std::min(la.ids[i], lb.ids[j]), std::max(la.ids[i], lb.ids[j]), d});
      }
    }
  }

  S space_;
  KdTreeOptions options_;
  int dim_;
  std::vector<double> coordinate_weight_;
  std::vector<int> coord_atom_;  // atom of each coordinate
  std::vector<AtomKind> atom_kind_;
  std::vector<double> atom_weight_;
  bool squared_ = false;  // one L2 atom: split-plane bounds are squared
  bool tight_ = false;    // bound with tight boxes, not split planes
  std::vector<Node> nodes_;
  std::vector<double> boxes_;  // per node: lo[dim_], hi[dim_]
  std::vector<Leaf> leaves_;
  std::vector<int> free_nodes_, free_leaves_;
  IdSet ids_;
  std::vector<Location> location_;
  int root_ = kNone;
  mutable Cursor cursor_;
  std::vector<double> insert_scratch_;
};

}  // namespace nncd
