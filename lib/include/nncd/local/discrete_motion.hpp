#pragma once
// LP, the local planner: a motion a -> b is valid when every state checked
// along it is. States are checked at a spacing of STEP (an absolute length
// of C-space distance) or of a resolution (OMPL's longest-valid-segment
// fraction, default 0.01), in the order of OMPL's DiscreteMotionValidator:
// `a` is assumed valid, `b` is checked first, then the interior states i/n
// by bisection (the middle of the whole, then the middles of the halves,
// breadth first), stopping at the first invalid one.
//
// n is OMPL's validSegmentCount. Under a resolution f, OMPL's compound
// spaces (SE(2), SE(3), their products) take the largest count of their
// components, each its own distance over f times its own extent; so does
// this, over the space's atoms. A rotation is then checked every f x pi/2
// (SO(3)) or f x pi (SO(2)) whatever the size of the workspace, where one
// count from the weighted sum would let a turn of the robot go unchecked
// in a large world (docs/DESIGN.md, "Local planner").
// Every CD call made here is counted as CD inside LP; the caller may label
// motions (RRT*'s LP-A on extension, LP-B on rewiring) to count them apart.
//
// With a MotionSweep the check is sound for the continuous motion: each
// checked state gets the margin that covers what the robots sweep around it
// on this motion (local/motion_sweep.hpp), set on the checker per state, and
// the checker's own margin is back in place after the motion. The same
// states are checked in the same order; only their margins differ.

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include "nncd/local/motion_sweep.hpp"
#include "nncd/space/compound.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

/// How far apart the checked states of a motion may be.
struct MotionSpacing {
  enum class Mode { kResolution, kStep };
  Mode mode = Mode::kResolution;
  double value = 0.01;

  static MotionSpacing resolution(double fraction_of_extent) { return {Mode::kResolution, fraction_of_extent}; }
  static MotionSpacing step(double length) { return {Mode::kStep, length}; }

  /// The longest segment between checked states in a space of this extent.
  double segment_length(double extent) const { return mode == Mode::kStep ? value : value * extent; }
};

/// Who asked for a motion (RRT*: extension is LP-A, rewiring LP-B).
enum class MotionLabel : int { kPlain = 0, kA = 1, kB = 2 };

struct MotionStats {
  std::array<std::uint64_t, 3> motions{};   // valid_motion() calls, by label
  std::array<std::uint64_t, 3> invalid{};   // ... that answered false
  std::array<std::uint64_t, 3> cd_calls{};  // CD calls inside LP, by label
  double largest_margin = 0.0;              // the largest sweep margin a check had (0: no sweep)

  std::uint64_t total_motions() const { return motions[0] + motions[1] + motions[2]; }
  std::uint64_t total_cd_calls() const { return cd_calls[0] + cd_calls[1] + cd_calls[2]; }
};

/// A checker that may take per-robot margins (collision/checker.hpp).
template <class C>
concept MarginSettable = requires(C& c, const double* m) {
  { c.takes_robot_margins() } -> std::convertible_to<bool>;
  c.set_robot_margins(m);
};

/// C is any checker with bool valid(const double*) (a concrete final
/// checker type inlines; Checker& works too); a sweep needs one that
/// takes per-robot margins.
template <Space S, class C>
class DiscreteMotionValidator {
 public:
  /// `sweep` (may be null: no margins) is copied.
  DiscreteMotionValidator(const S& space, C& checker, MotionSpacing spacing, const MotionSweep* sweep = nullptr)
      : space_(space),
        checker_(checker),
        segment_(spacing.segment_length(space.extent())),
        scratch_(static_cast<std::size_t>(space.state_size())) {
    if (!(segment_ > 0.0) || !std::isfinite(segment_))
      throw std::invalid_argument("DiscreteMotionValidator: the spacing must be a positive length");
    if (sweep) {
      bool takes = false;
      if constexpr (MarginSettable<C>) takes = checker.takes_robot_margins();
      if (!takes)
        throw std::invalid_argument(
            "DiscreteMotionValidator: the checker takes no per-robot margins, "
            "which a sweep needs");
      margins_.emplace(*sweep);
    }
    std::vector<Atom> atoms = space.atoms();
    if (spacing.mode == MotionSpacing::Mode::kResolution && atoms.size() > 1) {
      for (const Atom& atom : atoms) atom_segments_.push_back(1.0 / (spacing.value * atom.extent()));
      atoms_.emplace(std::move(atoms));
    }
  }

  /// The longest segment in C-space distance: STEP, or f times the extent
  /// (the whole rule in a space of one atom; in one of several, each atom
  /// has its own, f times its extent).
  double segment_length() const { return segment_; }

  /// OMPL's validSegmentCount: ceil(distance / segment length), or under a
  /// resolution in a space of several atoms the largest such count of its
  /// atoms; 0 when a == b.
  int segment_count(const double* a, const double* b) const {
    double n = 0.0;
    if (atoms_) {
      for (std::size_t i = 0; i < atom_segments_.size(); ++i)
        n = std::max(n, std::ceil(atoms_->atom_distance(i, a, b) * atom_segments_[i]));
    } else {
      n = std::ceil(space_.distance(a, b) / segment_);
    }
    if (!(n < 1e9)) throw std::invalid_argument("DiscreteMotionValidator: motion needs too many checks");
    return static_cast<int>(n);
  }

  /// Whether a -> b is valid, assuming `a` is.
  bool valid_motion(const double* a, const double* b, MotionLabel label = MotionLabel::kPlain) {
    const auto l = static_cast<std::size_t>(label);
    ++stats_.motions[l];
    const int n = segment_count(a, b);
    if (margins_) margins_->begin(a, b, n);
    bool ok = check(b, l, MotionMargins::end_factor(n));
    if (ok && n >= 2) {
      // Breadth-first bisection of [1, n - 1]; the queue is reused, so it
      // allocates only when a motion longer than any before it arrives.
      queue_.clear();
      queue_.push_back({1, n - 1});
      for (std::size_t head = 0; head < queue_.size(); ++head) {
        const auto [lo, hi] = queue_[head];
        const int mid = (lo + hi) / 2;
        space_.interpolate(a, b, static_cast<double>(mid) / n, scratch_.data());
        if (!check(scratch_.data(), l, MotionMargins::interior_factor(mid, n))) {
          ok = false;
          break;
        }
        if (lo < mid) queue_.push_back({lo, mid - 1});
        if (hi > mid) queue_.push_back({mid + 1, hi});
      }
    }
    if (!ok) ++stats_.invalid[l];
    set_margins(0.0);
    return ok;
  }

  const MotionStats& stats() const { return stats_; }
  void reset_stats() { stats_ = MotionStats{}; }

 private:
  // `factor` x each robot's sweep per segment is the state's margin; 0: the
  // checker's own margin (motion_sweep.hpp).
  bool check(const double* state, std::size_t label, double factor) {
    ++stats_.cd_calls[label];
    set_margins(factor);
    return checker_.valid(state);
  }

  void set_margins(double factor) {
    if constexpr (MarginSettable<C>)
      if (margins_) margins_->apply(checker_, factor, stats_.largest_margin);
  }

  const S& space_;
  C& checker_;
  double segment_;
  std::optional<MotionMargins> margins_;  // with a sweep
  std::optional<CompoundSpace> atoms_;    // the space atom by atom, under a resolution with several atoms
  std::vector<double> atom_segments_;     // per atom: 1 / (f x its extent)
  std::vector<double> scratch_;
  std::vector<std::array<int, 2>> queue_;
  MotionStats stats_;
};

}  // namespace nncd
