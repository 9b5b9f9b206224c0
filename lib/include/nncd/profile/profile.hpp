#pragma once
// Time and count per primitive of a planner run, and chi = T_NN / T_CD.
//
//   nn        nearest queries, and building / inserting into the index
//   knn, rnn  k-nearest and radius queries;  ap  all-pairs queries
//   cd        every CD call (samples and inside LP)
//   lp        every LP call (its CD calls included); lp_a / lp_b label RRT*'s
//   cd_in_lp  the CD calls made inside LP (a part of cd)
//   graph     graph search (shortest paths, lazy re-search)
//   other     total - nn - knn - rnn - ap - cd - graph - (lp - cd_in_lp)
//
// Times are wall-clock seconds with the calibrated cost of reading the
// clock (clock_overhead_ns) taken off every timed call; a primitive too
// short to time call by call is timed in batches instead, and timing_notes
// says how (see Profiler).

#include <array>
#include <cstdint>
#include <string>

namespace nncd {

enum class Primitive : int { kNearest, kKNearest, kRNearest, kAllPairs, kCd, kLp, kCdInLp, kGraph, kCount };

inline constexpr std::size_t kPrimitiveCount = static_cast<std::size_t>(Primitive::kCount);

struct Profile {
  std::array<double, kPrimitiveCount> seconds{};
  std::array<std::uint64_t, kPrimitiveCount> counts{};
  std::uint64_t lp_a = 0, lp_b = 0;  // LP calls labelled A (extension) and B (rewiring)
  std::uint64_t dist_evals = 0;      // distance evaluations inside NN queries and index upkeep
  std::uint64_t nn_upkeep = 0;       // build / insert / remove calls: timed into nn, not counted there
  double total_seconds = 0.0;
  double clock_overhead_ns = 0.0;
  std::string timing_notes;  // how short primitives were timed, when not call by call

  double& time(Primitive p) { return seconds[static_cast<std::size_t>(p)]; }
  double time(Primitive p) const { return seconds[static_cast<std::size_t>(p)]; }
  std::uint64_t& count(Primitive p) { return counts[static_cast<std::size_t>(p)]; }
  std::uint64_t count(Primitive p) const { return counts[static_cast<std::size_t>(p)]; }

  /// T_NN: nearest + k-NN + R-NN + all pairs.
  double nn_seconds() const {
    return time(Primitive::kNearest) + time(Primitive::kKNearest) + time(Primitive::kRNearest) +
           time(Primitive::kAllPairs);
  }
  /// T_CD: every CD call, inside LP or not.
  double cd_seconds() const { return time(Primitive::kCd); }
  /// What the primitives above do not account for.
  double other_seconds() const {
    const double lp_outside_cd = time(Primitive::kLp) - time(Primitive::kCdInLp);
    const double other = total_seconds - nn_seconds() - cd_seconds() - time(Primitive::kGraph) - lp_outside_cd;
    return other > 0.0 ? other : 0.0;
  }
  /// chi = T_NN / T_CD (0 when nothing was checked).
  double chi() const { return cd_seconds() > 0.0 ? nn_seconds() / cd_seconds() : 0.0; }
};

}  // namespace nncd
