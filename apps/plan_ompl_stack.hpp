#pragma once
// `nncd plan --stack ompl`: the same experiment on OMPL's planner (the
// paper's software stack), OMPL's NN structure or an nncd backend, OMPL's
// motion validator and an nncd checker, profiled as nncd's planners are
// (nncd/ompl/planners.hpp says which OMPL planner each nncd planner is and
// what n counts there). The record has `nncd plan`'s keys and "stack": "ompl".

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "nncd/collision/checker.hpp"
#include "nncd/planner/options.hpp"
#include "nncd/scenario/problem.hpp"

namespace nncd::cli {

struct OmplStackRequest {
  std::string planner;  // nncd's name (rrt_star)
  std::size_t n = 1000;
  Connection connection = Connection::kKNearest;  // OMPL's default
  std::optional<double> eta;                      // --eta: Eq. 1's, for nncd's R-NN rule on roadmap planners
  std::string nncd_backend;                       // empty: OMPL's own structure
  double resolution = 0.01;                       // OMPL's state validity checking resolution
  double range = 0.0;                             // 0: OMPL's default
  double time_limit_s = 0.0;                      // 0: none
  std::uint64_t seed = 1;
  std::string checker_name;
  double margin = 0.0;
  bool per_motion_margins = false;  // --inflate's per-motion margins (ompl/collision_checker.hpp)
};

/// True when this nncd was built with OMPL.
bool have_ompl_stack();

/// Throws InputError for what OMPL's side cannot run (a planner without an
/// OMPL counterpart, R-NN on a K-NN-only planner, the heuristic or eta where
/// R-NN is OMPL's own), before any work.
void check_ompl_stack_request(const OmplStackRequest& request);

/// Runs it on `problem` with `checker` underneath; the run's record.
nlohmann::ordered_json plan_on_ompl_stack(const Problem& problem, std::shared_ptr<Checker> checker,
                                          const OmplStackRequest& request);

}  // namespace nncd::cli
