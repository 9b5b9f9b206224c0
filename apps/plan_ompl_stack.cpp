// `nncd plan --stack ompl` (plan_ompl_stack.hpp). Without OMPL in the build
// it says so; with it, one OMPL run set up as nncd/ompl/planners.hpp says.

#include "plan_ompl_stack.hpp"

#include "nncd/core/error.hpp"
#include "nncd/space/spec.hpp"

#ifdef NNCD_CLI_HAVE_OMPL
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "nncd/ompl/collision_checker.hpp"
#include "nncd/ompl/planners.hpp"
#include "nncd/ompl/problem.hpp"
#include "nncd/profile/record.hpp"
#endif

namespace nncd::cli {

#ifndef NNCD_CLI_HAVE_OMPL

bool have_ompl_stack() { return false; }

void check_ompl_stack_request(const OmplStackRequest&) {
  throw InputError("--stack ompl: this nncd was built without OMPL (install libompl-dev and rebuild)");
}

nlohmann::ordered_json plan_on_ompl_stack(const Problem&, std::shared_ptr<Checker>, const OmplStackRequest& request) {
  check_ompl_stack_request(request);
  return {};
}

#else

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// OMPL seeds every RNG it creates from one process-wide generator: seeded
// here, before the run creates any, the same seed gives the same run. A
// second run in one process (tests) re-seeds it; OMPL reports that as an
// error it then ignores, which is kept off stderr.
void seed_ompl(std::uint64_t seed) {
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967291ULL) + 1);  // OMPL refuses 0
  ompl::msg::setLogLevel(level);
}

OmplStackSettings settings_of(const OmplStackRequest& request) {
  return {request.n, request.connection, request.eta, request.range, request.nncd_backend};
}

}  // namespace

bool have_ompl_stack() { return true; }

void check_ompl_stack_request(const OmplStackRequest& request) {
  check_ompl_stack_settings(ompl_stack_planner(request.planner), settings_of(request));
}

nlohmann::ordered_json plan_on_ompl_stack(const Problem& problem, std::shared_ptr<Checker> checker,
                                          const OmplStackRequest& request) {
  check_ompl_stack_request(request);
  const OmplStackPlanner& entry = ompl_stack_planner(request.planner);
  // Info messages would go to stdout, which carries the record.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  seed_ompl(request.seed);

  auto si = std::make_shared<ob::SpaceInformation>(make_ompl_problem_space(problem));
  use_nncd_collision_checker(si, problem, std::move(checker), request.per_motion_margins);
  // Ours, before the profiler decorates it: the margins it used.
  const auto motion_validator = std::dynamic_pointer_cast<OmplSceneMotionValidator>(si->getMotionValidator());
  si->setStateValidityCheckingResolution(request.resolution);
  si->setup();
  const ob::ProblemDefinitionPtr pdef = make_ompl_problem_definition(si, problem);
  // A threshold no path meets: the planner runs its whole budget.
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(0.0));
  pdef->setOptimizationObjective(objective);

  const ob::PlannerPtr planner = make_ompl_stack_planner(entry, pdef, settings_of(request));

  nlohmann::ordered_json json;
  OmplProfiler profiler(*planner);
  ob::PlannerTerminationCondition ptc(ompl_stack_budget(entry, *planner, request.n, profiler));
  if (request.time_limit_s > 0.0)
    ptc = ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(request.time_limit_s));
  const ob::PlannerStatus status = profiler.solve(ptc);

  bool solved = false;
  double cost = 0.0;
  std::vector<std::vector<double> > path;
  if (const og::PathGeometric* p = ompl_exact_solution(*pdef)) {
    solved = true;
    cost = p->length();
    for (std::size_t i = 0; i < p->getStateCount(); ++i) {
      std::vector<double> x(static_cast<std::size_t>(problem.state_size()));
      copy_from_ompl(*si->getStateSpace(), p->getState(static_cast<unsigned>(i)), problem.state_size(), x.data());
      path.push_back(std::move(x));
    }
  }
  json["planner"] = request.planner;
  json["ompl_planner"] = entry.ompl_name;
  json["scenario"] = problem.name;
  json["dimension"] = dimension_of(parse_space_spec(problem.space()).atoms());
  json["n"] = request.n;
  if (entry.tree) json["iterations"] = request.n;
  json["budget"] = entry.budget;
  json["status"] = status.asString();
  json["solved"] = solved;
  json["cost"] = solved ? nlohmann::json(cost) : nlohmann::json(nullptr);
  json["path"] = path;
  json["connect"] = connection_name(request.connection);
  if (const std::string radius = ompl_stack_radius(entry, settings_of(request)); !radius.empty()) {
    json["radius_rule"] = radius;  // eq1: nncd's rule (ompl/radius_connection.hpp); ompl: the planner's own
    if (radius == "eq1") json["eta"] = request.eta.value_or(1.0);
  }
  if (entry.tree) json["new_state_check"] = "in-motion";  // DiscreteMotionValidator checks it in checkMotion
  json["nn_backend"] = request.nncd_backend.empty() ? "ompl_gnat" : request.nncd_backend;
  json["nn_structure"] = profiler.nn_backend();
  json["checker"] = request.checker_name;
  json["vertices"] = profiler.nn_size();
  // The roadmap planners' edges (LazyPRMstar's include those it never checked).
  if (const auto* prm = dynamic_cast<const og::PRM*>(planner.get()))
    json["edges"] = prm->edgeCount();
  else if (const auto* lazy = dynamic_cast<const og::LazyPRM*>(planner.get()))
    json["edges"] = lazy->edgeCount();
  json["margin"] = request.margin;
  if (request.per_motion_margins && motion_validator) json["sweep_margin_max"] = motion_validator->largest_margin();
  json["stack"] = "ompl";
  write_profile(profiler.profile(), json);
  return json;
}

#endif

}  // namespace nncd::cli
