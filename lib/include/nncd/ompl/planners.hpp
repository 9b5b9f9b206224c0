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
// nncd's sPRM* and FMT* draw n samples and keep the valid ones; OMPL's
// PRMstar and FMT sample until n are valid, so on a world of free share p
// the OMPL stack's n matches the nncd stack's p n. MPLB has no OMPL 1.5
// counterpart. OMPL's planners connect by K-NN unless told otherwise;
// RRTstar and FMT also take R-NN (setKNearest(false), setNearestK(false)),
// the others only K-NN.

#include <cstddef>
#include <functional>
#include <memory>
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
#include "nncd/ompl/timed_nn.hpp"

namespace nncd {

/// LBTRRT with its iteration count readable (1.5.2 keeps it protected).
class OmplLbtRrt final : public ompl::geometric::LBTRRT {
 public:
  using LBTRRT::LBTRRT;
  unsigned iterations() const { return iterations_; }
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
  std::size_t n = 1000;      // what the planner's budget counts (see the header)
  bool k_nearest = true;     // false: R-NN (RRTstar and FMT only)
  double range = 0.0;        // tree planners' longest extension; 0: OMPL's default (0.2 x extent)
  std::string nncd_backend;  // empty: OMPL's own structure; else nncd's backend of that name
};

/// One of OMPL's planners as the nncd planner it is.
struct OmplStackPlanner {
  std::string_view nncd_name, ompl_name;
  std::string_view budget;  // what n counts, for the record
  bool tree = false;        // n iterations (a tree planner)
  bool r_nn = false;        // takes R-NN as well as K-NN
  bool milestones = false;  // ends when its NN structure holds n + 2 states
};

inline const std::vector<OmplStackPlanner>& ompl_stack_planners() {
  static const std::vector<OmplStackPlanner> table = {
      {"sprm_star", "PRMstar", "valid samples", false, false, true},
      {"lazy_sprm_star", "LazyPRMstar", "samples", false, false, true},
      {"rrt_star", "RRTstar", "iterations", true, true, false},
      {"lbt_rrt", "LBTRRT", "iterations", true, false, false},
      {"fmt_star", "FMT", "valid samples", false, true, false},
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

/// InputError when `entry` cannot run `settings`: R-NN on a K-NN-only
/// planner, an nncd NN structure for FMT (no setNearestNeighbors).
inline void check_ompl_stack_settings(const OmplStackPlanner& entry, const OmplStackSettings& settings) {
  if (!settings.k_nearest && !entry.r_nn)
    throw InputError("--stack ompl: OMPL's " + std::string(entry.ompl_name) + " connects by K-NN only (--connect knn)");
  if (!settings.nncd_backend.empty() && entry.ompl_name == "FMT")
    throw InputError(
        "--stack ompl: OMPL's FMT has no setNearestNeighbors; it runs on OMPL's own structure "
        "(leave out --nn)");
}

/// The planner on `pdef`, configured by `settings` (K-NN or R-NN, range,
/// NN structure); InputError as check_ompl_stack_settings() says.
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
  if (entry.ompl_name == "PRMstar") return finish(std::make_shared<og::PRMstar>(si));
  if (entry.ompl_name == "LazyPRMstar") return finish(std::make_shared<og::LazyPRMstar>(si));
  if (entry.ompl_name == "RRTstar") {
    auto planner = std::make_shared<og::RRTstar>(si);
    planner->setKNearest(settings.k_nearest);
    return finish(planner);
  }
  if (entry.ompl_name == "LBTRRT") return finish(std::make_shared<OmplLbtRrt>(si));
  auto planner = std::make_shared<OmplFmt>(si);
  planner->setNumSamples(static_cast<unsigned>(settings.n));
  planner->setNearestK(settings.k_nearest);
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
