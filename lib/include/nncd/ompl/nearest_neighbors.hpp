#pragma once
// nncd's NN backends inside any OMPL planner:
//
//   nncd::use_nncd_nearest_neighbors(*planner);              // NNCD_BACKEND or default_nn_backend()
//   nncd::use_nncd_nearest_neighbors(*planner, "gnat");      // a named backend
//
// OmplNearestNeighbors<T> is an ompl::NearestNeighbors<T>, so it is what
// planner->setNearestNeighbors<nncd::OmplNearestNeighbors>() installs. That
// call default-constructs it, knowing neither the space nor how to get a
// state from the planner's element T, so the constructor takes both from the
// OmplNnScope current on the thread, which use_nncd_nearest_neighbors() sets
// around the call (a user may set one too, around their own calls).
//
// nncd mode: the scope's SpaceInformation has an nncd equivalent
// (nncd_spec_of) and T yields a state: T itself (a State pointer), t->state
// (the Motion of RRT, RRT*, LBT-RRT, ...), t->getState() (FMT's), or the
// scope's accessor (use_nncd_nearest_neighbors() makes one from the
// roadmap's state map of PRM-like planners, whose T is a graph vertex).
// Each added element's values are copied into the adapter's own StateStore
// (one id each) and the nncd index, compiled for the typed space, answers
// with nncd's inlined distance. The planner's distance function is then not
// used for queries, but the first kVerifiedPairs adds compare it with the
// space's distance: a planner whose distance is not the space's (FMT* with a
// non-length objective) moves the adapter to fallback mode, with a warning.
//
// Fallback mode: no scope, a space nncd does not know (Dubins, a time
// dimension, a subclassed space), or a T with no state: OMPL's GNAT (its
// SqrtApprox on a non-metric space) over the planner's distance function, or
// the space's distance through the accessor when the planner sets none (PRM
// and LazyPRM in OMPL 1.5.2 set none on a structure they did not create).
//
// OMPL's contract: add, remove (false if absent), nearest (throws
// ompl::Exception when empty, as OMPL's structures do), nearestK / nearestR
// sorted nearest first (reportsSortedResults()), list, clear, size. Like
// OMPL's *NoThreadSafety structures, queries must not run concurrently
// (they count work and use scratch buffers). The planner owns the adapter;
// an accessor made from the planner refers to it.
//
// Backend names: the exact backends of nn_backend_names() that answer every
// query OMPL asks (ompl_backend_names()); an unknown name, from the setter
// or NNCD_BACKEND, is an InputError naming its source and the choices.

#include <algorithm>
#include <any>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

// The GNAT headers below use std::cout without including <iostream>: a block
// of its own ahead of them, so that sorting includes cannot move it after.
#include <iostream>

#include <ompl/base/SpaceInformation.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/datastructures/NearestNeighborsGNAT.h>
#include <ompl/datastructures/NearestNeighborsSqrtApprox.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>
#include <boost/property_map/property_map.hpp>

#include "nncd/core/error.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/ompl/nn_context.hpp"
#include "nncd/ompl/space.hpp"
#include "nncd/space/dispatch.hpp"

namespace nncd {

template <class T>
class OmplNearestNeighbors final : public ompl::NearestNeighbors<T> {
  using Base = ompl::NearestNeighbors<T>;
  using StateOf = std::function<const ompl::base::State*(const T&)>;

 public:
  /// Adds whose planner distance is compared with the space's.
  static constexpr int kVerifiedPairs = 8;

  /// From the current OmplNnScope (fallback mode outside every scope).
  OmplNearestNeighbors() : OmplNearestNeighbors(OmplNnScope::current()) {}

  explicit OmplNearestNeighbors(const OmplNnContext* context) {
    std::string why;
    if (context == nullptr) {
      why = "constructed outside an nncd::OmplNnScope (use nncd::use_nncd_nearest_neighbors)";
    } else {
      si_ = context->si;
      state_of_ = ompl_state_of<T>(context);
      backend_ = detail::ompl_backend_of(context->backend);
      std::optional<SpaceSpec> spec;
      if (si_) spec = nncd_spec_of(*si_->getStateSpace());
      if (!si_)
        why = "no SpaceInformation in the scope";
      else if (!spec)
        why = "nncd has no equivalent of the space " + si_->getStateSpace()->getName();
      else if (!state_of_)
        why = "no way to get a state from the planner's element type";
      else
        start_nncd(*spec);
    }
    if (!index_) fall_back(why, context != nullptr);
  }
  // The fallback's distance function refers to this object.
  OmplNearestNeighbors(const OmplNearestNeighbors&) = delete;
  OmplNearestNeighbors& operator=(const OmplNearestNeighbors&) = delete;

