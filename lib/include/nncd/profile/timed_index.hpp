#pragma once
// An NN index that times and counts every query of the index it wraps.
//
//   nearest            -> Primitive::kNearest
//   nearest_k          -> Primitive::kKNearest
//   within             -> Primitive::kRNearest
//   all_pairs_within   -> Primitive::kAllPairs
//   build/insert/remove-> time into Primitive::kNearest (index upkeep is NN
//                         time, Profile's "nn"), counted in Profile::nn_upkeep,
//                         not in the nearest count (which stays "queries")
//   everything else    -> forwarded untimed (clear, size, list, name, ...)
//
// Answers are exactly the wrapped index's. The wrapped index's dist_evals
// growth during every timed call is added to Profile::dist_evals; stats()
// are the wrapped index's (mirrored after every call, so they read the same
// through a NearestNeighbors&). One virtual call more per query: the
// planners hold a NearestNeighbors& anyway. Both references must outlive
// this object.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "nncd/nn/index.hpp"
#include "nncd/profile/profiler.hpp"

namespace nncd {

class TimedIndex final : public NearestNeighbors {
 private:
  // Before the overrides: their deduced return types need these defined.
  template <class F>
  decltype(auto) timed(Primitive p, std::uint64_t calls, F&& body) const {
    // Records dist_evals on the way out (after the body, whatever it returns).
    struct Evals {
      const TimedIndex& self;
      std::uint64_t before;
      ~Evals() {
        self.profiler_.profile().dist_evals += self.inner_.stats().dist_evals - before;
        self.stats_ = self.inner_.stats();
      }
    } evals{*this, inner_.stats().dist_evals};
    return profiler_.time(p, calls, std::forward<F>(body));
  }

  template <class F>
  decltype(auto) upkeep(F&& body) {
    ++profiler_.profile().nn_upkeep;
    return timed(Primitive::kNearest, 0, std::forward<F>(body));
  }

 public:
  TimedIndex(NearestNeighbors& inner, Profiler& profiler)
      : NearestNeighbors(inner.store()), inner_(inner), profiler_(profiler) {
    stats_ = inner_.stats();
  }

  std::string name() const override { return inner_.name(); }
  bool exact() const override { return inner_.exact(); }
  bool supports(NnQuery q) const override { return inner_.supports(q); }

  void expect_radius(double r) override { inner_.expect_radius(r); }
  void build(std::span<const Id> ids) override {
    upkeep([&] { inner_.build(ids); });
  }
  void insert(Id id) override {
    upkeep([&] { inner_.insert(id); });
  }
  bool remove(Id id) override {
    return upkeep([&] { return inner_.remove(id); });
  }
  void clear() override {
    inner_.clear();
    stats_ = inner_.stats();
  }
  std::size_t size() const override { return inner_.size(); }

  std::optional<Neighbor> nearest(const double* q) const override {
    return timed(Primitive::kNearest, 1, [&] { return inner_.nearest(q); });
  }
  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    timed(Primitive::kKNearest, 1, [&] { inner_.nearest_k(q, k, out); });
  }
  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    timed(Primitive::kRNearest, 1, [&] { inner_.within(q, r, out); });
  }
  void all_pairs_within(double r, std::vector<NeighborPair>& out) const override {
    timed(Primitive::kAllPairs, 1, [&] { inner_.all_pairs_within(r, out); });
  }
  void list(std::vector<Id>& out) const override { inner_.list(out); }

  /// The wrapped index's counters.
  const NnStats& stats() const { return inner_.stats(); }
  void reset_stats() {
    inner_.reset_stats();
    stats_ = {};
  }

  NearestNeighbors& inner() const { return inner_; }
  Profiler& profiler() const { return profiler_; }

 private:
  NearestNeighbors& inner_;
  Profiler& profiler_;
};

}  // namespace nncd
