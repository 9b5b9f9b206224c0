// CGAL's Kd_tree with nncd's distance (nn/cgal_kd.hpp).
#include "nncd/nn/cgal_kd.hpp"
#include "maker.hpp"

namespace nncd {
namespace {

template <class S>
std::unique_ptr<NearestNeighbors> make(const S& space, const StateStore& store, const ResolvedOptions& o) {
  CgalKdOptions options;
  options.bucket_size = static_cast<int>(o.integer("bucket_size"));
  return std::make_unique<CgalKdTree<S>>(space, store, options);
}

}  // namespace

NnBackendEntry cgal_kd_backend() {
  return {{"cgal_kd",
           "CGAL's Kd_tree with nncd's distance (rebuilt on change)",
           {"exact", "nearest", "knn", "within", "all_pairs", "insert", "remove", "rebuilds"},
           {{"bucket_size",
             OptionSpec::Type::kInt,
             "most points in a leaf (CGAL's default 10)",
             1,
             1 << 20,
             false,
             {},
             "10"}}},
          NNCD_INDEX_MAKERS(make)};
}

}  // namespace nncd
