// The linear scan: the oracle every other backend is tested against.
#include "nncd/nn/linear.hpp"
#include "maker.hpp"

namespace nncd {
namespace {

template <class S>
std::unique_ptr<NearestNeighbors> make(const S& space, const StateStore& store, const ResolvedOptions&) {
  return std::make_unique<LinearIndex<S>>(space, store);
}

}  // namespace

NnBackendEntry linear_backend() {
  return {{"linear",
           "the oracle: every distance, O(n) per query",
           {"exact", "scan", "nearest", "knn", "within", "all_pairs", "insert", "remove"},
           {}},
          NNCD_INDEX_MAKERS(make)};
}

}  // namespace nncd
