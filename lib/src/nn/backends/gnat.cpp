// nncd's GNAT (nn/gnat.hpp), OMPL's structure with OMPL's defaults.
#include "nncd/nn/gnat.hpp"
#include "maker.hpp"

namespace nncd {
namespace {

template <class S>
std::unique_ptr<NearestNeighbors> make(const S& space, const StateStore& store, const ResolvedOptions& o) {
  GnatOptions options;
  options.degree = static_cast<int>(o.integer("degree"));
  options.min_degree = static_cast<int>(o.integer("min_degree"));
  options.max_degree = static_cast<int>(o.integer("max_degree"));
  options.max_num_pts_per_leaf = static_cast<int>(o.integer("max_num_pts_per_leaf"));
  options.removed_cache_size = static_cast<int>(o.integer("removed_cache_size"));
  options.rebalancing = o.choice("rebalancing") == "on";
  options.seed = static_cast<std::uint64_t>(o.integer("seed"));
  return std::make_unique<Gnat<S>>(space, store, options);
}

}  // namespace

NnBackendEntry gnat_backend() {
  using T = OptionSpec::Type;
  return {{"gnat",
           "nncd's GNAT (OMPL's structure and defaults; needs only the metric)",
           {"exact", "nearest", "knn", "within", "all_pairs", "insert", "remove"},
           {{"degree", T::kInt, "children of the root when it splits", 2, 1 << 16, false, {}, "8"},
            {"min_degree", T::kInt, "least children of a node", 2, 1 << 16, false, {}, "4"},
            {"max_degree", T::kInt, "most children of a node", 2, 1 << 16, false, {}, "12"},
            {"max_num_pts_per_leaf", T::kInt, "a leaf splits above this many states", 1, 1 << 20, false, {}, "50"},
            {"removed_cache_size", T::kInt, "removed pivots kept before a rebuild", 0, 1 << 30, false, {}, "500"},
            {"rebalancing", T::kChoice, "rebuild whenever the size doubles", 0, 0, false, {"on", "off"}, "on"},
            {"seed", T::kInt, "first centre of every k-centres split", 0, 9007199254740992.0, false, {}, "1"}}},
          NNCD_INDEX_MAKERS(make)};
}

}  // namespace nncd
