#pragma once
// The parts of KdTree (nn/kd_tree.hpp) that need no space type: the node
// and leaf layout, the tree's storage, building and rebalancing
// (SplitTree), and the per-atom lower bounds that a query accumulates
// across the split planes it crosses (AtomBounds, Cursor).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <numbers>
#include <numeric>
#include <type_traits>
#include <vector>

#include "nncd/nn/neighbor.hpp"
#include "nncd/space/atom.hpp"
#include "nncd/space/euclidean.hpp"

namespace nncd::kd_tree_detail {

inline constexpr int kNone = -1;

/// R^d with L2, one atom known at compile time: its descent needs no
/// per-node look-up of the atom and works in squared distances.
template <class S>
struct IsSingleL2 : std::false_type {};
template <int D>
struct IsSingleL2<Euclidean<D, Norm::kL2>> : std::true_type {};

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
  std::vector<double> coords;  // ids.size() * dim, canonical
};
/// Where a state sits: its leaf and its slot there.
struct Location {
  int leaf = kNone, slot = 0;
};

/// Puts ids/coords[begin...] in the order `order` (absolute indices); dim
/// doubles per state.
inline void permute(std::vector<Id>& ids, std::vector<double>& coords, std::size_t begin,
                    const std::vector<std::size_t>& order, int dim) {
  std::vector<Id> new_ids(order.size());
  std::vector<double> new_coords(order.size() * dim);
  for (std::size_t i = 0; i < order.size(); ++i) {
    new_ids[i] = ids[order[i]];
    std::copy_n(coords.begin() + order[i] * dim, dim, new_coords.begin() + i * dim);
  }
  std::copy(new_ids.begin(), new_ids.end(), ids.begin() + begin);
  std::copy(new_coords.begin(), new_coords.end(), coords.begin() + begin * dim);
}

/// The tree over canonical coordinates, and how it is built and kept
/// balanced: median splits along the coordinate of largest weighted spread,
/// full leaves split, and subtrees that one child dominates rebuilt in
/// place. Nodes, leaves and every node's box (lo[dim], hi[dim], in one
/// array) are stored flat, with free lists that rebuilt subtrees reuse. It
/// needs no space type: a private base of KdTree, which canonicalizes the
/// states, answers the queries, and reads nodes_, leaves_, lo() and hi() as
/// its own.
class SplitTree {
 protected:
  SplitTree(int dim, int leaf_size) : dim_(dim), leaf_size_(leaf_size) {}

  // --- storage -------------------------------------------------------------

