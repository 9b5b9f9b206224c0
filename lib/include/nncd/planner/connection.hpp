#pragma once
// How every planner connects a vertex to its neighbours (paper Sec. 2 and
// Sec. 5.3), in one place:
//
//  * R-NN ("rnn"): the vertices within r_n of Eq. 1, for n the planner's
//    vertex count (the volume module's connection_radius()).
//  * K-NN ("knn"): the k_n = ceil(e (1 + 1/d) log n) nearest.
//  * R-NN with the heuristic ("rnn-heuristic"): when a compact factor X2 of
//    X = X1 x X2 saturates (r_n exceeds its weighted extent), Sec. 5.3 says
//    to "project all points to X1 and use the critical connection radius
//    that we would have used had the planning occurred in X1". The
//    neighbours of q are then the vertices v with rho_X1(q, v) <= r_X1(n),
//    not a ball of the full metric. The planners' index is over the full
//    metric, so the query asks it for rho(q, v) <= r_X1 + D2, where D2 is the
//    largest distance in the dropped factors (a superset, since
//    rho = rho_X1 + rho_X2 and rho_X2 <= D2), and keeps those whose
//    projected distance is within r_X1. The answer is exactly the projected
//    ball; the filter's distances are not the index's and are not counted in
//    dist_evals. Where the heuristic does not apply this is plain R-NN.
//    Sec. 5.3 proposes the projection "to choose a larger radius": the
//    projected ball contains the plain one exactly when r_X1 >= r_n (rho_X1
//    <= rho), so the projection is used only then. When r_X1 < r_n it would
//    shrink every neighbourhood instead (C-spaces whose Euclidean extents
//    are small next to the compact factors' pi/2 or pi, as in our scenes at
//    practical n), and plain R-NN is kept.
//
// ConnectionSchedule decides once, at the largest n the run will reach
// (n_max), whether the heuristic projects and onto which factors: r_n falls
// as n grows and r_X1 / r_n ~ n^(1/d - 1/d1) falls too, so a projection that
// applies and enlarges at n_max does so at every smaller n, and an
// incremental planner keeps one projection for its whole run. at(n) then gives the rule at n vertices in O(1) (a few
// pow calls), the radius shrinking with n as Eq. 1 says.

#include <algorithm>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "nncd/nn/index.hpp"
#include "nncd/planner/options.hpp"
#include "nncd/space/atom.hpp"
#include "nncd/space/compound.hpp"
#include "nncd/space/space.hpp"
#include "nncd/volume/radius.hpp"

namespace nncd {

/// rho_X1 on full states: the weighted distance over the factors kept by the
/// heuristic. Not thread-safe (gathers into scratch buffers).
class ProjectedMetric {
 public:
  /// `kept` is a subset of `atoms`, offsets as in the full state.
  ProjectedMetric(const std::vector<Atom>& atoms, const std::vector<Atom>& kept) : space_(kept) {
    for (const Atom& k : kept) sources_.push_back({k.offset, k.state_size()});
    for (const Atom& a : atoms) {
      const bool is_kept = std::any_of(kept.begin(), kept.end(), [&](const Atom& k) { return k.offset == a.offset; });
      if (!is_kept) dropped_extent_ += a.weight * a.extent();
    }
    a_.resize(static_cast<std::size_t>(space_.state_size()));
    b_.resize(a_.size());
  }

  double distance(const double* a, const double* b) const {
    gather(a, a_.data());
    gather(b, b_.data());
    return space_.distance(a_.data(), b_.data());
  }

  /// The largest weighted distance in the dropped factors (D2 above).
  double dropped_extent() const { return dropped_extent_; }

 private:
  struct Source {
    int offset, size;
  };

  void gather(const double* full, double* out) const {
    for (const Source& s : sources_) out = std::copy(full + s.offset, full + s.offset + s.size, out);
  }

