// nncd's kd-tree (nn/kd_tree.hpp).
#include "nncd/nn/kd_tree.hpp"
#include "maker.hpp"

namespace nncd {
namespace {

template <class S>
std::unique_ptr<NearestNeighbors> make(const S& space, const StateStore& store, const ResolvedOptions& o) {
  KdTreeOptions options;
  options.leaf_size = static_cast<int>(o.integer("leaf_size"));
  const std::string& bounds = o.choice("bounds");
  options.bounds = bounds == "split_planes"  ? KdBounds::kSplitPlanes
                   : bounds == "tight_boxes" ? KdBounds::kTightBoxes
                                             : KdBounds::kAuto;
  return std::make_unique<KdTree<S>>(space, store, options);
}

}  // namespace

NnBackendEntry kd_tree_backend() {
  return {{"kd_tree",
           "nncd's kd-tree over weighted, wrapped and quaternion coordinates (dynamic)",
           {"exact", "nearest", "knn", "within", "all_pairs", "self_join", "insert", "remove"},
           {{"leaf_size", OptionSpec::Type::kInt, "most states in a leaf", 1, 1 << 20, false, {}, "12"},
            {"bounds",
             OptionSpec::Type::kChoice,
             "node bounds: split planes, tight boxes, or tight boxes iff an SO(3) atom",
             0,
             0,
             false,
             {"auto", "split_planes", "tight_boxes"},
             "auto"}}},
          NNCD_INDEX_MAKERS(make)};
}

}  // namespace nncd
