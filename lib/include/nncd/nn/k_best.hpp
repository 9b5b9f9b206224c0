#pragma once
// The k best neighbours seen so far, ties at the k-th distance keeping the
// smaller ids, as the oracle does. Two layouts, one behaviour:
//  * k <= kSortedMax (the planners' k_n, tens): a sorted array. A candidate
//    that beats the k-th is moved into place from the back, and finish()
//    has nothing left to do. A heap's pop-and-push and its final sort cost
//    more at these k: they were 40% of a kd-tree's k-NN in R^3 at
//    n = 10^5, k = 42 (docs/PERFORMANCE.md).
//  * larger k: a bounded max-heap under closer(), its top replaced by one
//    sift-down.

#include <algorithm>
#include <limits>
#include <vector>

#include "nncd/nn/neighbor.hpp"

namespace nncd {

class KBest {
 public:
  /// Above this k the heap: a sorted insert moves k / 2 neighbours.
  static constexpr std::size_t kSortedMax = 64;

  /// Reserves for at most a few thousand: k may be far more than the index
  /// holds (OMPL's RRTstar asks 2^(d+1) e (1 + 1/d) log n in R^d).
  explicit KBest(std::size_t k, std::vector<Neighbor>& storage) : k_(k), best_(storage), sorted_(k <= kSortedMax) {
    best_.clear();
    best_.reserve(std::min<std::size_t>(k, 4096));
  }

  bool full() const { return best_.size() == k_; }

  /// Distance a candidate must not exceed to matter: the current k-th best
  /// (infinite until k are held, and for k = 0). A candidate at exactly this distance may
  /// still enter with a smaller id, so searches prune only strictly beyond it.
  double bound() const { return k_ > 0 && full() ? worst().distance : std::numeric_limits<double>::infinity(); }

  /// Until k are held the candidates are only collected, and ordered once
  /// when the k-th arrives: a k above the index's size (every state
  /// wanted) then costs one sort in finish() and nothing per candidate.
  void offer(Id id, double distance) {
    const Neighbor n{id, distance};
    if (best_.size() < k_) {
      best_.push_back(n);
      if (full()) {
        if (sorted_)
          std::sort(best_.begin(), best_.end(), Closer{});
        else
          std::make_heap(best_.begin(), best_.end(), Closer{});
      }
      return;
    }
    if (k_ == 0 || !closer(n, worst())) return;
    if (sorted_)
      insert_sorted(n);
    else
      replace_top(n);
  }

  /// Puts the held neighbours in order in place (the storage passed in).
  void finish() {
    if (!full())
      std::sort(best_.begin(), best_.end(), Closer{});
    else if (!sorted_)
      std::sort_heap(best_.begin(), best_.end(), Closer{});
  }

 private:
  struct Closer {  // closer() as a type, so that the heap and sort calls inline it
    bool operator()(const Neighbor& a, const Neighbor& b) const { return closer(a, b); }
  };

  // Only called when full: the k-th best, the back of the sorted array or the
  // heap's top.
  const Neighbor& worst() const { return sorted_ ? best_.back() : best_.front(); }

  // n beats the back: it takes its place, moved forward past every neighbour
  // it is closer than.
  void insert_sorted(const Neighbor& n) {
    std::size_t i = best_.size() - 1;
    for (; i > 0 && closer(n, best_[i - 1]); --i) best_[i] = best_[i - 1];
    best_[i] = n;
  }

  // n beats the top: it replaces it and sinks to where its children are
  // both closer than it (std::pop_heap then push_heap would walk twice).
  void replace_top(const Neighbor& n) {
    const std::size_t size = best_.size();
    std::size_t i = 0;
    for (;;) {
      const std::size_t left = 2 * i + 1;
      if (left >= size) break;
      std::size_t child = left;
      if (left + 1 < size && closer(best_[left], best_[left + 1])) child = left + 1;
      if (!closer(n, best_[child])) break;
      best_[i] = best_[child];
      i = child;
    }
    best_[i] = n;
  }

  std::size_t k_;
  std::vector<Neighbor>& best_;
  bool sorted_;
};

}  // namespace nncd
