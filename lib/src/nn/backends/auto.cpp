// auto: the linear scan while small, nncd's kd-tree once it pays, per kind
// of query (nn/auto_index.hpp).
#include "maker.hpp"
#include "nncd/core/format.hpp"
#include "nncd/nn/auto_index.hpp"

namespace nncd {
namespace {

template <class S>
std::unique_ptr<NearestNeighbors> make(const S& space, const StateStore& store, const ResolvedOptions& o) {
  AutoOptions options;
  options.min_tree_size = static_cast<int>(o.integer("min_tree_size"));
  options.probe_queries = static_cast<int>(o.integer("probe_queries"));
  options.plane_node_cost = o.real("plane_node_cost");
  options.box_node_cost = o.real("box_node_cost");
  options.bound_cost = o.real("bound_cost");
  options.l2_bound_cost = o.real("l2_bound_cost");
  options.tree.leaf_size = static_cast<int>(o.integer("leaf_size"));
  return std::make_unique<AutoIndex<S>>(space, store, options);
}

OptionSpec real_option(const char* name, const char* doc, double value) {
  return {name, OptionSpec::Type::kReal, doc, 0, 1e6, false, {}, format_number(value)};
}
OptionSpec int_option(const char* name, const char* doc, int lo, int hi, int value) {
  return {name, OptionSpec::Type::kInt, doc, double(lo), double(hi), false, {}, std::to_string(value)};
}

}  // namespace

NnBackendEntry auto_backend() {
  const AutoOptions defaults;
  return {
      {"auto",
       "per kind of query, the linear scan, and from min_tree_size states a trial kd-tree that stays for the kinds on "
       "trial if its counted work on their next probe_queries queries is below the scan's (else tried again at twice "
       "the size); kinds asked together are decided together",
       {"exact", "nearest", "knn", "within", "all_pairs", "self_join", "insert", "remove", "default"},
       {int_option("min_tree_size", "the size of the first trial tree", 1, 1 << 30, defaults.min_tree_size),
        int_option("probe_queries", "the queries a trial tree answers before auto decides", 1, 1 << 20,
                   defaults.probe_queries),
        real_option("plane_node_cost",
                    "a kd-tree node visit bounded by split planes costs this many distance evaluations "
                    "(tools/calibrate_auto.py)",
                    defaults.plane_node_cost),
        real_option("box_node_cost",
                    "a node visit bounded by tight boxes (spaces with SO(3)) costs this / (state size + 6) distance "
                    "evaluations (tools/calibrate_auto.py)",
                    defaults.box_node_cost),
        real_option("bound_cost",
                    "a state of the scan's bounding pass (products with SO(3)), in distance evaluations "
                    "(tools/calibrate_auto.py)",
                    defaults.bound_cost),
        real_option("l2_bound_cost",
                    "a state of the scan's bounding pass in R^d (squared distances), in distance evaluations "
                    "(tools/calibrate_auto.py)",
                    defaults.l2_bound_cost),
        int_option("leaf_size", "most states in a kd-tree leaf", 1, 1 << 20, defaults.tree.leaf_size)}},
      NNCD_INDEX_MAKERS(make)};
}

}  // namespace nncd
