#pragma once
// What every planner is told: how many samples (or iterations), how to
// connect (R-NN by Eq. 1, K-NN by k_n, or R-NN with the Sec. 5.3
// heuristic), eta, the local planner's spacing, the seed, a time limit and
// mu(X_free). Planners read what applies to them and document it.

#include <cstdint>
#include <string>

#include "nncd/core/error.hpp"
#include "nncd/core/registry.hpp"
#include "nncd/local/discrete_motion.hpp"

namespace nncd {

/// How a vertex finds its neighbours (paper Sec. 2, Eq. 1; Sec. 5.3).
enum class Connection {
  kRadius,           // R-NN with r_n of Eq. 1 ("rnn")
  kKNearest,         // K-NN with k_n = ceil(e (1 + 1/d) log n) ("knn")
  kRadiusHeuristic,  // R-NN with the Sec. 5.3 radius when it applies, else r_n ("rnn-heuristic")
};

/// Where a tree planner checks the state it steered to. kInMotion: only
/// inside LP-A's motion check from its nearest tree state, which checks the
/// end state first, as OMPL's RRTstar and LBTRRT do (checkMotion, whose
/// DiscreteMotionValidator starts with isValid(s2)), so #LP-A counts every
/// iteration that steered, as the paper's Table 3 does. kSeparate: a CD call
/// on the state first and LP-A only when it is valid, which then checks the
/// state again (one CD call more per valid extension).
enum class NewStateCheck {
  kInMotion,  // "in-motion" (default)
  kSeparate,  // "separate"
};

/// How a batch planner (sPRM*, Lazy-sPRM*, FMT*, MPLB) finds the R-NN
/// neighbourhoods of its vertices (the paper's Sec. 3: "one AP call in the
/// case of batch algorithms"; its footnote: "AP can be replaced by a series
/// of n R-NN queries"). kAllPairs: one all_pairs_within() call over the
/// batch, which the index answers with its own self-join (kd_tree's box to
/// box, the linear scan's n^2/2 distances, random_grid's grid join), counted
/// as one AP in the profile. kPerVertex: one within() per vertex, counted as
/// R-NN, as OMPL-based implementations (and the paper's runs) do; FMT*
/// then queries only the vertices its expansion reaches. Both give the same
/// neighbourhoods on an exact index. kAuto (the default): all pairs for the
/// planners that need every neighbourhood (sPRM*, Lazy-sPRM*, MPLB), per
/// vertex for those that ask them on demand (FMT*, registry capability
/// "nn_on_demand"), which often stop long before they reach every vertex
/// (docs/PERFORMANCE.md measures both). K-NN has no batch form: always per
/// vertex.
enum class BatchNeighbors {
  kAuto,       // "auto" (default)
  kAllPairs,   // "all-pairs"
  kPerVertex,  // "per-vertex"
};

/// What kAuto means for a planner that asks neighbourhoods on demand or not.
inline BatchNeighbors resolved_neighbors(BatchNeighbors how, bool on_demand) {
  if (how != BatchNeighbors::kAuto) return how;
  return on_demand ? BatchNeighbors::kPerVertex : BatchNeighbors::kAllPairs;
}

struct PlannerOptions {
  /// Uniform samples drawn (batch planners); valid ones become vertices.
  std::size_t samples = 1000;
  /// Iterations (incremental planners); batch planners ignore it.
  std::size_t iterations = 0;
  Connection connection = Connection::kRadius;
  /// Eq. 1's tuning factor (K-NN does not use it).
  double eta = 1.0;
  /// LP spacing; the planner does not read it (the LP it is given was built
  /// with it) but records it so that runs are described by their options.
  MotionSpacing spacing = MotionSpacing::resolution(0.01);
  std::uint64_t seed = 1;
  /// Wall-clock seconds for sampling and connecting; 0: none.
  double time_limit_s = 0;
  /// mu(X_free) in Eq. 1; 0: the space's measure (an upper bound, which only
  /// enlarges r_n).
  double free_measure = 0;

  // --- batch planners (sPRM*, Lazy-sPRM*, FMT*, MPLB) ---
  /// Their R-NN neighbourhoods: one AP call, or one R-NN query per vertex.
  BatchNeighbors neighborhoods = BatchNeighbors::kAuto;

  // --- tree planners (RRT*, LBT-RRT) ---
  /// Steering range: a new state is at most this far from its nearest tree
  /// state; 0: OMPL's default, 0.2 x the space's extent.
  double range = 0;
  /// Probability of steering towards the goal instead of a uniform sample
  /// (OMPL's default 0.05).
  double goal_bias = 0.05;
  NewStateCheck new_state_check = NewStateCheck::kInMotion;
  /// LBT-RRT's approximation factor: the path is within 1 + epsilon of the
  /// optimum in the roadmap its lower-bound tree keeps.
  double epsilon = 0.4;
};

/// A connection scheme in the registry (docs/DESIGN.md, "The registry").
struct ConnectionEntry {
  ComponentInfo info;
  Connection connection;
};

/// Every connection scheme, in the order `nncd list` shows them.
inline const Registry<ConnectionEntry>& connections() {
  static const Registry<ConnectionEntry> registry(
      "connection",
      {{{"rnn", "every neighbour within r_n (Eq. 1)", {"within"}, {}}, Connection::kRadius},
       {{"knn", "the k_n nearest neighbours", {"knn"}, {}}, Connection::kKNearest},
       {{"rnn-heuristic", "within r_n over the factors where it stays small (paper Sec. 5.3)", {"within"}, {}},
        Connection::kRadiusHeuristic}});
  return registry;
}

/// A registered name; InputError naming the text and the choices otherwise.
inline Connection parse_connection(const std::string& text) { return connections().at(text).connection; }

inline std::string connection_name(Connection connection) {
  for (const ConnectionEntry& e : connections().entries())
    if (e.connection == connection) return e.info.name;
  return "?";
}

/// "in-motion", "separate"; InputError naming the text otherwise.
inline NewStateCheck parse_new_state_check(const std::string& text) {
  if (text == "in-motion") return NewStateCheck::kInMotion;
  if (text == "separate") return NewStateCheck::kSeparate;
  throw InputError("unknown new-state check '" + text + "': expected in-motion or separate");
}

inline std::string new_state_check_name(NewStateCheck check) {
  return check == NewStateCheck::kInMotion ? "in-motion" : "separate";
}

/// "auto", "all-pairs", "per-vertex"; InputError naming the text otherwise.
inline BatchNeighbors parse_batch_neighbors(const std::string& text) {
  if (text == "auto") return BatchNeighbors::kAuto;
  if (text == "all-pairs") return BatchNeighbors::kAllPairs;
  if (text == "per-vertex") return BatchNeighbors::kPerVertex;
  throw InputError("unknown neighbourhood query '" + text + "': expected auto, all-pairs or per-vertex");
}

inline std::string batch_neighbors_name(BatchNeighbors how) {
  switch (how) {
    case BatchNeighbors::kAuto:
      return "auto";
    case BatchNeighbors::kAllPairs:
      return "all-pairs";
    case BatchNeighbors::kPerVertex:
      return "per-vertex";
  }
  return "?";
}

}  // namespace nncd
