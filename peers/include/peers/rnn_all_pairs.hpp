#pragma once
// All pairs answered the plain way, by one R-NN query per state on another
// index (as sPRM* does without an all-pairs structure): the baseline the
// random grid's all-pairs is measured against. Everything else forwards.

#include <memory>

#include "nncd/nn/index.hpp"

namespace nncd::bench {

class RnnAllPairs final : public NearestNeighbors {
 public:
  explicit RnnAllPairs(std::unique_ptr<NearestNeighbors> inner)
      : NearestNeighbors(inner->store()), inner_(std::move(inner)) {}

  std::string name() const override { return inner_->name() + "_rnn"; }
  void build(std::span<const Id> ids) override { inner_->build(ids); }
  void insert(Id id) override { inner_->insert(id); }
  void clear() override { inner_->clear(); }
  std::size_t size() const override { return inner_->size(); }
  void list(std::vector<Id>& out) const override { inner_->list(out); }
  std::optional<Neighbor> nearest(const double* q) const override { return inner_->nearest(q); }
  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    inner_->nearest_k(q, k, out);
  }
  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    const NnStats before = inner_->stats();
    inner_->within(q, r, out);
    const NnStats& after = inner_->stats();
    stats_.dist_evals += after.dist_evals - before.dist_evals;
    stats_.nodes_visited += after.nodes_visited - before.nodes_visited;
    stats_.reported += after.reported - before.reported;
  }
  // all_pairs_within: the base class's loop over within().

 private:
  std::unique_ptr<NearestNeighbors> inner_;
};

}  // namespace nncd::bench
