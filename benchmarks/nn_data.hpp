#pragma once
// Data sets for the NN benchmarks: n uniform states of a space and a pool of
// query states, built once per (space, n) and kept while the benchmarks of
// that group run, plus the r_n and k_n the planners would use. One data set
// lives at a time (they are registered grouped); under random interleaving
// the groups alternate and a set is built again each time its group comes
// back, as a new object: whatever keeps a reference into a set keys it by
// its `generation`, never by (space, n) alone.

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "nncd/nn/state_store.hpp"
#include "nncd/space/dispatch.hpp"
#include "nncd/volume/radius.hpp"

namespace nncd::bench {

inline constexpr int kQueryPool = 1024;

struct NnDataset {
  std::string spec_text;
  SpaceSpec spec;
  std::vector<Atom> atoms;
  int n = 0;
  StateStore data{1};
  StateStore queries{1};
  std::vector<Id> ids;
  double r_n = 0.0;
  long long k_n = 0;
  std::uint64_t generation = 0;  // distinct for every set built in the process
};

/// A seed from a name (FNV-1a): std::hash is not the same everywhere.
inline std::uint64_t seed_of(const std::string& text, std::uint64_t salt) {
  std::uint64_t h = 1469598103934665603ULL ^ salt;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

inline const NnDataset& nn_dataset(const std::string& spec_text, int n) {
  static std::unique_ptr<NnDataset> current;
  static std::uint64_t built = 0;
  if (current && current->spec_text == spec_text && current->n == n) return *current;
  current.reset();  // free the previous group first
  auto d = std::make_unique<NnDataset>();
  d->spec_text = spec_text;
  d->spec = parse_space_spec(spec_text);
  d->atoms = d->spec.atoms();
  d->n = n;
  d->generation = ++built;
  with_space(d->spec, [&](const auto& space) {
    Rng rng(seed_of(spec_text, static_cast<std::uint64_t>(n)));
    std::vector<double> x(space.state_size());
    d->data = StateStore(space.state_size());
    d->queries = StateStore(space.state_size());
    d->data.reserve(n);
    for (int i = 0; i < n; ++i) {
      space.sample(rng, x.data());
      d->ids.push_back(d->data.add(x.data()));
    }
    for (int i = 0; i < kQueryPool; ++i) {
      space.sample(rng, x.data());
      d->queries.add(x.data());
    }
  });
  d->r_n = connection_radius(d->atoms, n, 1.0).r_n;
  d->k_n = k_n(dimension_of(d->atoms), n);
  current = std::move(d);
  return *current;
}

}  // namespace nncd::bench
