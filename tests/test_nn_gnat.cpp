// gnat against the linear oracle on every space: batch-built and grown by
// insertion, with OMPL's parameters and with tiny ones that force splits at
// every level, with lazy removal (ghost pivots, rebuilds when the cache
// fills); and that it prunes, and that a seed fixes the tree.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "nn_oracle.hpp"
#include "nncd/nn/gnat.hpp"

namespace nncd {
namespace {

auto gnat_maker(GnatOptions gnat) {
  // Through the registry's option schema, as a user of the factory sets them.
  ComponentOptions options;
  options.set("degree", gnat.degree).set("min_degree", gnat.min_degree).set("max_degree", gnat.max_degree);
  options.set("max_num_pts_per_leaf", gnat.max_num_pts_per_leaf).set("removed_cache_size", gnat.removed_cache_size);
  options.set("rebalancing", gnat.rebalancing ? "on" : "off").set("seed", static_cast<long long>(gnat.seed));
  return test::backend_maker("gnat", options);
}

constexpr GnatOptions kTiny1{.degree = 2, .min_degree = 2, .max_degree = 3, .max_num_pts_per_leaf = 1};
constexpr GnatOptions kTiny2{.degree = 3, .min_degree = 2, .max_degree = 3, .max_num_pts_per_leaf = 2};

class GnatOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(GnatOracle, Batch) { test::expect_matches_oracle(GetParam(), gnat_maker({}), {.n = 400, .seed = 3}); }
TEST_P(GnatOracle, Incremental) {
  test::expect_matches_oracle(GetParam(), gnat_maker({}), {.n = 400, .seed = 4, .incremental = true});
}
TEST_P(GnatOracle, SmallLeavesNoRebalancing) {
  GnatOptions o{.max_num_pts_per_leaf = 8, .rebalancing = false};
  test::expect_matches_oracle(GetParam(), gnat_maker(o), {.n = 400, .seed = 10, .incremental = true});
}
TEST_P(GnatOracle, TinyParameters) {
  test::expect_matches_oracle(GetParam(), gnat_maker(kTiny1), {.n = 150, .seed = 5});
  test::expect_matches_oracle(GetParam(), gnat_maker(kTiny2), {.n = 150, .seed = 6, .incremental = true});
  GnatOptions no_rebalancing = kTiny1;
  no_rebalancing.rebalancing = false;
  test::expect_matches_oracle(GetParam(), gnat_maker(no_rebalancing), {.n = 150, .seed = 11, .incremental = true});
}
TEST_P(GnatOracle, RemovalRebuilds) {
  // A small cache: removed pivots trigger rebuilds during the harness's
  // removals; 0 rebuilds at every removed pivot (OMPL's pivot case).
  GnatOptions small_cache = kTiny2;
  small_cache.removed_cache_size = 3;
  test::expect_matches_oracle(GetParam(), gnat_maker(small_cache), {.n = 150, .seed = 12, .incremental = true});
  GnatOptions no_cache{.max_num_pts_per_leaf = 10, .removed_cache_size = 0};
  test::expect_matches_oracle(GetParam(), gnat_maker(no_cache), {.n = 200, .seed = 13});
}
TEST_P(GnatOracle, EmptyAndSingleton) {
  test::expect_matches_oracle(GetParam(), gnat_maker(kTiny1), {.n = 0, .queries = 5, .seed = 7});
  test::expect_matches_oracle(GetParam(), gnat_maker(kTiny1), {.n = 1, .queries = 5, .seed = 8});
  test::expect_matches_oracle(GetParam(), gnat_maker({}), {.n = 1, .queries = 5, .seed = 9, .incremental = true});
  test::expect_matches_oracle(GetParam(), gnat_maker(kTiny1), {.n = 2, .queries = 5, .seed = 14, .incremental = true});
}

INSTANTIATE_TEST_SUITE_P(AllSpaces, GnatOracle, ::testing::ValuesIn(test::oracle_specs()), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

// n uniform states of the unit cube of R^3.
StateStore cube_states(int n, std::uint64_t seed) {
  RealVector space(3);
  StateStore store(3);
  Rng rng(seed);
  double x[3];
  for (int i = 0; i < n; ++i) {
    space.sample(rng, x);
    store.add(x);
  }
  return store;
}

std::vector<Id> all_ids(const StateStore& store) {
  std::vector<Id> ids(store.size());
  std::iota(ids.begin(), ids.end(), 0);
  return ids;
}

TEST(Gnat, PrunesR3) {
  // Exactness alone would pass a tree that visits everything.
  const int n = 20000, queries = 200;
  const StateStore store = cube_states(n, 21);
  Gnat tree(RealVector(3), store);
  tree.build(all_ids(store));
  Rng rng(22);
  std::vector<Neighbor> out;
  double q[3];
  auto per_query = [&](auto&& query) {
    tree.reset_stats();
    for (int i = 0; i < queries; ++i) {
      RealVector(3).sample(rng, q);
      query();
    }
    return static_cast<double>(tree.stats().dist_evals) / queries;
  };
  const double nearest = per_query([&] { tree.nearest(q); });
  const double k10 = per_query([&] { tree.nearest_k(q, 10, out); });
  const double r = per_query([&] { tree.within(q, 0.05, out); });
  RecordProperty("dist_evals_nearest", std::to_string(nearest));
  RecordProperty("dist_evals_k10", std::to_string(k10));
  RecordProperty("dist_evals_r005", std::to_string(r));
  EXPECT_LT(nearest, n / 40.0);
  EXPECT_LT(k10, n / 20.0);
  EXPECT_LT(r, n / 20.0);
  EXPECT_GT(tree.stats().nodes_visited, 0u);
}

TEST(Gnat, PrunesWhenGrownByInsertion) {
  const int n = 20000;
  const StateStore store = cube_states(n, 23);
  Gnat tree(RealVector(3), store);
  for (Id id = 0; id < n; ++id) tree.insert(id);
  tree.reset_stats();
  Rng rng(24);
  double q[3];
  for (int i = 0; i < 200; ++i) {
    RealVector(3).sample(rng, q);
    tree.nearest(q);
  }
  EXPECT_LT(tree.stats().dist_evals, 200u * n / 40);
}

// Stats of a fixed batch of queries: a fingerprint of the tree.
NnStats query_fingerprint(Gnat<RealVector>& tree) {
  tree.reset_stats();
  Rng rng(31);
  std::vector<Neighbor> out;
  double q[3];
  for (int i = 0; i < 100; ++i) {
    RealVector(3).sample(rng, q);
    tree.nearest_k(q, 5, out);
    tree.within(q, 0.1, out);
  }
  return tree.stats();
}

TEST(Gnat, SameSeedSameTree) {
  const StateStore store = cube_states(5000, 30);
  const std::vector<Id> ids = all_ids(store);
  Gnat a(RealVector(3), store, {.seed = 7}), b(RealVector(3), store, {.seed = 7}), c(RealVector(3), store, {.seed = 8});
  a.build(ids);
  b.build(ids);
  c.build(ids);
  EXPECT_EQ(a.stats().dist_evals, b.stats().dist_evals);  // building, too
  const NnStats sa = query_fingerprint(a), sb = query_fingerprint(b), sc = query_fingerprint(c);
  EXPECT_EQ(sa.dist_evals, sb.dist_evals);
  EXPECT_EQ(sa.nodes_visited, sb.nodes_visited);
  EXPECT_EQ(sa.reported, sb.reported);
  EXPECT_EQ(sa.reported, sc.reported);      // same answers...
  EXPECT_NE(sa.dist_evals, sc.dist_evals);  // ...from another tree
  // Rebuilding the same object replays the same choices.
  a.build(ids);
  EXPECT_EQ(query_fingerprint(a).dist_evals, sa.dist_evals);
  // Incremental growth is deterministic too.
  Gnat d(RealVector(3), store, {.seed = 7}), e(RealVector(3), store, {.seed = 7});
  for (Id id : ids) d.insert(id), e.insert(id);
  EXPECT_EQ(query_fingerprint(d).dist_evals, query_fingerprint(e).dist_evals);
}

TEST(Gnat, AllDuplicatesStayOneLeaf) {
  // SO(3) computes acos|q.q| slightly above 0; duplicates must not be taken
  // for distinct centers (a chain of n levels), and no split is retried on
  // every insertion.
  SO3 space;
  StateStore store(4);
  const double q[] = {0.6, 0.0, 0.0, 0.8}, minus_q[] = {-0.6, 0.0, 0.0, -0.8};
  const int n = 5000;
  for (int i = 0; i < n; ++i) store.add(i % 2 ? q : minus_q);
  Gnat tree(space, store);
  for (Id i = 0; i < n; ++i) tree.insert(i);
  EXPECT_LT(tree.stats().dist_evals, 20u * n);
  std::vector<Neighbor> out;
  tree.within(q, 1e-6, out);
  EXPECT_EQ(out.size(), static_cast<std::size_t>(n));
  tree.nearest_k(minus_q, 3, out);
  ASSERT_EQ(out.size(), 3u);
  LinearIndex oracle(space, store);
  oracle.build(all_ids(store));
  std::vector<Neighbor> want;
  oracle.nearest_k(minus_q, 3, want);
  EXPECT_EQ(out, want);
}

TEST(Gnat, So3NearDuplicatesMatchTheOracle) {
  // Clusters of rotations 1e-9 .. 1e-6 rad apart, where acos|q.p| is noise
  // of ~1e-8: the pruning margin must cover it, or ties and near-ties are
  // lost. Queries are stored states, their negations and fresh neighbours.
  SO3 space;
  StateStore store(4);
  Rng rng(50);
  std::vector<double> base(4), x(4);
  for (int cluster = 0; cluster < 6; ++cluster) {
    space.sample(rng, base.data());
    for (int i = 0; i < 80; ++i) {
      const double scale = std::pow(10.0, -9.0 + 3.0 * rng.uniform01());
      double norm = 0.0;
      for (int c = 0; c < 4; ++c) norm += (x[c] = base[c] + scale * rng.normal()) * x[c];
      for (double& v : x) v /= std::sqrt(norm);
      if (rng.uniform01() < 0.5)
        for (double& v : x) v = -v;
      store.add(x.data());
    }
  }
  const std::vector<Id> ids = all_ids(store);
  LinearIndex oracle(space, store);
  oracle.build(ids);
  for (const GnatOptions& options : {kTiny1, kTiny2, GnatOptions{.max_num_pts_per_leaf = 4}}) {
    Gnat tree(space, store, options);
    tree.build(ids);
    std::vector<Neighbor> got, want;
    for (Id qi = 0; qi < store.size(); qi += 3) {
      std::copy_n(store[qi], 4, x.data());
      if (qi % 2)
        for (double& v : x) v = -v;
      for (std::size_t k : {1, 3, 10, 40}) {
        tree.nearest_k(x.data(), k, got);
        oracle.nearest_k(x.data(), k, want);
        ASSERT_EQ(got, want) << "k = " << k << ", query " << qi;
      }
      for (double r : {0.0, 1e-8, 3e-8, 1e-7, 1e-6}) {
        tree.within(x.data(), r, got);
        oracle.within(x.data(), r, want);
        ASSERT_EQ(got, want) << "r = " << r << ", query " << qi;
      }
    }
  }
}

TEST(Gnat, LatticeTiesMatchTheOracle) {
  // States on a lattice (R^d on a 1/2 grid, angles at multiples of pi/8,
  // rotations from a pool of 3, either sheet): many exact ties at nonzero
  // distances, in weighted products too, where the parts' rounding meets.
  for (const char* spec_text : {"R2", "SO2", "SE2:2,0.1", "SE3:1,0.3", "R3xSO3:0.1", "SO2^2xSO3"}) {
    SCOPED_TRACE(spec_text);
    with_space(parse_space_spec(spec_text), [&](const auto& space) {
      const int size = space.state_size();
      Rng rng(60);
      std::vector<std::vector<double>> rotations(3, std::vector<double>(4));
      for (auto& r : rotations) SO3().sample(rng, r.data());
      auto snap = [&](double* x) {
        for (const Atom& a : space.atoms()) {
          double* p = x + a.offset;
          if (a.kind == AtomKind::kSO2) {
            p[0] = -std::numbers::pi + std::numbers::pi / 8 * static_cast<double>(rng.below(16));
          } else if (a.kind == AtomKind::kSO3) {
            const std::vector<double>& r = rotations[rng.below(3)];
            const double sheet = rng.uniform01() < 0.5 ? -1.0 : 1.0;
            for (int c = 0; c < 4; ++c) p[c] = sheet * r[c];
          } else {
            for (int c = 0; c < a.dim; ++c) p[c] = std::round(2.0 * p[c]) / 2.0;
          }
        }
      };
      StateStore store(size);
      std::vector<double> x(size + 4);  // room GCC's bounds check wants in dead branches
      for (int i = 0; i < 400; ++i) {
        space.sample(rng, x.data());
        snap(x.data());
        store.add(x.data());
      }
      const std::vector<Id> ids = all_ids(store);
      LinearIndex oracle(space, store);
      oracle.build(ids);
      Gnat tree(space, store, kTiny2);
      for (Id id : ids) tree.insert(id);
      std::vector<Neighbor> got, want;
      for (int qi = 0; qi < 150; ++qi) {  // fresh lattice states and stored ones
        space.sample(rng, x.data());
        snap(x.data());
        if (qi % 2) std::copy_n(store[static_cast<Id>(rng.below(store.size()))], size, x.data());
        for (std::size_t k : {1, 2, 5, 17}) {
          tree.nearest_k(x.data(), k, got);
          oracle.nearest_k(x.data(), k, want);
          ASSERT_EQ(got, want) << "k = " << k << ", query " << qi;
        }
        for (double r : {0.0, 0.25, 0.5, 1.0}) {
          tree.within(x.data(), r, got);
          oracle.within(x.data(), r, want);
          ASSERT_EQ(got, want) << "r = " << r << ", query " << qi;
        }
      }
    });
  }
}

TEST(Gnat, RemovedPivotsAreGhostsUntilTheCacheFills) {
  const StateStore store = cube_states(2000, 40);
  Gnat tree(RealVector(3), store, {.max_num_pts_per_leaf = 10, .removed_cache_size = 1000});
  LinearIndex oracle(RealVector(3), store);
  tree.build(all_ids(store));
  oracle.build(all_ids(store));
  for (Id id = 0; id < 2000; id += 2) {
    ASSERT_TRUE(tree.remove(id));
    oracle.remove(id);
  }
  EXPECT_FALSE(tree.remove(0));
  EXPECT_GT(tree.ghosts(), 0u);
  EXPECT_EQ(tree.size(), 1000u);
  std::vector<Neighbor> got, want;
  const double q[] = {0.5, 0.5, 0.5};
  tree.nearest_k(q, 50, got);
  oracle.nearest_k(q, 50, want);
  EXPECT_EQ(got, want);
  // Re-inserting revives ghosts in place; removing everything empties it.
  for (Id id = 0; id < 2000; id += 2) tree.insert(id);
  EXPECT_EQ(tree.ghosts(), 0u);
  EXPECT_EQ(tree.size(), 2000u);
  for (Id id = 0; id < 2000; ++id) ASSERT_TRUE(tree.remove(id));
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_FALSE(tree.nearest(q).has_value());
  tree.insert(5);
  EXPECT_EQ(tree.nearest(q)->id, 5u);
}

TEST(Gnat, RejectsBadInput) {
  StateStore store(2);
  Gnat tree(RealVector(2), store);
  EXPECT_THROW(tree.insert(0), std::out_of_range);
  EXPECT_THROW(Gnat(RealVector(2), store, {.degree = 1}), std::invalid_argument);
  EXPECT_THROW(Gnat(RealVector(2), store, {.max_num_pts_per_leaf = 0}), std::invalid_argument);
  EXPECT_THROW(Gnat(RealVector(3), store), std::invalid_argument);
}

}  // namespace
}  // namespace nncd
