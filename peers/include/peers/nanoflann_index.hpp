#pragma once
// nanoflann 1.4 on R^d (L2), the lean kd-tree peer: KDTreeSingleIndexAdaptor
// for batch builds (leaf size 10, its default) and the logarithmic
// KDTreeSingleIndexDynamicAdaptor for one-at-a-time inserts. nanoflann works
// in squared distances; to give the same answers as nncd (true distances,
// sorted by distance then id), the wrapper takes square roots of the
// reported results and sorts them.

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "nncd/nn/index.hpp"

namespace nncd::peers {

class NanoflannIndex final : public NearestNeighbors {
 public:
  NanoflannIndex(int dim, const StateStore& store) : NearestNeighbors(store), dim_(dim), adaptor_{this} {}

  std::string name() const override { return "nanoflann"; }
  bool supports(NnQuery q) const override { return q != NnQuery::kRemove; }

  void build(std::span<const Id> ids) override {
    clear();
    ids_.assign(ids.begin(), ids.end());
    static_tree_ = std::make_unique<StaticTree>(dim_, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    static_tree_->buildIndex();
  }
  void insert(Id id) override {
    if (static_tree_) throw std::logic_error("nanoflann peer: insert after build is not supported");
    if (!dynamic_tree_)
      dynamic_tree_ = std::make_unique<DynamicTree>(dim_, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    ids_.push_back(id);
    dynamic_tree_->addPoints(ids_.size() - 1, ids_.size() - 1);
  }
  void clear() override {
    static_tree_.reset();
    dynamic_tree_.reset();
    ids_.clear();
  }
  std::size_t size() const override { return ids_.size(); }
  void list(std::vector<Id>& out) const override { out = ids_; }

  std::optional<Neighbor> nearest(const double* q) const override {
    std::vector<Neighbor> out;
    nearest_k(q, 1, out);
    if (out.empty()) return std::nullopt;
    return out.front();
  }
  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    out.clear();
    k = std::min(k, ids_.size());
    if (k == 0) return;
    index_.resize(k);
    sq_.resize(k);
    nanoflann::KNNResultSet<double, std::size_t> result(k);
    result.init(index_.data(), sq_.data());
    find(result, q);
    for (std::size_t i = 0; i < result.size(); ++i) out.push_back({ids_[index_[i]], std::sqrt(sq_[i])});
    std::sort(out.begin(), out.end(), closer);
    stats_.reported += out.size();
  }
  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    out.clear();
    if (ids_.empty()) return;
    matches_.clear();
    nanoflann::RadiusResultSet<double, std::size_t> result(r * r, matches_);
    find(result, q);
    for (const auto& [i, sq] : matches_) out.push_back({ids_[i], std::sqrt(sq)});
    std::sort(out.begin(), out.end(), closer);
    stats_.reported += out.size();
  }

 private:
  struct Adaptor {
    const NanoflannIndex* self;
    std::size_t kdtree_get_point_count() const { return self->ids_.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return self->store()[self->ids_[i]][d]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Metric = nanoflann::L2_Simple_Adaptor<double, Adaptor>;
  using StaticTree = nanoflann::KDTreeSingleIndexAdaptor<Metric, Adaptor, -1, std::size_t>;
  using DynamicTree = nanoflann::KDTreeSingleIndexDynamicAdaptor<Metric, Adaptor, -1, std::size_t>;

  template <class Result>
  void find(Result& result, const double* q) const {
    if (static_tree_)
      static_tree_->findNeighbors(result, q, nanoflann::SearchParams(32, 0.0f, false));
    else
      dynamic_tree_->findNeighbors(result, q, nanoflann::SearchParams(32, 0.0f, false));
  }

  int dim_;
  Adaptor adaptor_;
  std::vector<Id> ids_;
  std::unique_ptr<StaticTree> static_tree_;
  std::unique_ptr<DynamicTree> dynamic_tree_;
  mutable std::vector<std::size_t> index_;
  mutable std::vector<double> sq_;
  mutable std::vector<std::pair<std::size_t, double>> matches_;
};

}  // namespace nncd::peers
