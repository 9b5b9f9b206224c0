#include "nncd/nn/factory.hpp"

#include <stdexcept>

#include "nncd/core/error.hpp"
#include "nncd/nn/linear.hpp"
#include "nncd/space/dispatch.hpp"

namespace nncd {

const std::vector<std::string>& nn_backend_names() {
  static const std::vector<std::string> names = {"linear", "kd_tree", "gnat", "cgal_kd", "random_grid"};
  return names;
}

template <Space S>
std::unique_ptr<NearestNeighbors> make_index(std::string_view backend, const S& space, const StateStore& store,
                                             const NnBackendOptions& options) {
  try {
    if (backend == "linear") return std::make_unique<LinearIndex<S>>(space, store);
    if (backend == "kd_tree") return std::make_unique<KdTree<S>>(space, store, options.kd_tree);
    if (backend == "gnat") return std::make_unique<Gnat<S>>(space, store, options.gnat);
    if (backend == "cgal_kd") return std::make_unique<CgalKdTree<S>>(space, store, options.cgal_kd);
    if (backend == "random_grid") {
      if (!(options.random_grid.radius > 0.0))
        throw InputError("random_grid is built for one radius: give it one (an R-NN or all-pairs radius > 0)");
      return std::make_unique<RandomGrid<S>>(space, store, options.random_grid);
    }
  } catch (const std::invalid_argument& e) {
    throw InputError("NN backend " + std::string(backend) + ": " + e.what());
  }
  std::string known;
  for (const std::string& name : nn_backend_names()) known += (known.empty() ? "" : ", ") + name;
  throw InputError("unknown NN backend '" + std::string(backend) + "' (expected one of: " + known + ")");
}

#define NNCD_INSTANTIATE_MAKE_INDEX(S)                                                                    \
  template std::unique_ptr<NearestNeighbors> make_index<S>(std::string_view, const S&, const StateStore&, \
                                                           const NnBackendOptions&);
NNCD_FOR_EACH_DISPATCHED_SPACE(NNCD_INSTANTIATE_MAKE_INDEX)
#undef NNCD_INSTANTIATE_MAKE_INDEX

}  // namespace nncd
