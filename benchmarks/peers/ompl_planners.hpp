#pragma once
// OMPL 1.5's planners as the Chi family's peers: one entry per planner says
// how to build it with the timed NN (ompl_timed.hpp) and when its run ends,
// and run_ompl_peer() runs one, profiled the way an nncd planner run is.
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
// NN: each gets the timed form of the structure SelfConfig picks for it on
// a metric space, GNATNoThreadSafety with OMPL's defaults (PRM clears its
// multithreaded flag while asking, so it gets that one too). Every planner
// but FMT has setNearestNeighbors<>() in 1.5.2 (PRM and LazyPRM then need
// their distance function set, RoadmapPeer); FMT has none, but its setup()
// keeps an nn_ already set, so a subclass sets the timed one first.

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
#include "nncd/profile/profile.hpp"
#include "peers/ompl_timed.hpp"

namespace nncd::peers {

/// What one run may build (see the header comment).
struct OmplBudget {
  std::size_t samples = 0;   // n: samples drawn / iterations
  std::size_t vertices = 0;  // the matched roadmap size, start and goal included
};

/// A planner ready to solve, and the condition that ends its run.
struct OmplPlannerRun {
  ompl::base::PlannerPtr planner;
  std::function<bool()> done;
};

struct OmplPeer {
  std::string name;  // the benchmark's variant is "ompl_" + name
  std::function<OmplPlannerRun(const ompl::base::SpaceInformationPtr&, const OmplBudget&, const OmplRunScope&)>
      make;
};

/// PRM (so PRMstar) and LazyPRM (so LazyPRMstar) in 1.5.2 give an NN
/// structure set by setNearestNeighbors<>() no distance function: their
/// setup() sets it only on the structure it creates itself (a first query
/// then throws std::bad_function_call). This sets it as that code does.
template <class P>
class RoadmapPeer final : public P {
 public:
  using P::P;
  void setup() override {
    P::setup();
    this->nn_->setDistanceFunction(
        [this](const typename P::Vertex a, const typename P::Vertex b) { return this->distanceFunction(a, b); });
  }
};

/// LBTRRT with its iteration count readable (1.5.2 keeps it protected).
class LbtRrtPeer final : public ompl::geometric::LBTRRT {
 public:
  using LBTRRT::LBTRRT;
  unsigned iterations() const { return iterations_; }
};

/// FMT with the timed NN: set before FMT::setup(), which keeps it.
class FmtPeer final : public ompl::geometric::FMT {
 public:
  using FMT::FMT;
  void setup() override {
    if (!nn_) nn_ = std::make_shared<TimedGnat<Motion*>>();
    FMT::setup();
  }
};

/// A planner of type P with the timed GNAT installed.
template <class P>
std::shared_ptr<P> make_timed(const ompl::base::SpaceInformationPtr& si) {
  auto planner = std::make_shared<P>(si);
  planner->template setNearestNeighbors<TimedGnat>();
  return planner;
}

/// The peers, one entry each.
inline const std::vector<OmplPeer>& ompl_peers() {
  namespace og = ompl::geometric;
  static const std::vector<OmplPeer> peers = {
      {"PRMstar",
       [](const auto& si, const OmplBudget& b, const OmplRunScope& scope) {
         return OmplPlannerRun{make_timed<RoadmapPeer<og::PRMstar>>(si), [&scope, n = b.vertices] { return scope.adds() >= n; }};
       }},
      {"LazyPRMstar",
       [](const auto& si, const OmplBudget& b, const OmplRunScope& scope) {
         return OmplPlannerRun{make_timed<RoadmapPeer<og::LazyPRMstar>>(si),
                               [&scope, n = b.samples + 2] { return scope.adds() >= n; }};
       }},
      {"RRTstar",
       [](const auto& si, const OmplBudget& b, const OmplRunScope&) {
         auto planner = make_timed<og::RRTstar>(si);
         return OmplPlannerRun{planner, [p = planner.get(), n = b.samples] { return p->numIterations() >= n; }};
       }},
      {"LBTRRT",
       [](const auto& si, const OmplBudget& b, const OmplRunScope&) {
         auto planner = make_timed<LbtRrtPeer>(si);
         return OmplPlannerRun{planner, [p = planner.get(), n = b.samples] { return p->iterations() >= n; }};
       }},
      {"FMT",
       [](const auto& si, const OmplBudget& b, const OmplRunScope&) {
         auto planner = std::make_shared<FmtPeer>(si);
         planner->setNumSamples(static_cast<unsigned>(b.vertices > 2 ? b.vertices - 2 : 1));
         planner->setExtendedFMT(false);  // see the header comment
         return OmplPlannerRun{planner, [] { return false; }};
       }},
  };
  return peers;
}

/// What an OMPL run is set up on, built once per scenario.
struct OmplProblem {
  ompl::base::StateSpacePtr space;  // bounded, set up (make_problem_ompl_space)
  std::vector<double> start, goal;  // nncd layout
};

/// A run's summary (an nncd run's too, so both report alike).
struct RunOutcome {
  Profile profile;
  bool solved = false;
  double cost = 0.0;          // path length; 0 when not solved
  std::size_t vertices = 0;   // points in the planner's NN structure at the end
};

namespace detail {

inline ompl::base::ScopedState<> ompl_state(const ompl::base::StateSpacePtr& space, const std::vector<double>& x) {
  ompl::base::ScopedState<> s(space);
  copy_to_ompl(*space, x.data(), s.get());
  return s;
}

/// Solved: a path from the start that ends in the goal (PRM reports an
/// exact path as approximate when the objective is not satisfied).
inline void read_solution(const ompl::base::ProblemDefinition& pdef, RunOutcome& out) {
  if (!pdef.hasSolution()) return;
  const auto* path = dynamic_cast<const ompl::geometric::PathGeometric*>(pdef.getSolutionPath().get());
  if (path == nullptr || path->getStateCount() == 0) return;
  if (!pdef.getGoal()->isSatisfied(path->getState(path->getStateCount() - 1))) return;
  out.solved = true;
  out.cost = path->length();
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
  OmplRunScope scope(profiler);
  TimedChecker cd(checker, profiler, probes);
  auto si = std::make_shared<ob::SpaceInformation>(problem.space);
  si->setStateValidityChecker(std::make_shared<TimedValidityChecker>(si, cd));
  si->setMotionValidator(std::make_shared<OmplTimedMotionValidator>(si, cd, profiler));
  si->setStateValidityCheckingResolution(0.01);
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(detail::ompl_state(problem.space, problem.start),
                              detail::ompl_state(problem.space, problem.goal));
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(0.0));
  pdef->setOptimizationObjective(objective);

  OmplPlannerRun run = peer.make(si, budget, scope);
  run.planner->setProblemDefinition(pdef);
  if (!run.planner->isSetup()) run.planner->setup();
  timer.ResumeTiming();
  profiler.start();
  run.planner->solve(ob::PlannerTerminationCondition(run.done));
  timer.PauseTiming();
  profiler.stop();

  RunOutcome out;
  out.profile = profiler.profile();
  out.vertices = scope.size();
  detail::read_solution(*pdef, out);
  run.planner.reset();  // frees the roadmap with the clock paused
  pdef.reset();
  si.reset();
  timer.ResumeTiming();
  return out;
}

}  // namespace nncd::peers
