#pragma once
// The harness every NN backend is tested with: the same data and queries
// go to the backend and to the linear oracle, and every answer must be
// identical (ids, distances, order), for each space a spec names. Data sets
// carry the hard cases: duplicate states, antipodal quaternions (q and -q),
// angles on both sides of the SO(2) seam, and queries that are stored states.

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <numbers>
#include <string>

#include "nncd/nn/factory.hpp"
#include "nncd/nn/linear.hpp"
#include "nncd/space/dispatch.hpp"
#include "nncd/volume/radius.hpp"

namespace nncd::test {

/// Data of n states with the hard cases mixed in.
template <Space S>
std::vector<double> hard_states(const S& space, const std::vector<Atom>& atoms, int n, std::uint64_t seed) {
  Rng rng(seed);
  const int size = space.state_size();
  std::vector<double> out(static_cast<std::size_t>(n) * size);
  for (int i = 0; i < n; ++i) {
    double* x = out.data() + static_cast<std::size_t>(i) * size;
    const double kind = rng.uniform01();
    if (i > 0 && kind < 0.1) {  // a duplicate of an earlier state
      const double* y = out.data() + rng.below(i) * size;
      std::copy_n(y, size, x);
      continue;
    }
    space.sample(rng, x);
    for (const Atom& a : atoms) {
      double* p = x + a.offset;
      if (a.kind == AtomKind::kSO2 && kind < 0.35) {  // hug the seam at +-pi
        const double eps = 1e-3 * rng.uniform01();
        p[0] = rng.uniform01() < 0.5 ? -std::numbers::pi + eps : std::numbers::pi - eps;
        if (rng.uniform01() < 0.1) p[0] = -std::numbers::pi;
      }
      if (a.kind == AtomKind::kSO3 && rng.uniform01() < 0.5)  // the other sheet
        for (int k = 0; k < 4; ++k) p[k] = -p[k];
    }
  }
  return out;
}

/// Queries: fresh random states, stored states, and stored states with every
/// quaternion negated (the same rotation).
template <Space S>
std::vector<double> hard_queries(const S& space, const std::vector<Atom>& atoms, const std::vector<double>& data,
                                 int count, std::uint64_t seed) {
  Rng rng(seed);
  const int size = space.state_size();
  const std::size_t n = data.size() / size;
  std::vector<double> out(static_cast<std::size_t>(count) * size);
  for (int i = 0; i < count; ++i) {
    double* x = out.data() + static_cast<std::size_t>(i) * size;
    if (n == 0 || i % 3 == 0) {
      space.sample(rng, x);
      continue;
    }
    std::copy_n(data.data() + rng.below(n) * size, size, x);
    if (i % 3 == 2)
      for (const Atom& a : atoms)
        if (a.kind == AtomKind::kSO3)
          for (int k = 0; k < 4; ++k) x[a.offset + k] = -x[a.offset + k];
  }
  return out;
}

struct OracleOptions {
  int n = 300;
  int queries = 40;
  std::uint64_t seed = 1;
  bool incremental = false;  // insert one by one instead of build()
  bool exact = true;         // false: only soundness (no false neighbours)
  bool check_remove = true;
  /// Radius queries no larger than r_n: for a backend built for that one
  /// radius (a "radius" option), which refuses larger ones by default.
  bool within_r_n = false;
};

inline std::string describe(const std::string& spec, const OracleOptions& o) {
  return spec + " n=" + std::to_string(o.n) + " seed=" + std::to_string(o.seed) +
         (o.incremental ? " incremental" : " batch");
}

/// The backend under test, made through the factory (compiled once in
/// nncd::nn_factory, as users get it). `adjust`, when set, fixes options
/// that depend on the data before the index is made (random_grid's radius).
struct Backend {
  std::string name;
  ComponentOptions options;
  std::function<void(ComponentOptions&, const std::vector<Atom>& atoms, std::size_t n)> adjust;
};

inline Backend backend_maker(std::string name, ComponentOptions options = {}) {
  return {std::move(name), options, nullptr};
}

/// Runs every query on the backend and on the linear oracle, for the space
/// `spec_text` names; every answer must be identical (or, with
/// !o.exact, sound). Compiled once, in nn_oracle.cpp, for every dispatched
/// space: the NN test binaries share it instead of instantiating it each.
void expect_matches_oracle(const std::string& spec_text, const Backend& backend, OracleOptions o = {});

/// The spaces of the issue: R^d (d = 1..32), SO(2), SO(3), SE(2), SE(3),
/// (SE(2))^8, (SE(3))^2, mixed weights, L1, tori, robot powers.
inline const std::vector<std::string>& oracle_specs() {
  static const std::vector<std::string> specs = {
      "R1",         "R2",     "R3",     "R4",   "R6",       "R9",    "R12",       "R16",
      "R32",        "R5/L1",  "SO2",    "SO3",  "SE2",      "SE3",   "SE3:1,0.3", "SE2:2,0.1",
      "SE2^8",      "SE3^2",  "T3:0.7", "R2^3", "R3:0.5^2", "SO3:2", "SO2^2xSO3", "R2:1xSO2:0.5xR3",
      "R3xSO3:0.1", "R1:5xT2"};
  return specs;
}

}  // namespace nncd::test
