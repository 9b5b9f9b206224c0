#pragma once
// The k best neighbours seen so far, ties at the k-th distance keeping the
// smaller ids, as the oracle does. Two layouts, one answer:
//  * k <= kSortedMax (the planners' k_n, tens): a sorted array. A candidate
//    that beats the k-th is moved into place from the back, and finish()
//    has nothing left to do. A heap's pop-and-push and its final sort cost
//    more at these k: they were 40% of a kd-tree's k-NN in R^3 at
//    n = 10^5, k = 42 (docs/PERFORMANCE.md).
//  * larger k (OMPL's RRTstar asks 2^(d+1) e (1 + 1/d) log n: a thousand
//    in R^4): candidates within the bound are appended unordered, and at 2k
//    cut back to the k best (std::nth_element under closer()), whose k-th
//    is then the bound; finish() cuts and sorts once. A candidate costs an
//    append, not a heap's sift-down through log k levels, and the answer
//    one sort, not a heap's. The bound lags the true k-th between cuts
//    (never below it), so a search prunes a little less, never wrongly.

#include <algorithm>
#include <limits>
#include <vector>

#include "nncd/nn/neighbor.hpp"
#include "nncd/nn/neighbor_sort.hpp"

namespace nncd {

class KBest {
 public:
  /// Above this k the cut layout: a sorted insert moves k / 2 neighbours.
  static constexpr std::size_t kSortedMax = 64;

  /// Reserves for at most a few thousand: k may be far more than the index
  /// holds (OMPL's RRTstar asks 2^(d+1) e (1 + 1/d) log n in R^d).
  explicit KBest(std::size_t k, std::vector<Neighbor>& storage) : k_(k), best_(storage), sorted_(k <= kSortedMax) {
    best_.clear();
    best_.reserve(std::min<std::size_t>(sorted_ ? k : 2 * k, 4096));
  }

  /// Distance a candidate must not exceed to matter: at least the k-th best
  /// so far (infinite until k are held, and for k = 0), exactly it in the
  /// sorted layout. A candidate at exactly this distance may still enter
  /// with a smaller id, so searches prune only strictly beyond it.
  double bound() const { return bound_; }

  /// Until k are held the candidates are only collected (when the k-th
  /// arrives, sorted in the sorted layout; their largest distance is the
  /// first bound in the cut layout): a k above the index's size (every
  /// state wanted) then costs one sort in finish() and nothing per candidate.
  void offer(Id id, double distance) {
    if (k_ == 0 || distance > bound_) return;
    const Neighbor n{id, distance};
    if (best_.size() < k_) {
      best_.push_back(n);
      if (best_.size() == k_) {
        if (sorted_) std::sort(best_.begin(), best_.end(), ClosestFirst{});
        bound_ =
            sorted_ ? best_.back().distance : std::max_element(best_.begin(), best_.end(), ClosestFirst{})->distance;
      }
      return;
    }
    if (!sorted_) {
      best_.push_back(n);
      if (best_.size() == 2 * k_) cut();
      return;
    }
    if (!closer(n, best_.back())) return;
    insert_sorted(n);
    bound_ = best_.back().distance;
  }

  /// Puts the k best in order in place (the storage passed in).
  void finish() {
    if (sorted_ && best_.size() == k_) return;
    if (best_.size() > k_) cut();
    sort_closest_first(best_);
  }

 private:
  // The cut layout's: keeps the k best of those held, the k-th last.
  void cut() {
    std::nth_element(best_.begin(), best_.begin() + std::ptrdiff_t(k_ - 1), best_.end(), ClosestFirst{});
    best_.resize(k_);
    bound_ = best_.back().distance;
  }

  // n beats the back of the full sorted array: it takes its place, moved
  // forward past every neighbour it is closer than.
  void insert_sorted(const Neighbor& n) {
    std::size_t i = best_.size() - 1;
    for (; i > 0 && closer(n, best_[i - 1]); --i) best_[i] = best_[i - 1];
    best_[i] = n;
  }

  std::size_t k_;
  std::vector<Neighbor>& best_;
  bool sorted_;
  double bound_ = std::numeric_limits<double>::infinity();
};

}  // namespace nncd
