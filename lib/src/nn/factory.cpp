// The NN backend registry: one line per backend (docs/DESIGN.md, "The
// registry"); each entry lives in backends/<name>.cpp.
#include "nncd/nn/factory.hpp"

namespace nncd {

#define NNCD_NN_BACKENDS(X) X(linear) X(kd_tree) X(gnat) X(cgal_kd) X(random_grid) X(auto)

#define NNCD_DECLARE_BACKEND(name) NnBackendEntry name##_backend();
NNCD_NN_BACKENDS(NNCD_DECLARE_BACKEND)
#undef NNCD_DECLARE_BACKEND

const Registry<NnBackendEntry>& nn_backends() {
#define NNCD_LIST_BACKEND(name) name##_backend(),
  static const Registry<NnBackendEntry> registry("NN backend", {NNCD_NN_BACKENDS(NNCD_LIST_BACKEND)});
#undef NNCD_LIST_BACKEND
  return registry;
}

const std::string& default_nn_backend() { return nn_backends().default_entry().info.name; }

const std::vector<std::string>& nn_backend_names() {
  static const std::vector<std::string> names = nn_backends().names();
  return names;
}

ComponentOptions with_radius(std::string_view backend, ComponentOptions options, double radius) {
  if (nn_backends().at(backend).info.option("radius") != nullptr && !options.has("radius"))
    options.set("radius", radius);
  return options;
}

std::string_view nn_query_capability(NnQuery query) {
  switch (query) {
    case NnQuery::kNearest:
      return "nearest";
    case NnQuery::kNearestK:
      return "knn";
    case NnQuery::kWithin:
      return "within";
    case NnQuery::kAllPairs:
      return "all_pairs";
    case NnQuery::kInsert:
      return "insert";
    case NnQuery::kRemove:
      return "remove";
  }
  return "?";
}

}  // namespace nncd
