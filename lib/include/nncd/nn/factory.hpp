#pragma once
// Every NN backend by name, for any dispatched space: what the CLI, the
// planners, the benchmarks and the OMPL adapter choose at run time. Each
// backend is one registry entry (lib/src/nn/backends/<name>.cpp) compiled
// once for every type of DispatchedSpaces, so includers of this header pay
// for no backend (docs/DESIGN.md, "The registry").
//
// Capabilities of a backend entry: "exact" or "approximate"; the queries it
// answers, "nearest", "knn", "within", "all_pairs"; "insert" and "remove"
// when it grows and shrinks one state at a time; "scan" when every query
// reads every state (the oracle); "self_join" when all pairs is one
// traversal of the structure, not n radius queries; "rebuilds" when the
// first query after an insert or remove rebuilds the structure (a tree
// planner's pattern costs O(n^2 log n)); "default" on the one
// backend a caller gets when it names none.

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/nn/index.hpp"
#include "nncd/space/dispatch.hpp"

namespace nncd {

template <class S>
using IndexMaker = std::unique_ptr<NearestNeighbors> (*)(const S& space, const StateStore& store,
                                                         const ResolvedOptions& options);

struct NnBackendEntry {
  ComponentInfo info;
  PerSpace<IndexMaker> make;
};

/// Every backend, in the order `nncd list` shows them.
const Registry<NnBackendEntry>& nn_backends();

/// The backend of a caller that names none (`nncd nn`, `nncd plan`, the
/// OMPL adapter): the entry marked "default".
const std::string& default_nn_backend();

/// The names make_index() accepts.
const std::vector<std::string>& nn_backend_names();

/// A new, empty index of the named backend over `store`, its options checked
/// against the entry's schema; an unknown name, a bad option or a backend that
/// cannot serve the space throws InputError saying why.
template <Space S>
std::unique_ptr<NearestNeighbors> make_index(std::string_view backend, const S& space, const StateStore& store,
                                             const ComponentOptions& options = {}) {
  const NnBackendEntry& entry = nn_backends().at(backend);
  const ResolvedOptions resolved(entry.info, options);
  try {
    return entry.make.template get<S>()(space, store, resolved);
  } catch (const std::invalid_argument& e) {  // a backend's constructor refusing the space or store
    throw InputError("NN backend " + entry.info.name + ": " + e.what());
  }
}

/// `options` with radius=r added when the backend's schema has a radius and
/// none was given: how a caller that knows its R-NN radius configures any
/// backend (random_grid is built for one radius; the others take none).
ComponentOptions with_radius(std::string_view backend, ComponentOptions options, double radius);

}  // namespace nncd
