#pragma once
// The peer OMPL users run today: ompl::NearestNeighborsGNATNoThreadSafety with
// OMPL's default parameters, fed a std::function distance that calls the
// OMPL state space's virtual distance, exactly as OMPL's planners set it up
// (nn_->setDistanceFunction([this](a, b) { return distanceFunction(a, b); })).
// Wrapped in nncd's interface so one benchmark body runs every backend; the
// wrapper converts each query to an OMPL state (a few stores, outside the
// search) and reports distances with nncd's distance for the results only.

// The OMPL header below uses std::cout without including <iostream>: a block
// of its own ahead of them, so that sorting includes cannot move it after.
#include <iostream>

#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include "nncd/nn/index.hpp"
#include "nncd/ompl/space.hpp"
#include "nncd/space/spec.hpp"

namespace nncd::peers {

template <Space S>
class OmplGnatIndex final : public NearestNeighbors {
 public:
  OmplGnatIndex(S space, const StateStore& store, const SpaceSpec& spec)
      : NearestNeighbors(store), space_(std::move(space)), ompl_space_(make_ompl_space(spec)) {
    gnat_.setDistanceFunction([this](const Point* a, const Point* b) {
      ++stats_.dist_evals;
      return ompl_space_->distance(a->state, b->state);
    });
    query_.state = ompl_space_->allocState();
  }
  ~OmplGnatIndex() override {
    clear();
    ompl_space_->freeState(query_.state);
  }

  std::string name() const override { return "ompl_gnat"; }

  void build(std::span<const Id> ids) override {
    clear();
    std::vector<const Point*> batch;
    for (Id id : ids) batch.push_back(make_point(id));
    gnat_.add(batch);
  }
  void insert(Id id) override { gnat_.add(make_point(id)); }
  bool remove(Id id) override {
    if (id >= points_.size() || !points_[id]) return false;
    const bool removed = gnat_.remove(points_[id].get());
    return removed;
  }
  void clear() override {
    gnat_.clear();
    for (auto& p : points_)
      if (p) ompl_space_->freeState(p->state);
    points_.clear();
  }
  std::size_t size() const override { return gnat_.size(); }
  void list(std::vector<Id>& out) const override {
    std::vector<const Point*> all;
    gnat_.list(all);
    out.clear();
    for (const Point* p : all) out.push_back(p->id);
  }

  std::optional<Neighbor> nearest(const double* q) const override {
    if (gnat_.size() == 0) return std::nullopt;
    set_query(q);
    const Point* p = gnat_.nearest(&query_);
    ++stats_.reported;
    return Neighbor{p->id, space_.distance(q, store()[p->id])};
  }
  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    set_query(q);
    gnat_.nearestK(&query_, k, found_);
    convert(q, out);
  }
  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    set_query(q);
    gnat_.nearestR(&query_, r, found_);
    convert(q, out);
  }

 private:
  struct Point {
    ompl::base::State* state = nullptr;
    Id id = 0;
  };

  const Point* make_point(Id id) {
    if (id >= points_.size()) points_.resize(id + 1);
    points_[id] = std::make_unique<Point>(Point{ompl_space_->allocState(), id});
    copy_to_ompl(*ompl_space_, store()[id], points_[id]->state);
    return points_[id].get();
  }
  void set_query(const double* q) const { copy_to_ompl(*ompl_space_, q, query_.state); }
  void convert(const double* q, std::vector<Neighbor>& out) const {
    out.clear();
    for (const Point* p : found_) out.push_back({p->id, space_.distance(q, store()[p->id])});
    stats_.reported += out.size();
  }

  S space_;
  ompl::base::StateSpacePtr ompl_space_;
  mutable ompl::NearestNeighborsGNATNoThreadSafety<const Point*> gnat_;
  std::vector<std::unique_ptr<Point>> points_;
  mutable Point query_;
  mutable std::vector<const Point*> found_;
};

}  // namespace nncd::peers