  void clear_tree() {
    nodes_.clear();
    leaves_.clear();
    boxes_.clear();
    free_nodes_.clear();
    free_leaves_.clear();
    location_.clear();
    root_ = kNone;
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

  // The ids and canonical coordinates of every state below `node`, appended.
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

  int depth_below(int node) const {
    const Node& n = nodes_[node];
    return n.leaf != kNone ? 1 : 1 + std::max(depth_below(n.left), depth_below(n.right));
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
    if (count <= static_cast<std::size_t>(leaf_size_) || widest == 0.0) {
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
    permute(ids, coords, begin, order, dim_);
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

  // After an insert below `node`: rebuild the highest node from `node` up
  // that one child dominates.
  void rebalance_from(int node) {
    int scapegoat = kNone;
    for (int n = node; n != kNone; n = nodes_[n].parent) {
      const Node& at = nodes_[n];
      if (at.count < static_cast<std::size_t>(4 * leaf_size_)) continue;
      const std::size_t larger = std::max(nodes_[at.left].count, nodes_[at.right].count);
      if (larger > kBalance * at.count) scapegoat = n;
    }
    if (scapegoat != kNone) rebuild(scapegoat);
  }

  static constexpr double kBalance = 0.75;

  int dim_;
  int leaf_size_;
  // How much one unit along each coordinate can move the distance: the
  // weight of the atom it belongs to. Splits follow weighted spread.
  std::vector<double> coordinate_weight_;
  std::vector<Node> nodes_;
  std::vector<double> boxes_;  // per node: lo[dim], hi[dim]
  std::vector<Leaf> leaves_;
  std::vector<int> free_nodes_, free_leaves_;
  std::vector<Location> location_;  // by id
  int root_ = kNone;
};

/// A space whose box_lower_bound is a monotone function of a cheaper key:
/// box_lower_key(q, lo, hi) > lower_key_limit(b) exactly when the bound is
/// past b (see SO3).
template <class S>
concept HasBoxKey = requires(const S& s, const double* p, double b) {
  { s.box_lower_key(p, p, p) } -> std::convertible_to<double>;
  { S::lower_key_limit(b) } -> std::convertible_to<double>;
};

/// The running lower bound of a query to the current cell: per coordinate
/// the gap from q (and from -q, for SO(3) coordinates) to the cell, per
/// atom the accumulated gaps and its weighted bound; and, for SO(2)
/// coordinates, the cell's arc.
struct Cursor {
  const double* q = nullptr;
  std::vector<double> gap_plus, gap_minus, so2_lo, so2_hi;
  std::vector<double> acc_plus, acc_minus, part;
  // The pruning bound whose key key_limit holds (NaN: none yet).
  double key_of = std::numeric_limits<double>::quiet_NaN(), key_limit = 0.0;

  /// The root cell for `query`: no gaps, every arc the whole circle.
  void reset(const double* query, int dim, std::size_t atoms) {
    q = query;
    key_of = std::numeric_limits<double>::quiet_NaN();
    gap_plus.assign(dim, 0.0);
    gap_minus.assign(dim, 0.0);
    so2_lo.assign(dim, -std::numbers::pi);
    so2_hi.assign(dim, std::numbers::pi);
    acc_plus.assign(atoms, 0.0);
    acc_minus.assign(atoms, 0.0);
    part.assign(atoms, 0.0);
  }
};

/// Per atom, its bound from the gaps accumulated across split planes (L2:
/// w sqrt(sum gap^2), L1: w sum gap, SO(2): the gap round the circle,
/// SO(3): w 2 asin(|gap| / 2) for the nearer of q and -q); a space of one
/// L2 atom works in squared distances.
class AtomBounds {
 public:
  AtomBounds() = default;
  explicit AtomBounds(const std::vector<Atom>& atoms) : coord_atom_(state_size_of(atoms), 0) {
    for (std::size_t k = 0; k < atoms.size(); ++k) {
      const Atom& a = atoms[k];
      kind_.push_back(a.kind);
      weight_.push_back(a.weight);
      for (int i = 0; i < a.state_size(); ++i) coord_atom_[a.offset + i] = static_cast<int>(k);
    }
    squared_ = atoms.size() == 1 && atoms[0].kind == AtomKind::kEuclideanL2;
  }

  std::size_t atoms() const { return kind_.size(); }
  AtomKind kind(int atom) const { return kind_[atom]; }
  /// The atom of a state coordinate.
  int atom_of(int coordinate) const { return coord_atom_[coordinate]; }

  /// Whether a cell whose bound is `total` can hold nothing within `bound`.
  /// The margins absorb the rounding of incremental sums.
  bool beyond(double total, double bound) const {
    return squared_ ? total > bound * bound * (1.0 + 1e-12) : total * (1.0 - 1e-12) > bound;
  }

  /// Atom a's bound from its accumulated gaps (squared for L2 and SO(3),
  /// summed for L1 and SO(2); acc_minus: from -q, for SO(3)).
  double bound(int a, double acc_plus, double acc_minus) const {
    switch (kind_[a]) {
      case AtomKind::kEuclideanL2:
        return squared_ ? acc_plus : weight_[a] * std::sqrt(acc_plus);
      case AtomKind::kEuclideanL1:
      case AtomKind::kSO2:
        return weight_[a] * acc_plus;
      case AtomKind::kSO3: {
        const double chord = std::sqrt(std::max(0.0, std::min(acc_plus, acc_minus)));
        return weight_[a] * std::max(0.0, 2.0 * std::asin(std::min(1.0, 0.5 * chord)) - 5e-8);
      }
    }
    return 0.0;
  }

 private:
  std::vector<int> coord_atom_;  // atom of each coordinate
  std::vector<AtomKind> kind_;
  std::vector<double> weight_;
  bool squared_ = false;  // one L2 atom: split-plane bounds are squared
};

/// The gap from angle x to the arc [lo, hi], the shorter way round.
inline double circle_gap(double x, double lo, double hi) {
  if (x >= lo && x <= hi) return 0.0;
  auto circ = [](double a, double b) {
    const double d = std::abs(a - b);
    return d > std::numbers::pi ? 2.0 * std::numbers::pi - d : d;
  };
  return std::min(circ(x, lo), circ(x, hi));
}

}  // namespace nncd::kd_tree_detail
