#include "nn_backends.hpp"

#include <string_view>

#include "nncd/nn/factory.hpp"
#include "peers/nanoflann_index.hpp"
#include "peers/ompl_gnat_index.hpp"
#include "peers/rnn_all_pairs.hpp"

namespace nncd::bench {

namespace {
constexpr std::string_view kRnnSuffix = "_rnn";
}  // namespace

std::string rnn_baseline_of(const std::string& bench_backend) {
  if (bench_backend.size() <= kRnnSuffix.size() || !bench_backend.ends_with(kRnnSuffix)) return "";
  const std::string base = bench_backend.substr(0, bench_backend.size() - kRnnSuffix.size());
  return nn_backends().find(base) != nullptr ? base : "";
}

const std::vector<std::string>& bench_backends() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all = nn_backend_names();
    for (const NnBackendEntry& e : nn_backends().entries())
      if (e.info.has("exact") && e.info.has("self_join")) all.push_back(e.info.name + std::string(kRnnSuffix));
    all.push_back("ompl_gnat");
    all.push_back("nanoflann");
    return all;
  }();
  return names;
}

bool backend_applies(const std::string& backend, const std::string& spec, bool needs_nearest) {
  if (backend == "nanoflann")
    return spec.size() > 1 && spec[0] == 'R' && spec.find_first_not_of("0123456789", 1) == std::string::npos;
  if (const NnBackendEntry* entry = nn_backends().find(backend)) return !needs_nearest || entry->info.has("nearest");
  if (!rnn_baseline_of(backend).empty()) return false;  // registered for all pairs only (bench_nn.cpp)
  return true;
}

std::unique_ptr<NearestNeighbors> make_bench_index(const std::string& backend, const NnDataset& data) {
  return with_space(data.spec, [&](const auto& space) -> std::unique_ptr<NearestNeighbors> {
    using S = std::decay_t<decltype(space)>;
    if (backend == "ompl_gnat") return std::make_unique<peers::OmplGnatIndex<S>>(space, data.data, data.spec);
    if (backend == "nanoflann") return std::make_unique<peers::NanoflannIndex>(space.state_size(), data.data);
    if (backend == kAutoScan) {  // auto that never tries a tree: its bounded scan alone
      ComponentOptions scan_only;
      scan_only.set("min_tree_size", 1 << 30);
      return make_index("auto", space, data.data, scan_only);
    }
    if (const std::string base = rnn_baseline_of(backend); !base.empty())
      return std::make_unique<RnnAllPairs>(make_index(base, space, data.data));
    // A backend built for one radius (random_grid) is built for the one it answers.
    return make_index(backend, space, data.data, with_radius(backend, {}, data.r_n));
  });
}

}  // namespace nncd::bench