  /// The nncd backend answering, or "ompl_gnat" / "ompl_sqrt_approx".
  const std::string& backend() const { return backend_; }
  bool uses_nncd() const { return index_ != nullptr; }
  /// Distance evaluations so far (nncd's index, or the fallback's calls).
  std::uint64_t distance_evaluations() const { return index_ ? index_->stats().dist_evals : fallback_evals_; }

  void setDistanceFunction(const typename Base::DistanceFunction& distance) override {
    Base::setDistanceFunction(distance);
    if (fallback_) set_fallback_distance();
  }

  bool reportsSortedResults() const override { return true; }

  void clear() override {
    if (fallback_) return fallback_->clear();
    index_->clear();
    store_->clear();
    elements_.clear();
    alive_.clear();
    ids_.clear();
  }

  std::size_t size() const override { return fallback_ ? fallback_->size() : ids_.size(); }

  void add(const T& element) override {
    if (fallback_) return fallback_->add(element);
    verify(element);
    if (fallback_) return fallback_->add(element);
    index_->insert(store(element));
  }

  void add(const std::vector<T>& elements) override {
    if (fallback_) return fallback_->add(elements);
    for (const T& e : elements) add(e);
  }

  bool remove(const T& element) override {
    if (fallback_) return fallback_->remove(element);
    const auto it = ids_.find(element);
    if (it == ids_.end()) return false;
    const Id id = it->second;
    ids_.erase(it);
    index_->remove(id);
    alive_[id] = false;
    if (elements_.size() > 1024 && elements_.size() > 2 * ids_.size()) compact();
    return true;
  }

  T nearest(const T& query) const override {
    if (fallback_) return fallback_->nearest(query);
    const std::optional<Neighbor> n = index_->nearest(values(query));
    if (!n) throw ompl::Exception("No elements found in nearest neighbors data structure");
    return elements_[n->id];
  }

  void nearestK(const T& query, std::size_t k, std::vector<T>& out) const override {
    if (fallback_) return fallback_->nearestK(query, k, out);
    out.clear();
    if (k == 0 || ids_.empty()) return;
    index_->nearest_k(values(query), k, found_);
    to_elements(out);
  }

  void nearestR(const T& query, double radius, std::vector<T>& out) const override {
    if (fallback_) return fallback_->nearestR(query, radius, out);
    out.clear();
    if (radius < 0.0 || ids_.empty()) return;
    index_->within(values(query), radius, found_);
    to_elements(out);
  }

  void list(std::vector<T>& out) const override {
    if (fallback_) return fallback_->list(out);
    out.clear();
    for (Id id = 0; id < elements_.size(); ++id)
      if (alive_[id]) out.push_back(elements_[id]);
  }

 private:
  void start_nncd(const SpaceSpec& spec) {
    with_space(spec, [&](const auto& space) {
      store_ = std::make_unique<StateStore>(space.state_size());
      index_ = make_index(backend_, space, *store_);
    });
    query_.resize(static_cast<std::size_t>(store_->state_size()));
  }

  void fall_back(const std::string& why, bool asked_for_nncd) {
    const bool metric = !si_ || si_->getStateSpace()->isMetricSpace();
    if (metric)
      fallback_ = std::make_unique<ompl::NearestNeighborsGNAT<T>>();
    else
      fallback_ = std::make_unique<ompl::NearestNeighborsSqrtApprox<T>>();
    backend_ = metric ? "ompl_gnat" : "ompl_sqrt_approx";
    if (asked_for_nncd)
      OMPL_WARN("nncd::OmplNearestNeighbors: %s; using OMPL's %s", why.c_str(), backend_.c_str());
    else
      OMPL_INFORM("nncd::OmplNearestNeighbors: %s; using OMPL's %s", why.c_str(), backend_.c_str());
    set_fallback_distance();
  }

  void set_fallback_distance() {
    typename Base::DistanceFunction distance = Base::distFun_;
    if (!distance) distance = ompl_space_distance<T>(si_, state_of_);
    if (!distance) return;  // queries before the planner sets one fail as OMPL's would
    fallback_->setDistanceFunction([this, distance](const T& a, const T& b) {
      ++fallback_evals_;
      return distance(a, b);
    });
  }

  // The planner's distance must be the space's, which nncd's reproduces.
  void verify(const T& element) {
    if (verified_ >= kVerifiedPairs || !Base::distFun_ || ids_.empty()) return;
    ++verified_;
    const T& other = elements_[first_alive()];
    const double planner = Base::distFun_(element, other);
    const double space = si_->distance(state_of_(element), state_of_(other));
    if (std::abs(planner - space) <= 1e-9 * (1.0 + std::abs(space))) return;
    std::vector<T> all;
    list(all);
    fallback_evals_ = index_->stats().dist_evals;  // distance_evaluations() keeps counting up
    index_.reset();
    store_.reset();
    fall_back("the planner's distance function is not the state space's distance", true);
    fallback_->add(all);
  }

