#pragma once
// OMPL 1.5's own planners, named by the nncd planner each one is, so that
// one experiment runs on either software stack (`nncd plan --stack ompl`,
// docs/DESIGN.md "Two stacks"): OMPL's planner, OMPL's NN structure (GNAT,
// as SelfConfig gives it) or an nncd backend through the adapter, OMPL's
// motion validator (OmplSceneMotionValidator: DiscreteMotionValidator's
// states in its order), and an nncd checker underneath, all profiled by
// OmplProfiler as `nncd plan` profiles nncd's planners.
//
//   nncd planner     OMPL planner   what n counts (OmplStackPlanner::budget)
//   sprm_star        PRMstar        valid samples: milestones besides start and goal
//   lazy_sprm_star   LazyPRMstar    samples: milestones besides start and goal (no CD)
//   rrt_star         RRTstar        iterations
//   lbt_rrt          LBTRRT         iterations
//   fmt_star         FMT            valid samples (setNumSamples; extended FMT* off)
//
// PRMstar is OmplPrmStar: its path is the best of its final roadmap, not
// the one its solution thread last saw (which varies with thread timing).
// nncd's sPRM* and FMT* draw n samples and keep the valid ones; OMPL's
// PRMstar and FMT sample until n are valid, so on a world of free share p
// the OMPL stack's n matches the nncd stack's p n. MPLB has no OMPL 1.5
// counterpart. OMPL's planners connect by K-NN unless told otherwise.
// RRTstar and FMT also take R-NN at OMPL's own radius (setKNearest(false),
// setNearestK(false)). PRMstar and LazyPRMstar have no R-NN of their own:
// for R-NN (and Sec. 5.3's heuristic) they get nncd's rule at Eq. 1's
// radius as their connection strategy (ompl/radius_connection.hpp), the
// paper's sPRM* and Lazy-sPRM* on OMPL's planners. LBTRRT: K-NN only.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "nncd/core/error.hpp"
#include "nncd/ompl/nearest_neighbors.hpp"
#include "nncd/ompl/profile.hpp"
#include "nncd/ompl/radius_connection.hpp"
#include "nncd/ompl/timed_nn.hpp"

