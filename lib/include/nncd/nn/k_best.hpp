#pragma once
// The k best neighbours seen so far: a bounded max-heap under closer(), so
// that ties at the k-th distance keep the smaller ids, as the oracle does.

#include <algorithm>
#include <limits>
#include <vector>

#include "nncd/nn/neighbor.hpp"

namespace nncd {

class KBest {
 public:
  /// Reserves for at most a few thousand: k may be far more than the index
  /// holds (OMPL's RRTstar asks 2^(d+1) e (1 + 1/d) log n in R^d).
  explicit KBest(std::size_t k, std::vector<Neighbor>& storage) : k_(k), heap_(storage) {
    heap_.clear();
    heap_.reserve(std::min<std::size_t>(k, 4096));
  }

  bool full() const { return heap_.size() == k_; }

  /// Distance a candidate must not exceed to matter: the current k-th best
  /// (infinite until k are held). A candidate at exactly this distance may
  /// still enter with a smaller id, so searches prune only strictly beyond it.
  double bound() const { return full() ? heap_.front().distance : std::numeric_limits<double>::infinity(); }

  /// Until k are held the candidates are only collected, and made a heap
  /// when the k-th arrives: a k above the index's size (every state
  /// wanted) then costs one sort in finish(), no heap operations.
  void offer(Id id, double distance) {
    const Neighbor n{id, distance};
    if (heap_.size() < k_) {
      heap_.push_back(n);
      if (full()) std::make_heap(heap_.begin(), heap_.end(), Closer{});
    } else if (k_ > 0 && Closer{}(n, heap_.front())) {
      std::pop_heap(heap_.begin(), heap_.end(), Closer{});
      heap_.back() = n;
      std::push_heap(heap_.begin(), heap_.end(), Closer{});
    }
  }

  /// Sorts the held neighbours in place (the storage passed in).
  void finish() {
    if (full())
      std::sort_heap(heap_.begin(), heap_.end(), Closer{});
    else
      std::sort(heap_.begin(), heap_.end(), Closer{});
  }

 private:
  struct Closer {  // closer() as a type, so that the heap and sort calls inline it
    bool operator()(const Neighbor& a, const Neighbor& b) const { return closer(a, b); }
  };
  std::size_t k_;
  std::vector<Neighbor>& heap_;
};

}  // namespace nncd
