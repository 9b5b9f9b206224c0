#pragma once
// Every planner by name (docs/DESIGN.md, "The registry"). A planner is a
// function template with the common signature (planner(space, start, goal,
// nn, store, cd, lp, options, time_graph)); its header ends with a
// descriptor {name, info(), run(...)}, and the list below registers it:
// `nncd plan`, bench's Chi/ family and `nncd list` read it from here.
//
// Capabilities: "tree" (grows from the start one iteration at a time: takes
// iterations, range and the new-state check; needs nearest queries) or
// "batch" (a set of samples first; takes the neighbourhood query, all pairs
// or per vertex); "nn_on_demand" (a batch planner that asks a vertex's
// neighbourhood only when it reaches the vertex: its auto neighbourhoods
// are per vertex, planner/options.hpp).

#include <string_view>
#include <tuple>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/planner/fmt_star.hpp"
#include "nncd/planner/lazy_sprm_star.hpp"
#include "nncd/planner/lbt_rrt.hpp"
#include "nncd/planner/mplb.hpp"
#include "nncd/planner/rrt_star.hpp"
#include "nncd/planner/sprm_star.hpp"
#include "nncd/space/dispatch.hpp"

namespace nncd {

/// The registered planners, in the order `nncd list` shows them.
using Planners =
    TypeList<SprmStarPlanner, LazySprmStarPlanner, RrtStarPlanner, LbtRrtPlanner, FmtStarPlanner, MplbPlanner>;

struct PlannerEntry {
  ComponentInfo info;
};

namespace planner_detail {
template <class... P>
Registry<PlannerEntry> make_registry(TypeList<P...>) {
  return Registry<PlannerEntry>("planner", {PlannerEntry{P::info()}...});
}
template <class F, class... P>
decltype(auto) with_planner(TypeList<P...>, std::string_view name, F&& f) {
  using Result = decltype(f(std::tuple_element_t<0, std::tuple<P...>>{}));
  Result result{};
  const bool found = ((name == P::name ? (result = f(P{}), true) : false) || ...);
  if (!found) throw std::logic_error("planner '" + std::string(name) + "' is registered but not in Planners");
  return result;
}
}  // namespace planner_detail

inline const Registry<PlannerEntry>& planners() {
  static const Registry<PlannerEntry> registry = planner_detail::make_registry(Planners{});
  return registry;
}

/// Calls f(descriptor) for the named planner (InputError for an unknown
/// name): f runs it as descriptor.run(space, start, goal, ...).
template <class F>
decltype(auto) with_planner(std::string_view name, F&& f) {
  planners().at(name);
  return planner_detail::with_planner(Planners{}, name, std::forward<F>(f));
}

/// One default-constructed descriptor of every planner.
inline auto planner_descriptors() {
  return []<class... P>(TypeList<P...>) { return std::tuple<P...>{}; }(Planners{});
}

}  // namespace nncd