namespace nncd {

/// LBTRRT with its iteration count readable (1.5.2 keeps it protected).
class OmplLbtRrt final : public ompl::geometric::LBTRRT {
 public:
  using LBTRRT::LBTRRT;
  unsigned iterations() const { return iterations_; }
};

/// PRMstar whose solution is the best path of the roadmap it ends with.
/// OMPL's PRM takes its path from a thread that searches the roadmap every
/// millisecond, so which path it returns depends on thread timing; the best
/// path of its final roadmap does not. (The roadmap itself repeats while PRM
/// only grows it: PRM alternates growing and expanding by wall time, 0.4 s
/// and 0.2 s, so longer runs mix in expansion milestones by the clock.)
class OmplPrmStar : public ompl::geometric::PRMstar {
 public:
  using PRMstar::PRMstar;
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override {
    const ompl::base::PlannerStatus status = PRMstar::solve(ptc);
    ompl::base::PathPtr best;
    maybeConstructSolution(startM_, goalM_, best);  // the best path, whether or not it meets the objective
    if (!best) return status;
    ompl::base::PlannerSolution solution(best);
    solution.setPlannerName(getName());
    pdef_->clearSolutionPaths();
    pdef_->addSolutionPath(solution);
    // Start to goal milestone: it reaches the goal. (PRM's own word for the
    // same path, exact or approximate, also varies with the thread's timing.)
    return ompl::base::PlannerStatus::EXACT_SOLUTION;
  }
};

/// FMT with the timed NN: FMT has no setNearestNeighbors in 1.5.2, but its
/// setup() keeps an nn_ already set, so this sets the timed one first (it
/// finds OmplProfiler's scope, current around setup()).
class OmplFmt final : public ompl::geometric::FMT {
 public:
  using FMT::FMT;
  void setup() override {
    if (!nn_) nn_ = std::make_shared<TimedOmplNn<Motion*>>();
    FMT::setup();
  }
};

/// How a run on the OMPL stack is set up, beyond its problem definition.
struct OmplStackSettings {
  std::size_t n = 1000;                           // what the planner's budget counts (see the header)
  Connection connection = Connection::kKNearest;  // R-NN as the header says per planner
  std::optional<double> eta;                      // Eq. 1's factor for nncd's R-NN rule (PRMstar, LazyPRMstar); none: 1
  double range = 0.0;                             // tree planners' longest extension; 0: OMPL's default (0.2 x extent)
  std::string nncd_backend;                       // empty: OMPL's own structure; else nncd's backend of that name
};

/// One of OMPL's planners as the nncd planner it is.
struct OmplStackPlanner {
  std::string_view nncd_name, ompl_name;
  std::string_view budget;  // what n counts, for the record
  bool tree = false;        // n iterations (a tree planner)
  bool r_nn = false;        // has R-NN of its own, at OMPL's radius
  bool eq1_r_nn = false;    // a roadmap planner: R-NN is nncd's rule at Eq. 1's radius
  bool milestones = false;  // ends when its NN structure holds n + 2 states
};

inline const std::vector<OmplStackPlanner>& ompl_stack_planners() {
  static const std::vector<OmplStackPlanner> table = {
      {"sprm_star", "PRMstar", "valid samples", false, false, true, true},
      {"lazy_sprm_star", "LazyPRMstar", "samples", false, false, true, true},
      {"rrt_star", "RRTstar", "iterations", true, true, false, false},
      {"lbt_rrt", "LBTRRT", "iterations", true, false, false, false},
      {"fmt_star", "FMT", "valid samples", false, true, false, false},
  };
  return table;
}

/// The entry for nncd planner `name`; InputError naming those there are.
inline const OmplStackPlanner& ompl_stack_planner(std::string_view name) {
  std::string names;
  for (const OmplStackPlanner& p : ompl_stack_planners()) {
    if (p.nncd_name == name) return p;
    names.append(names.empty() ? "" : ", ").append(p.nncd_name).append(" (").append(p.ompl_name).append(")");
  }
  throw InputError("--stack ompl: " + std::string(name) + " has no OMPL 1.5 planner; OMPL has " + names);
}

/// How the run's R-NN radius is set: "eq1" (nncd's rule on a roadmap
/// planner), "ompl" (the planner's own), "" for K-NN.
inline std::string ompl_stack_radius(const OmplStackPlanner& entry, const OmplStackSettings& settings) {
  if (settings.connection == Connection::kKNearest) return "";
  return entry.eq1_r_nn ? "eq1" : "ompl";
}

/// InputError when `entry` cannot run `settings`: R-NN on a K-NN-only
/// planner, the heuristic or eta where R-NN is OMPL's own, an nncd NN
/// structure for FMT (no setNearestNeighbors).
inline void check_ompl_stack_settings(const OmplStackPlanner& entry, const OmplStackSettings& settings) {
  const std::string planner(entry.ompl_name);
  const bool eq1 = ompl_stack_radius(entry, settings) == "eq1";
  if (settings.connection != Connection::kKNearest && !entry.r_nn && !entry.eq1_r_nn)
    throw InputError("--stack ompl: OMPL's " + planner + " connects by K-NN only (--connect knn)");
  if (settings.connection == Connection::kRadiusHeuristic && !eq1)
    throw InputError("--stack ompl: OMPL's " + planner +
                     " has its own R-NN radius; Sec. 5.3's heuristic runs on PRMstar and LazyPRMstar, whose "
                     "R-NN is nncd's rule (--connect rnn)");
  if (settings.eta && !eq1)
    throw InputError(
        "--stack ompl: --eta is Eq. 1's factor, used by PRMstar and LazyPRMstar with --connect rnn or "
        "rnn-heuristic; OMPL's " +
        planner + (settings.connection == Connection::kKNearest ? " with K-NN" : "") + " uses its own constants");
  if (!settings.nncd_backend.empty() && entry.ompl_name == "FMT")
    throw InputError(
        "--stack ompl: OMPL's FMT has no setNearestNeighbors; it runs on OMPL's own structure "
        "(leave out --nn)");
}

/// The planner on `pdef`, configured by `settings` (K-NN or R-NN, range,
/// NN structure); InputError as check_ompl_stack_settings() says (and for
/// nncd's R-NN rule on a space nncd does not know).
inline ompl::base::PlannerPtr make_ompl_stack_planner(const OmplStackPlanner& entry,
                                                      const ompl::base::ProblemDefinitionPtr& pdef,
                                                      const OmplStackSettings& settings) {
  namespace og = ompl::geometric;
  check_ompl_stack_settings(entry, settings);
  const ompl::base::SpaceInformationPtr si = pdef->getSpaceInformation();
  const auto finish = [&](auto planner) -> ompl::base::PlannerPtr {
    planner->setProblemDefinition(pdef);
    if constexpr (requires { planner->setRange(1.0); })
      if (settings.range > 0.0) planner->setRange(settings.range);
    if constexpr (!std::is_same_v<std::decay_t<decltype(*planner)>, OmplFmt>)  // FMT: refused above
      if (!settings.nncd_backend.empty()) use_nncd_nearest_neighbors(*planner, settings.nncd_backend);

    return planner;
  };
  const bool k_nearest = settings.connection == Connection::kKNearest;
  const auto roadmap = [&](auto planner) {
    // n milestones besides start and goal: the heuristic's n_max.
    if (!k_nearest) use_radius_connection(*planner, settings.connection, settings.eta.value_or(1.0), settings.n + 2);
    return finish(planner);
  };
  if (entry.ompl_name == "PRMstar") return roadmap(std::make_shared<OmplPrmStar>(si));
  if (entry.ompl_name == "LazyPRMstar") return roadmap(std::make_shared<og::LazyPRMstar>(si));
  if (entry.ompl_name == "RRTstar") {
    auto planner = std::make_shared<og::RRTstar>(si);
    planner->setKNearest(k_nearest);
    return finish(planner);
  }
  if (entry.ompl_name == "LBTRRT") return finish(std::make_shared<OmplLbtRrt>(si));
  auto planner = std::make_shared<OmplFmt>(si);
  planner->setNumSamples(static_cast<unsigned>(settings.n));
  planner->setNearestK(k_nearest);
  planner->setExtendedFMT(false);  // 1.5.2's default keeps sampling until it solves: n would mean nothing
  return finish(planner);
}

/// The solution path when it is exact: a path that ends in the goal (PRM
/// reports an exact path as approximate when the objective is not met);
/// nullptr otherwise.
inline const ompl::geometric::PathGeometric* ompl_exact_solution(const ompl::base::ProblemDefinition& pdef) {
  if (!pdef.hasSolution()) return nullptr;
  const auto* path = dynamic_cast<const ompl::geometric::PathGeometric*>(pdef.getSolutionPath().get());
  if (path == nullptr || path->getStateCount() == 0) return nullptr;
  return pdef.getGoal()->isSatisfied(path->getState(path->getStateCount() - 1)) ? path : nullptr;
}

/// The condition that ends the planner's run at its budget of n (FMT ends
/// by itself, after its n samples).
inline std::function<bool()> ompl_stack_budget(const OmplStackPlanner& entry, const ompl::base::Planner& planner,
                                               std::size_t n, const OmplProfiler& profiler) {
  if (entry.milestones) return [&profiler, n] { return profiler.nn_adds() >= n + 2; };
  if (entry.ompl_name == "RRTstar")
    return [&planner, n] { return static_cast<const ompl::geometric::RRTstar&>(planner).numIterations() >= n; };
  if (entry.ompl_name == "LBTRRT")
    return [&planner, n] { return static_cast<const OmplLbtRrt&>(planner).iterations() >= n; };
  return [] { return false; };
}

}  // namespace nncd
