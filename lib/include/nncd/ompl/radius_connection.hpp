#pragma once
// R-NN for OMPL's roadmap planners. OMPL 1.5's PRM, PRMstar, LazyPRM and
// LazyPRMstar connect by K-NN only (KStrategy, KStarStrategy); the paper's
// sPRM* and Lazy-sPRM* also connect by R-NN, at Eq. 1's radius, and with
// Sec. 5.3's heuristic. This installs that connection as the planner's
// ConnectionStrategy, so those experiments run on OMPL's planners too
// (docs/DESIGN.md "Two stacks"):
//
//   nncd::use_radius_connection(*prm_star, nncd::Connection::kRadius);        // eta 1
//   nncd::use_radius_connection(*lazy, nncd::Connection::kRadiusHeuristic, 2.0, n_max);
//
// The rule is nncd's own (ConnectionSchedule, planner/connection.hpp), over
// the nncd space of the planner's SpaceInformation (nncd_atoms_of, its
// bounds included): the same r_n, unit-ball volume and projection as nncd's
// planners. The radius
// follows milestoneCount(), as KStarStrategy's k does: OMPL grows the
// roadmap one milestone at a time, where nncd's sPRM* connects a finished
// one. n_max is the largest roadmap the run will reach; the heuristic
// decides its projection there, as nncd's planners do.
//
// The query goes through the planner's nn_ as it is when the strategy runs
// (a user's strategy survives setNearestNeighbors, which swaps nn_: the
// profiler's TimedOmplNn and use_nncd_nearest_neighbors both do), so it is
// timed and counted as the planner's R-NN. The new milestone is left out of
// its own neighbours, whether or not the planner indexed it first. Like
// OMPL's strategies, it is called under the planner's graph mutex.

#include <algorithm>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>

#include "nncd/core/error.hpp"
#include "nncd/ompl/nearest_neighbors.hpp"
#include "nncd/ompl/space.hpp"
#include "nncd/planner/connection.hpp"
#include "nncd/space/compound.hpp"

namespace nncd {

namespace detail {

// The strategy for planner class B (og::PRM or og::LazyPRM, which declare
// nn_ and stateProperty_). Copies share one scratch (std::function copies
// it; the returned reference stays valid).
template <class B>
class OmplRadiusConnection {
 public:
  using Vertex = typename B::Vertex;

  OmplRadiusConnection(B& planner, ConnectionSchedule schedule, int state_size)
      : planner_(&planner),
        scratch_(std::make_shared<Scratch>(Scratch{std::move(schedule),
                                                   {},
                                                   std::vector<double>(static_cast<std::size_t>(state_size)),
                                                   std::vector<double>(static_cast<std::size_t>(state_size))})) {}

  const std::vector<Vertex>& operator()(const Vertex m) const {
    Scratch& s = *scratch_;
    const ConnectionRule rule = s.schedule.at(planner_->milestoneCount());
    const auto& nn = planner_->*PlannerAccess<B>::nn();
    nn->nearestR(m, rule.query_radius, s.found);
    std::erase(s.found, m);
    if (rule.projection != nullptr) {
      const auto& states = planner_->*PlannerAccess<B>::state_map();
      const ompl::base::StateSpace& space = *planner_->getSpaceInformation()->getStateSpace();
      const int size = static_cast<int>(s.a.size());
      copy_from_ompl(space, states[m], size, s.a.data());
      std::erase_if(s.found, [&](const Vertex v) {
        copy_from_ompl(space, states[v], size, s.b.data());
        return rule.projection->distance(s.a.data(), s.b.data()) > rule.radius;
      });
    }
    return s.found;
  }

 private:
  struct Scratch {
    ConnectionSchedule schedule;
    std::vector<Vertex> found;
    std::vector<double> a, b;
  };

  B* planner_;
  std::shared_ptr<Scratch> scratch_;
};

template <class B>
void install_radius_connection(B& planner, Connection connection, double eta, std::size_t n_max) {
  if (connection == Connection::kKNearest)
    throw InputError("use_radius_connection: K-NN is OMPL's own strategy (KStarStrategy); give an R-NN scheme");
  if (!(eta > 0.0)) throw InputError("use_radius_connection: eta must be positive");
  const std::optional<std::vector<Atom>> atoms = nncd_atoms_of(*planner.getSpaceInformation()->getStateSpace());
  if (!atoms)
    throw InputError("use_radius_connection: " + planner.getName() +
                     "'s state space has no nncd equivalent, so Eq. 1 has no unit-ball volume for it");
  const CompoundSpace space(*atoms);
  PlannerOptions options;
  options.connection = connection;
  options.eta = eta;
  planner.setConnectionStrategy(
      OmplRadiusConnection<B>(planner, ConnectionSchedule(space, options, n_max), space.state_size()));
}

}  // namespace detail

/// `planner` connects each new milestone to the milestones within Eq. 1's
/// r_n (factor eta) at its roadmap's size, by `connection` (kRadius or
/// kRadiusHeuristic; the heuristic decides its projection at n_max
/// milestones). InputError for K-NN, eta <= 0, or a space nncd does not know.
inline void use_radius_connection(ompl::geometric::PRM& planner, Connection connection, double eta = 1.0,
                                  std::size_t n_max = 1000) {
  detail::install_radius_connection(planner, connection, eta, n_max);
}

inline void use_radius_connection(ompl::geometric::LazyPRM& planner, Connection connection, double eta = 1.0,
                                  std::size_t n_max = 1000) {
  detail::install_radius_connection(planner, connection, eta, n_max);
}

}  // namespace nncd
