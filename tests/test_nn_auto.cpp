// auto against the linear oracle on every space, on each side of its
// crossover and across it (grown by insertion past n*), and the crossover
// itself: where the kd-tree takes over, that it never moves back, and that
// the work of either structure is counted as auto's. And the lower bounds
// its scan skips states by (scan_bounds.hpp), on every space.

#include <gtest/gtest.h>

#include <cmath>

#include "nn_oracle.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/nn/auto_index.hpp"
#include "nncd/nn/linear.hpp"
#include "nncd/nn/scan_bounds.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/space/se3.hpp"

namespace nncd {
namespace {

test::Backend auto_maker(double crossover_scale, int min_tree_size) {
  ComponentOptions options;
  options.set("crossover_scale", crossover_scale).set("min_tree_size", min_tree_size).set("leaf_size", 3);
  return test::backend_maker("auto", options);
}

class AutoOracle : public ::testing::TestWithParam<std::string> {};

// n* = 100 < n: batch-built as a tree, and grown across n* by insertion.
TEST_P(AutoOracle, AboveTheCrossover) {
  test::expect_matches_oracle(GetParam(), auto_maker(1e-9, 100), {.n = 300, .seed = 3});
  test::expect_matches_oracle(GetParam(), auto_maker(1e-9, 100), {.n = 300, .seed = 4, .incremental = true});
}
// n* far above n: the scan answers throughout.
TEST_P(AutoOracle, BelowTheCrossover) {
  test::expect_matches_oracle(GetParam(), auto_maker(1e9, 100), {.n = 300, .seed = 5, .incremental = true});
}

// On the oracle's hard data (duplicates, both quaternion sheets, the SO(2)
// seam), every state's bound is at most its distance, and the scan never
// skips a state at exactly the bound (a tie); the bound is tight where the
// space is Euclidean and within 10% elsewhere; and swap_remove() moves the states as the scan's ids
// move. A bound above a distance fails here (e.g. the SO(3) chord of the
// unclamped cosine, or a missing atom weight).
TEST_P(AutoOracle, ScanBoundsAreLowerBounds) {
  const SpaceSpec spec = parse_space_spec(GetParam());
  const std::vector<Atom> atoms = spec.atoms();
  with_space(spec, [&](const auto& space) {
    const int size = space.state_size();
    const int n = 600;  // more than one chunk of the kernels
    const std::vector<double> data = test::hard_states(space, atoms, n, 11);
    const std::vector<double> queries = test::hard_queries(space, atoms, data, 30, 12);
    ScanBounds bounds(atoms);
    for (int i = 0; i < n; ++i) bounds.push_back(data.data() + i * size);
    // The scan's order after removals: LinearIndex's swap-remove, mirrored.
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    for (std::size_t slot : {std::size_t(5), std::size_t(0), std::size_t(596), std::size_t(40)}) {
      bounds.swap_remove(slot);
      order[slot] = order.back();
      order.pop_back();
    }
    ASSERT_EQ(bounds.size(), order.size());
    const bool euclidean = std::all_of(atoms.begin(), atoms.end(), [](const Atom& a) {
      return a.kind == AtomKind::kEuclideanL2 || a.kind == AtomKind::kEuclideanL1 || a.kind == AtomKind::kSO2;
    });
    std::vector<double> lower(bounds.size());
    for (std::size_t qi = 0; qi < queries.size() / size; ++qi) {
      const double* q = queries.data() + qi * size;
      bounds.lower_bounds(q, lower.data());
      for (std::size_t j = 0; j < order.size(); ++j) {
        const double d = space.distance(q, data.data() + order[j] * size);
        ASSERT_FALSE(bounds.skips(lower[j], d)) << "state " << order[j] << ": bound " << lower[j] << ", distance " << d;
        EXPECT_GE(lower[j], 0.0);
        if (euclidean) {
          EXPECT_NEAR(lower[j], d, 1e-12 * (1.0 + d)) << "state " << order[j];
        }
        // SO(3)'s chord is at least 2 sin(pi / 4) / (pi / 2) = 0.90 of its angle.
        EXPECT_GE(lower[j], 0.9 * d - 1e-7) << "state " << order[j];
      }
    }
  });
}

INSTANTIATE_TEST_SUITE_P(AllSpaces, AutoOracle, ::testing::ValuesIn(test::oracle_specs()), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

TEST(AutoIndex, CrossoverFollowsTheModel) {
  const auto n_star = [](double scale, double exponent, int floor, int d) {
    return auto_crossover(
        {.crossover_scale = scale, .crossover_exponent = exponent, .min_tree_size = floor, .tree = {}}, d);
  };
  EXPECT_EQ(n_star(375, 0.5, 150, 2), 750u);
  EXPECT_EQ(n_star(375, 0.5, 150, 6), 3000u);
  EXPECT_EQ(n_star(1, 0.5, 150, 2), 150u);                // the floor
  EXPECT_EQ(n_star(1e12, 4, 1, 200), std::size_t(1e15));  // no overflow
  EXPECT_EQ(n_star(52, 0.87, 150, 9), std::size_t(std::ceil(52 * std::exp2(0.87 * 9))));
}

TEST(AutoIndex, MovesToTheTreeAtTheCrossoverAndStays) {
  const RealVector space(3);
  StateStore store(space.state_size());
  Rng rng(7);
  std::vector<double> x(3);
  for (int i = 0; i < 40; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  AutoIndex<RealVector> index(space, store,
                              {.crossover_scale = 1e-9, .crossover_exponent = 1, .min_tree_size = 20, .tree = {}});
  ASSERT_EQ(index.crossover(), 20u);
  for (Id id = 0; id < 19; ++id) index.insert(id);
  EXPECT_EQ(index.structure(), "linear");
  index.reset_stats();
  index.nearest(store[0]);
  EXPECT_EQ(index.stats().dist_evals, 19u);  // the scan's work, counted as auto's
  index.insert(19);
  EXPECT_EQ(index.structure(), "kd_tree");
  EXPECT_EQ(index.size(), 20u);
  index.reset_stats();
  EXPECT_EQ(index.nearest(store[3])->id, 3u);
  EXPECT_GT(index.stats().dist_evals, 0u);  // the tree's, counted as auto's
  EXPECT_LT(index.stats().dist_evals, 20u);
  for (Id id = 0; id < 15; ++id) EXPECT_TRUE(index.remove(id));
  EXPECT_EQ(index.structure(), "kd_tree");  // never moves back
  EXPECT_EQ(index.size(), 5u);
  index.clear();
  EXPECT_EQ(index.structure(), "linear");
  std::vector<Id> all(40);
  for (Id id = 0; id < 40; ++id) all[id] = id;
  index.build(all);
  EXPECT_EQ(index.structure(), "kd_tree");
}

// A product space scans with lower bounds from kPrefilterSize states on:
// only the distances it computes are counted.
TEST(AutoIndex, ProductScanComputesOnlyTheDistancesItNeeds) {
  const SE3 space = make_se3();
  StateStore store(space.state_size());
  Rng rng(9);
  std::vector<double> x(space.state_size());
  const std::size_t n = AutoIndex<SE3>::kPrefilterSize + 10;
  for (std::size_t i = 0; i < n; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  AutoIndex<SE3> index(space, store, {.crossover_scale = 1e9, .crossover_exponent = 1, .min_tree_size = 1, .tree = {}});
  for (Id id = 0; id < n; ++id) index.insert(id);
  std::vector<Neighbor> all;
  index.within(store[0], 2.0 * space.extent(), all);
  EXPECT_EQ(all.size(), n);
  EXPECT_EQ(index.stats().dist_evals, n);  // no state is beyond the radius
  index.reset_stats();
  EXPECT_EQ(index.nearest(store[0])->id, 0u);
  // State 0 is scanned first, at distance 0: every other state's bound then
  // sets it aside without its distance.
  EXPECT_EQ(index.stats().dist_evals, 1u);
  // The self-join: every pair within the whole extent, only a few within a
  // small radius, and the same pairs as the plain scan's.
  std::vector<NeighborPair> pairs, plain;
  const std::size_t every_pair = n * (n - 1) / 2;
  index.reset_stats();
  index.all_pairs_within(2.0 * space.extent(), pairs);
  EXPECT_EQ(pairs.size(), every_pair);
  EXPECT_EQ(index.stats().dist_evals, every_pair);
  const double r = 0.3 * space.extent();
  index.reset_stats();
  index.all_pairs_within(r, pairs);
  LinearIndex<SE3> linear(space, store);
  for (Id id = 0; id < n; ++id) linear.insert(id);
  linear.all_pairs_within(r, plain);
  EXPECT_EQ(pairs, plain);
  EXPECT_LT(index.stats().dist_evals, every_pair / 2);
}

}  // namespace
}  // namespace nncd
