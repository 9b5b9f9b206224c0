#pragma once
// OMPL 1.5's planners as the Chi family's peers: one entry per planner says
// how to build it and when its run ends, and run_ompl_peer() runs one,
// profiled the way an nncd planner run is (nncd::OmplProfiler with the
// TimedChecker-backed TimedValidityChecker of ompl_timed.hpp).
//
// Budgets (what "n" means on each side; see bench_chi.cpp for why):
//   PRMstar      grows until its roadmap has budget.vertices milestones
//                (start and goal included), the roadmap size nncd's sPRM*
//                builds from n samples: PRM samples valid states only.
//   LazyPRMstar  grows until it has added n + 2 milestones (start, goal and
//                n samples drawn without CD, as Lazy-sPRM* draws n).
//   RRTstar,     n iterations (both count iterations_ once per loop, before
//   LBTRRT       the loop's work, and test the condition at the loop's top).
//   FMT          setNumSamples(budget.vertices - 2): FMT* samples valid
//                states until it has that many, and stops there:
//                setExtendedFMT(false). (1.5.2's default, extended FMT*,
//                keeps adding samples until it solves, which makes the
//                budget meaningless and, on cubicles:robots=2 at n = 1000,
//                ran 10 minutes and 11 M CD calls.) Otherwise OMPL's
//                defaults: k-nearest (nearestK, on by default in 1.5.2).
// Each gets a PathLengthOptimizationObjective with cost threshold 0, which
// no path satisfies, so that no planner stops at its first solution. The
// price: LazyPRMstar then runs its anytime re-search (A* plus path checks)
// every few milestones joining the solution's component, and that search,
// not NN or CD, dominates its time at n = 10000 (other_s).
//
// NN: each planner builds the structure it builds for its users (SelfConfig
// on a metric space: GNATNoThreadSafety with OMPL's defaults, PRM clearing
// its multithreaded flag while asking), or, in the *_nncd variants, nncd's
// kd_tree through nncd::use_nncd_nearest_neighbors (nncd/ompl/), the one
// line an OMPL user writes. nncd::OmplProfiler then times whichever it is
// (TimedOmplNn) and the motion validator; CD is TimedValidityChecker
// (ompl_timed.hpp). LBTRRT and FMT are the library's OmplLbtRrt and OmplFmt
// (nncd/ompl/planners.hpp: the iteration count, the timed NN), which
// `nncd plan --stack ompl` runs with its own budgets.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "nncd/collision/checker.hpp"
#include "nncd/ompl/nearest_neighbors.hpp"
#include "nncd/ompl/planners.hpp"
#include "nncd/ompl/profile.hpp"
#include "nncd/profile/profile.hpp"
#include "peers/ompl_timed.hpp"

