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
//
// What needs no space type lives in nn/kd_tree_detail.hpp: the tree over
// canonical coordinates with its building and rebalancing (SplitTree, a
// private base), and the per-atom bounds (AtomBounds, Cursor). This file
// canonicalizes states and answers the queries.

#include <algorithm>
#include <cmath>

#include "nncd/nn/bucket.hpp"
#include "nncd/nn/id_set.hpp"
#include "nncd/nn/index.hpp"
#include "nncd/nn/k_best.hpp"
#include "nncd/nn/kd_tree_detail.hpp"
#include "nncd/nn/neighbor_sort.hpp"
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
class KdTree final : public NearestNeighbors, private kd_tree_detail::SplitTree {
 public:
  KdTree(S space, const StateStore& store, KdTreeOptions options = {})
      : NearestNeighbors(store),
        SplitTree(space.state_size(), options.leaf_size),
        space_(std::move(space)),
        options_(options) {
    if (options_.leaf_size < 1) throw std::invalid_argument("KdTree: leaf_size must be >= 1");
    if (store.state_size() != dim_) throw std::invalid_argument("KdTree: store and space disagree on state size");
    coordinate_weight_.assign(dim_, 1.0);
    const std::vector<Atom> atoms = space_.atoms();
    for (const Atom& a : atoms)
      for (int i = 0; i < a.state_size(); ++i) coordinate_weight_[a.offset + i] = a.weight;
    bounds_ = kd_tree_detail::AtomBounds(atoms);
    tight_ = uses_tight_boxes(options_, atoms);
  }

  /// Whether a tree with these options over these atoms bounds its cells
  /// by tight boxes (kAuto: iff an SO(3) atom), not by split planes.
  static bool uses_tight_boxes(const KdTreeOptions& options, const std::vector<Atom>& atoms) {
    if (options.bounds != KdBounds::kAuto) return options.bounds == KdBounds::kTightBoxes;
    return std::any_of(atoms.begin(), atoms.end(), [](const Atom& a) { return a.kind == AtomKind::kSO3; });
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
    clear_tree();
    ids_.clear();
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
    sort_closest_first(out);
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
  using Node = kd_tree_detail::Node;
  using Leaf = kd_tree_detail::Leaf;
  using Location = kd_tree_detail::Location;
  using Cursor = kd_tree_detail::Cursor;
  static constexpr int kNone = kd_tree_detail::kNone;
  // R^d with L2 is one atom known at compile time: its descent needs no
  // per-node look-up of the atom and works in squared distances.
  static constexpr bool kSingleL2 = kd_tree_detail::IsSingleL2<S>::value;
  static constexpr bool kSingleAtom = kSingleL2;

  // --- storage -------------------------------------------------------------

  bool mark_present(Id id) {
    if (!ids_.add(id, store().size(), "KdTree")) return false;
    if (id >= location_.size()) location_.resize(id + 1);
    return true;
  }

  std::vector<double> canonical_coords(const std::vector<Id>& ids) const {
    std::vector<double> coords(ids.size() * dim_);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      std::copy_n(store()[ids[i]], dim_, coords.begin() + i * dim_);
      space_.canonicalize(coords.data() + i * dim_);
    }
    return coords;
  }

  // --- queries -------------------------------------------------------------

  Cursor& cursor(const double* q) const {
    cursor_.reset(q, dim_, bounds_.atoms());
    return cursor_;
  }

  double atom_bound(int a, double acc_plus, double acc_minus) const {
    if constexpr (kSingleL2) return acc_plus;
    return bounds_.bound(a, acc_plus, acc_minus);
  }

  // Tight boxes compare a monotone key of each child's box bound with the
  // key of the pruning bound: SO(3)'s squared chord (no asin per node; the
  // bound's key is cached while the bound holds), else the bound itself.
  double box_key(const double* q, int node) const {
    if constexpr (kd_tree_detail::HasBoxKey<S>) return space_.box_lower_key(q, lo(node), hi(node));
    return space_.box_lower_bound(q, lo(node), hi(node));
  }
  double key_limit(Cursor& c, double bound) const {
    if constexpr (kd_tree_detail::HasBoxKey<S>) {
      if (bound != c.key_of) c.key_of = bound, c.key_limit = S::lower_key_limit(bound);
      return c.key_limit;
    }
    return bound;
  }

  // Depth-first, nearer child first; `bound()` is the current pruning radius
  // (at least the k-th best so far, KBest's bound; or r), `scan(leaf)`
  // handles a leaf.
  template <class Bound, class Scan>
  void descend(int node, double total, Cursor& c, const Bound& bound, const Scan& scan) const {
    ++stats_.nodes_visited;
    const Node& n = nodes_[node];
    if (n.leaf != kNone) {
      scan(leaves_[n.leaf]);
      return;
    }
    if (tight_) {
      const double bl = box_key(c.q, n.left), br = box_key(c.q, n.right);
      const bool left_first = bl <= br;
      const double b1 = left_first ? bl : br, b2 = left_first ? br : bl;
      if (b1 > key_limit(c, bound())) return;
      descend(left_first ? n.left : n.right, b1, c, bound, scan);
      if (b2 > key_limit(c, bound())) return;
      descend(left_first ? n.right : n.left, b2, c, bound, scan);
      return;
    }
    const int dim = n.split_dim, a = kSingleAtom ? 0 : bounds_.atom_of(dim);
    const double s = n.split, x = c.q[dim];
    const AtomKind kind = kSingleL2 ? AtomKind::kEuclideanL2 : bounds_.kind(a);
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
      if (bounds_.beyond(far_total, bound())) return;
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
        sd.gap_plus =
            left ? kd_tree_detail::circle_gap(x, c.so2_lo[dim], s) : kd_tree_detail::circle_gap(x, s, c.so2_hi[dim]);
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
      if (bounds_.beyond(sd->total, bound())) return;  // sides are in increasing order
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
            if (d <= bound) {  // most candidates fail here, before KBest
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
  kd_tree_detail::AtomBounds bounds_;
  bool tight_ = false;  // bound with tight boxes, not split planes
  IdSet ids_;
  mutable Cursor cursor_;
  std::vector<double> insert_scratch_;
};

}  // namespace nncd