  Id first_alive() const {
    Id id = 0;
    while (!alive_[id]) ++id;
    return id;
  }

  // Copies the element's values into the store; its new id.
  Id store(const T& element) {
    const Id id = store_->add(values(element));
    elements_.push_back(element);
    alive_.push_back(true);
    ids_.emplace(element, id);
    return id;
  }

  // The element's values in nncd's layout (query_, valid until the next call).
  const double* values(const T& element) const {
    const ompl::base::State* state = state_of_(element);
    const ompl::base::StateSpace& space = *si_->getStateSpace();
    if (locations_.empty()) locations_ = space.getValueLocations();  // filled by the space's setup()
    if (locations_.size() == query_.size()) {
      for (std::size_t i = 0; i < query_.size(); ++i)
        query_[i] = *space.getValueAddressAtLocation(state, locations_[i]);
    } else {
      copy_from_ompl(space, state, static_cast<int>(query_.size()), query_.data());
    }
    return query_.data();
  }

  void to_elements(std::vector<T>& out) const {
    out.reserve(found_.size());
    for (const Neighbor& n : found_) out.push_back(elements_[n.id]);
  }

  // Drops the removed states from the store and rebuilds the index on the
  // live ones (a planner that prunes would otherwise grow it without bound).
  void compact() {
    std::vector<T> live;
    list(live);
    clear();
    for (const T& e : live) store(e);
    std::vector<Id> ids(ids_.size());
    for (Id id = 0; id < ids.size(); ++id) ids[id] = id;
    index_->build(ids);
  }

  ompl::base::SpaceInformationPtr si_;
  StateOf state_of_;
  std::string backend_;
  // nncd mode
  std::unique_ptr<StateStore> store_;
  std::unique_ptr<NearestNeighbors> index_;
  std::vector<T> elements_;             // by id
  std::vector<bool> alive_;             // by id
  std::unordered_multimap<T, Id> ids_;  // the live elements (size() of them)
  int verified_ = 0;
  mutable std::vector<double> query_;
  mutable std::vector<ompl::base::StateSpace::ValueLocation> locations_;
  mutable std::vector<Neighbor> found_;
  // fallback mode
  std::unique_ptr<ompl::NearestNeighbors<T>> fallback_;
  std::uint64_t fallback_evals_ = 0;
};

namespace detail {

// Reaches a planner's protected members by name (a derived class may name
// them; the pointers to members it returns are then usable anywhere).
template <class P>
struct PlannerAccess : P {
  static constexpr bool kHasStateMap = requires { &PlannerAccess::stateProperty_; };
  static constexpr bool kHasNn = requires { &PlannerAccess::nn_; };
  static auto state_map() { return &PlannerAccess::stateProperty_; }
  static auto nn() { return &PlannerAccess::nn_; }
};

template <class P>
constexpr bool has_state_map() {
  if constexpr (std::is_final_v<P>)
    return false;
  else
    return PlannerAccess<P>::kHasStateMap;
}

}  // namespace detail

/// The context for `planner`'s NN structures: its SpaceInformation, the
/// backend, and for roadmap planners (PRM, PRM*, LazyPRM, LazyPRM*) the
/// vertex -> state accessor.
template <class P>
OmplNnContext ompl_nn_context(P& planner, std::string backend = {}) {
  OmplNnContext context{planner.getSpaceInformation(), std::move(backend), {}};
  if constexpr (detail::has_state_map<P>()) {
    const auto map = detail::PlannerAccess<P>::state_map();
    using Vertex = typename boost::property_traits<std::remove_cvref_t<decltype(planner.*map)>>::key_type;
    context.state_of = std::function<const ompl::base::State*(const Vertex&)>(
        [p = &planner, map](const Vertex& v) -> const ompl::base::State* { return (p->*map)[v]; });
  }
  return context;
}

/// One line: `planner` now uses nncd's `backend` (empty: NNCD_BACKEND, else
/// default_nn_backend()) for its NN structure. Clears the planner, as its
/// setNearestNeighbors<>() does.
template <class P>
void use_nncd_nearest_neighbors(P& planner, std::string backend = {}) {
  OmplNnScope scope(ompl_nn_context(planner, std::move(backend)));
  planner.template setNearestNeighbors<OmplNearestNeighbors>();
}

}  // namespace nncd