  CompoundSpace space_;
  std::vector<Source> sources_;
  double dropped_extent_ = 0.0;
  mutable std::vector<double> a_, b_;
};

/// The connection at n vertices: an R-NN radius (with the projection it is
/// measured in, when the heuristic applies) or a K-NN k.
struct ConnectionRule {
  Connection connection = Connection::kRadius;
  double radius = 0.0;        // r_n, or r_X1(n) in the projection; 0 for K-NN
  double query_radius = 0.0;  // what the index is asked: radius (+ D2 when projected)
  std::size_t k = 0;          // k_n (unclamped: callers cap it by the vertices there are); 0 for R-NN
  const ProjectedMetric* projection = nullptr;
};

/// Rules point into the schedule's projection: keep the schedule (or a copy)
/// alive while they are used.
class ConnectionSchedule {
 public:
  /// Decides the projection at n_max vertices (see the header comment).
  template <Space S>
  ConnectionSchedule(const S& space, const PlannerOptions& options, std::size_t n_max)
      : connection_(options.connection), dimension_(space.dimension()), eta_(options.eta) {
    if (connection_ == Connection::kKNearest) return;
    const double mu = options.free_measure > 0 ? options.free_measure : -1.0;
    const std::vector<Atom> atoms = space.atoms();
    const ConnectionRadius r = connection_radius(atoms, count(n_max), eta_, mu);
    if (connection_ == Connection::kRadiusHeuristic && r.heuristic_applies && r.heuristic_r_n > r.r_n) {
      projection_ = std::make_shared<ProjectedMetric>(atoms, r.effective_atoms);
      radius_dimension_ = r.effective_dimension;
      measure_ = r.effective_measure;
      zeta_ = r.effective_unit_ball_volume;
    } else {
      radius_dimension_ = r.dimension;
      measure_ = r.measure;
      zeta_ = r.unit_ball_volume;
    }
  }

  ConnectionRule at(std::size_t n) const {
    ConnectionRule rule;
    rule.connection = connection_;
    if (connection_ == Connection::kKNearest) {
      const long long k = k_n(dimension_, count(n));
      rule.k = static_cast<std::size_t>(k < 1 ? 1 : k);
      return rule;
    }
    rule.radius = radius_rn(radius_dimension_, measure_, zeta_, eta_, count(n));
    rule.projection = projection_.get();
    rule.query_radius = rule.radius + (projection_ ? projection_->dropped_extent() : 0.0);
    return rule;
  }

  /// True when the heuristic projects (rnn-heuristic, a factor saturates at
  /// n_max and the projected radius is the larger).
  bool projected() const { return projection_ != nullptr; }

 private:
  // Eq. 1 needs n >= 2 for a positive log n / n.
  static double count(std::size_t n) { return static_cast<double>(n < 2 ? 2 : n); }

  Connection connection_;
  int dimension_;
  double eta_;
  int radius_dimension_ = 0;
  double measure_ = 0.0, zeta_ = 0.0;
  std::shared_ptr<const ProjectedMetric> projection_;  // shared: rules point into it, schedules copy
};

/// The R-NN neighbours of q under `rule` (within rule.radius, in the
/// projection when there is one), sorted as the index sorts them; their
/// distances are the full metric's (edge costs).
inline void within_rule(const NearestNeighbors& nn, const double* q, const ConnectionRule& rule,
                        std::vector<Neighbor>& out) {
  nn.within(q, rule.query_radius, out);
  if (rule.projection == nullptr) return;
  std::erase_if(out, [&](const Neighbor& nb) { return rule.projection->distance(q, nn.store()[nb.id]) > rule.radius; });
}

/// The neighbours of q under `rule`: within_rule() for R-NN, the
/// min(k, size) nearest for K-NN (k = rule.k + extra, for a query state that
/// is itself indexed).
inline void connection_neighbors(const NearestNeighbors& nn, const double* q, const ConnectionRule& rule,
                                 std::vector<Neighbor>& out, std::size_t extra = 0) {
  if (rule.connection == Connection::kKNearest)
    nn.nearest_k(q, rule.k + extra, out);
  else
    within_rule(nn, q, rule, out);
}

}  // namespace nncd
