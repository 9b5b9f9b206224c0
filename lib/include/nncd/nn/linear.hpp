#pragma once
// The linear-scan backend: every query computes every distance. It is the
// oracle every other backend is tested against, so it is kept obviously
// right rather than fast.

#include <algorithm>
#include <span>

#include "nncd/nn/index.hpp"
#include "nncd/nn/k_best.hpp"
#include "nncd/nn/neighbor_sort.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

template <Space S>
class LinearIndex final : public NearestNeighbors {
 public:
  LinearIndex(S space, const StateStore& store) : NearestNeighbors(store), space_(std::move(space)) {}

  std::string name() const override { return "linear"; }

  void build(std::span<const Id> ids) override {
    clear();
    for (Id id : ids) insert(id);
  }
  void insert(Id id) override {
    if (id >= position_.size()) position_.resize(id + 1, kAbsent);
    if (position_[id] != kAbsent) return;  // already indexed
    position_[id] = ids_.size();
    ids_.push_back(id);
  }
  bool remove(Id id) override {
    if (id >= position_.size() || position_[id] == kAbsent) return false;
    const std::size_t at = position_[id];
    ids_[at] = ids_.back();
    position_[ids_[at]] = at;
    ids_.pop_back();
    position_[id] = kAbsent;
    return true;
  }
  void clear() override {
    ids_.clear();
    position_.clear();
  }
  std::size_t size() const override { return ids_.size(); }
  void list(std::vector<Id>& out) const override { out = ids_; }

  // The scans are never inlined: auto's plain scan (nn/auto_index.hpp) then
  // runs this very code, not a copy compiled into its own queries, which
  // was 1-2% slower than `linear` on SE(2)^8 (docs/PERFORMANCE.md).
  [[gnu::noinline]] std::optional<Neighbor> nearest(const double* q) const override {
    std::optional<Neighbor> best;
    for (Id id : ids_) {
      const Neighbor n{id, space_.distance(q, store()[id])};
      if (!best || closer(n, *best)) best = n;
    }
    stats_.dist_evals += ids_.size();
    stats_.reported += best.has_value();
    return best;
  }

  [[gnu::noinline]] void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    KBest best(k, out);
    if (k > 0)
      for (Id id : ids_) best.offer(id, space_.distance(q, store()[id]));
    best.finish();
    stats_.dist_evals += k > 0 ? ids_.size() : 0;
    stats_.reported += out.size();
  }

  [[gnu::noinline]] void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    out.clear();
    for (Id id : ids_) {
      const double d = space_.distance(q, store()[id]);
      if (d <= r) out.push_back({id, d});
    }
    sort_closest_first(out);
    stats_.dist_evals += ids_.size();
    stats_.reported += out.size();
  }

  void all_pairs_within(double r, std::vector<NeighborPair>& out) const override {
    out.clear();
    for (std::size_t a = 0; a < ids_.size(); ++a)
      for (std::size_t b = a + 1; b < ids_.size(); ++b) {
        const double d = space_.distance(store()[ids_[a]], store()[ids_[b]]);
        if (d <= r) out.push_back({std::min(ids_[a], ids_[b]), std::max(ids_[a], ids_[b]), d});
      }
    std::sort(out.begin(), out.end(), pair_before);
    stats_.dist_evals += ids_.size() * (ids_.size() - (ids_.empty() ? 0 : 1)) / 2;
    stats_.reported += out.size();
  }

  const S& space() const { return space_; }
  /// The indexed ids, in scan order.
  std::span<const Id> ids() const { return ids_; }
  /// Where `id` is in ids(), or ids().size() when it is not indexed. remove()
  /// moves the last id into the removed one's place.
  std::size_t slot_of(Id id) const {
    return id < position_.size() && position_[id] != kAbsent ? position_[id] : ids_.size();
  }

 private:
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);
  S space_;
  std::vector<Id> ids_;
  std::vector<std::size_t> position_;  // by id: index in ids_, or kAbsent
};

}  // namespace nncd