namespace nncd::peers {

/// What one run may build (see the header comment).
struct OmplBudget {
  std::size_t samples = 0;   // n: samples drawn / iterations
  std::size_t vertices = 0;  // the matched roadmap size, start and goal included
};

struct OmplPeer {
  std::string name;      // the benchmark's variant is "ompl_" + name
  bool on_nncd = false;  // false: the planner's own NN; true: nncd's (NNCD_BACKEND, else kd_tree)
  /// The planner on `pdef`, with its NN chosen.
  std::function<ompl::base::PlannerPtr(const ompl::base::ProblemDefinitionPtr&, const OmplBudget&, bool on_nncd)> make;
  /// The condition that ends its run.
  std::function<std::function<bool()>(const ompl::base::Planner&, const OmplBudget&, const OmplProfiler&)> done;
};

/// A planner of type P on pdef, on nncd's backend if asked.
template <class P>
ompl::base::PlannerPtr make_planner(const ompl::base::ProblemDefinitionPtr& pdef, const OmplBudget&, bool on_nncd) {
  auto planner = std::make_shared<P>(pdef->getSpaceInformation());
  planner->setProblemDefinition(pdef);
  if (on_nncd) use_nncd_nearest_neighbors(*planner);
  return planner;
}

/// The peers, one entry each; PRMstar and RRTstar also on nncd's kd_tree.
inline const std::vector<OmplPeer>& ompl_peers() {
  namespace og = ompl::geometric;
  static const std::vector<OmplPeer> peers = [] {
    const auto milestones = [](std::size_t OmplBudget::*field, std::size_t extra) {
      return [field, extra](const ompl::base::Planner&, const OmplBudget& b, const OmplProfiler& profiler) {
        return std::function<bool()>([&profiler, n = b.*field + extra] { return profiler.nn_adds() >= n; });
      };
    };
    const OmplPeer prm{"PRMstar", false, make_planner<og::PRMstar>, milestones(&OmplBudget::vertices, 0)};
    const OmplPeer rrt{"RRTstar", false, make_planner<og::RRTstar>,
                       [](const ompl::base::Planner& p, const OmplBudget& b, const OmplProfiler&) {
                         return std::function<bool()>(
                             [&p, n = b.samples] { return static_cast<const og::RRTstar&>(p).numIterations() >= n; });
                       }};
    std::vector<OmplPeer> out = {
        prm,
        {"LazyPRMstar", false, make_planner<og::LazyPRMstar>, milestones(&OmplBudget::samples, 2)},
        rrt,
        {"LBTRRT", false, make_planner<OmplLbtRrt>,
         [](const ompl::base::Planner& p, const OmplBudget& b, const OmplProfiler&) {
           return std::function<bool()>(
               [&p, n = b.samples] { return static_cast<const OmplLbtRrt&>(p).iterations() >= n; });
         }},
        {"FMT", false,
         [](const ompl::base::ProblemDefinitionPtr& pdef, const OmplBudget& b, bool) -> ompl::base::PlannerPtr {
           auto planner = std::make_shared<OmplFmt>(pdef->getSpaceInformation());
           planner->setProblemDefinition(pdef);
           planner->setNumSamples(static_cast<unsigned>(b.vertices > 2 ? b.vertices - 2 : 1));
           planner->setExtendedFMT(false);  // see the header comment
           return planner;
         },
         [](const ompl::base::Planner&, const OmplBudget&, const OmplProfiler&) {
           return std::function<bool()>([] { return false; });
         }},
    };
    for (OmplPeer nncd : {prm, rrt}) {  // the backend: NNCD_BACKEND, else the default, auto (as for a user)
      nncd.name += "_nncd";
      nncd.on_nncd = true;
      out.push_back(std::move(nncd));
    }
    return out;
  }();
  return peers;
}

/// What an OMPL run is set up on, built once per scenario.
struct OmplProblem {
  ompl::base::StateSpacePtr space;  // bounded, set up (make_ompl_problem_space)
  std::vector<double> start, goal;  // nncd layout
};

/// A run's summary (an nncd run's too, so both report alike).
struct RunOutcome {
  Profile profile;
  bool solved = false;
  double cost = 0.0;         // path length; 0 when not solved
  std::size_t vertices = 0;  // points in the planner's NN structure at the end
};

namespace detail {

inline ompl::base::ScopedState<> ompl_state(const ompl::base::StateSpacePtr& space, const std::vector<double>& x) {
  ompl::base::ScopedState<> s(space);
  copy_to_ompl(*space, x.data(), s.get());
  return s;
}

/// Solved: an exact solution (ompl_exact_solution).
inline void read_solution(const ompl::base::ProblemDefinition& pdef, RunOutcome& out) {
  if (const auto* path = ompl_exact_solution(pdef)) {
    out.solved = true;
    out.cost = path->length();
  }
}

}  // namespace detail

/// One profiled run of `peer` with CD by `checker` (probed on `probes` for
/// the batch decision, as the nncd side), LP at resolution 0.01 of the
/// space's maximum extent. Inside a benchmark loop, `timer` (a
/// benchmark::State) runs only for the solve() call.
template <class Timer>
RunOutcome run_ompl_peer(const OmplPeer& peer, const OmplProblem& problem, Checker& checker,
                         std::span<const double> probes, const OmplBudget& budget, Timer& timer) {
  namespace ob = ompl::base;
  timer.PauseTiming();
  Profiler profiler(true);
  TimedChecker cd(checker, profiler, probes);
  auto si = std::make_shared<ob::SpaceInformation>(problem.space);
  si->setStateValidityChecker(std::make_shared<TimedValidityChecker>(si, cd));
  si->setStateValidityCheckingResolution(0.01);
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(detail::ompl_state(problem.space, problem.start),
                              detail::ompl_state(problem.space, problem.goal));
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(0.0));
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner = peer.make(pdef, budget, peer.on_nncd);
  RunOutcome out;
  {
    OmplProfiler instrumented(*planner, &profiler);
    const ob::PlannerTerminationCondition ptc(peer.done(*planner, budget, instrumented));
    timer.ResumeTiming();
    profiler.start();
    planner->solve(ptc);
    timer.PauseTiming();
    profiler.stop();
    out.profile = profiler.profile();
    out.vertices = instrumented.nn_size();
  }
  detail::read_solution(*pdef, out);
  planner.reset();  // frees the roadmap with the clock paused
  pdef.reset();
  si.reset();
  timer.ResumeTiming();
  return out;
}

}  // namespace nncd::peers
