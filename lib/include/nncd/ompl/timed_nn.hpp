#pragma once
// An OMPL NN structure timed and counted by TimedIndex's rules (part of
// ompl/profile.hpp, which installs it into a planner): add/remove are NN
// upkeep (time into kNearest, Profile::nn_upkeep), nearest -> kNearest,
// nearestK -> kKNearest, nearestR -> kRNearest, and each distance
// evaluation -> dist_evals (nncd's index counts its own; an OMPL
// structure's distance function is wrapped to count).

#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <ompl/datastructures/NearestNeighbors.h>

#include "nncd/core/type_name.hpp"
#include "nncd/ompl/nearest_neighbors.hpp"
#include "nncd/profile/profiler.hpp"

namespace nncd {

/// Where the TimedOmplNn of one profiled run report (shared with them, so
/// that a decorator outliving the run finds profiler == nullptr and times
/// nothing). The counts are atomic: termination conditions read them.
struct OmplNnTiming {
  Profiler* profiler = nullptr;
  std::atomic<std::size_t> adds{0}, removes{0}, structures{0};
  /// The first structure's backend: nncd's name, or OMPL's class (for the
  /// run record); set on the planner's thread when it is constructed.
  std::string backend;
};

/// What TimedOmplNn constructed on this thread wrap (scopes nest).
class OmplProfileScope {
 public:
  /// inner: a std::shared_ptr<ompl::NearestNeighbors<T>> to wrap, taken by
  /// the first TimedOmplNn<T> constructed; the others (and every one when
  /// inner is empty) wrap a new GNATNoThreadSafety, OMPL's default for a
  /// single-threaded planner on a metric space.
  /// context: where a structure with no distance function gets one (the
  /// space's distance on the elements' states; PRM and LazyPRM set none
  /// on a structure they did not create).
  OmplProfileScope(std::shared_ptr<OmplNnTiming> timing, std::any inner = {}, OmplNnContext context = {})
      : timing_(std::move(timing)), inner_(std::move(inner)), context_(std::move(context)), outer_(current_) {
    current_ = this;
  }
  ~OmplProfileScope() { current_ = outer_; }
  OmplProfileScope(const OmplProfileScope&) = delete;
  OmplProfileScope& operator=(const OmplProfileScope&) = delete;

  static OmplProfileScope& current() {
    if (current_ == nullptr) throw std::logic_error("nncd::TimedOmplNn: constructed outside an OmplProfileScope");
    return *current_;
  }

  const std::shared_ptr<OmplNnTiming>& timing() const { return timing_; }

  template <class T>
  std::shared_ptr<ompl::NearestNeighbors<T>> take_inner() {
    using Ptr = std::shared_ptr<ompl::NearestNeighbors<T>>;
    if (auto* inner = std::any_cast<Ptr>(&inner_); inner != nullptr && *inner) {
      Ptr out = std::move(*inner);
      inner_.reset();
      return out;
    }
    return std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<T>>();
  }

  /// The space's distance between the states of two T (empty if unknown).
  template <class T>
  typename ompl::NearestNeighbors<T>::DistanceFunction space_distance() const {
    return ompl_space_distance<T>(context_.si, ompl_state_of<T>(&context_));
  }

 private:
  std::shared_ptr<OmplNnTiming> timing_;
  std::any inner_;
  OmplNnContext context_;
  OmplProfileScope* outer_;
  static inline thread_local OmplProfileScope* current_ = nullptr;
};

/// An OMPL NN structure, timed and counted by TimedIndex's rules.
template <class T>
class TimedOmplNn final : public ompl::NearestNeighbors<T> {
  using Base = ompl::NearestNeighbors<T>;

 public:
  TimedOmplNn() : TimedOmplNn(OmplProfileScope::current()) {}
  explicit TimedOmplNn(OmplProfileScope& scope)
      : timing_(scope.timing()),
        inner_(scope.take_inner<T>()),
        nncd_(dynamic_cast<const OmplNearestNeighbors<T>*>(inner_.get())) {
    if (timing_->structures++ == 0)
      timing_->backend = nncd_ != nullptr ? nncd_->backend() : class_name(typeid(*inner_));
    if (nncd_) return;  // counts its own evaluations, needs no distance function
    typename Base::DistanceFunction distance = inner_->getDistanceFunction();
    if (!distance) distance = scope.space_distance<T>();
    if (distance) count_evals(distance);
  }

  void setDistanceFunction(const typename Base::DistanceFunction& distance) override {
    Base::setDistanceFunction(distance);
    if (nncd_)
      inner_->setDistanceFunction(distance);
    else
      count_evals(distance);
  }

  bool reportsSortedResults() const override { return inner_->reportsSortedResults(); }
  void clear() override { inner_->clear(); }
  std::size_t size() const override { return inner_->size(); }
  void list(std::vector<T>& out) const override { inner_->list(out); }

  void add(const T& point) override {
    upkeep([&] { inner_->add(point); });
    timing_->adds.fetch_add(1, std::memory_order_relaxed);
  }
  void add(const std::vector<T>& points) override {
    upkeep([&] { inner_->add(points); });
    timing_->adds.fetch_add(points.size(), std::memory_order_relaxed);
  }
  bool remove(const T& point) override {
    const bool removed = upkeep([&] { return inner_->remove(point); });
    if (removed) timing_->removes.fetch_add(1, std::memory_order_relaxed);
    return removed;
  }

  T nearest(const T& q) const override {
    return timed(Primitive::kNearest, 1, [&] { return inner_->nearest(q); });
  }
  void nearestK(const T& q, std::size_t k, std::vector<T>& out) const override {
    timed(Primitive::kKNearest, 1, [&] { inner_->nearestK(q, k, out); });
  }
  void nearestR(const T& q, double r, std::vector<T>& out) const override {
    timed(Primitive::kRNearest, 1, [&] { inner_->nearestR(q, r, out); });
  }

  const std::shared_ptr<ompl::NearestNeighbors<T>>& inner() const { return inner_; }

 private:
  template <class F>
  decltype(auto) timed(Primitive p, std::uint64_t calls, F&& body) const {
    Profiler* profiler = timing_->profiler;
    if (profiler == nullptr) return body();
    // nncd's index counts its own evaluations: take the growth (TimedIndex's way).
    struct Evals {
      const OmplNearestNeighbors<T>* nncd;
      Profile& profile;
      std::uint64_t before;
      ~Evals() {
        if (nncd) profile.dist_evals += nncd->distance_evaluations() - before;
      }
    } evals{nncd_, profiler->profile(), nncd_ ? nncd_->distance_evaluations() : 0};
    return profiler->time(p, calls, std::forward<F>(body));
  }

  template <class F>
  decltype(auto) upkeep(F&& body) {
    if (Profiler* profiler = timing_->profiler) ++profiler->profile().nn_upkeep;
    return timed(Primitive::kNearest, 0, std::forward<F>(body));
  }

  void count_evals(const typename Base::DistanceFunction& distance) {
    inner_->setDistanceFunction([timing = timing_, distance](const T& a, const T& b) {
      if (Profiler* profiler = timing->profiler) ++profiler->profile().dist_evals;
      return distance(a, b);
    });
  }

  std::shared_ptr<OmplNnTiming> timing_;
  std::shared_ptr<ompl::NearestNeighbors<T>> inner_;
  const OmplNearestNeighbors<T>* nncd_;  // inner_ when it is nncd's adapter
};

}  // namespace nncd
