// auto: the linear scan while small, nncd's kd-tree once it pays
// (nn/auto_index.hpp).
#include "maker.hpp"
#include "nncd/core/format.hpp"
#include "nncd/nn/auto_index.hpp"

namespace nncd {
namespace {

template <class S>
std::unique_ptr<NearestNeighbors> make(const S& space, const StateStore& store, const ResolvedOptions& o) {
  AutoOptions options;
  options.crossover_scale = o.real("crossover_scale");
  options.crossover_exponent = o.real("crossover_exponent");
  options.min_tree_size = static_cast<int>(o.integer("min_tree_size"));
  options.tree.leaf_size = static_cast<int>(o.integer("leaf_size"));
  return std::make_unique<AutoIndex<S>>(space, store, options);
}

}  // namespace

NnBackendEntry auto_backend() {
  const AutoOptions defaults;
  return {{"auto",
           "the linear scan below n* = max(min_tree_size, crossover_scale 2^(crossover_exponent d)) states, a kd-tree "
           "above",
           {"exact", "nearest", "knn", "within", "all_pairs", "self_join", "insert", "remove", "default"},
           {{"crossover_scale",
             OptionSpec::Type::kReal,
             "n* / 2^(crossover_exponent d) (tools/calibrate_auto.py)",
             0,
             1e12,
             true,
             {},
             format_number(defaults.crossover_scale)},
            {"crossover_exponent",
             OptionSpec::Type::kReal,
             "log2 n* per dimension (tools/calibrate_auto.py)",
             0,
             4,
             false,
             {},
             format_number(defaults.crossover_exponent)},
            {"min_tree_size",
             OptionSpec::Type::kInt,
             "the smallest n* in any dimension",
             1,
             1 << 30,
             false,
             {},
             std::to_string(defaults.min_tree_size)},
            {"leaf_size",
             OptionSpec::Type::kInt,
             "most states in a kd-tree leaf",
             1,
             1 << 20,
             false,
             {},
             std::to_string(defaults.tree.leaf_size)}}},
          NNCD_INDEX_MAKERS(make)};
}

}  // namespace nncd
