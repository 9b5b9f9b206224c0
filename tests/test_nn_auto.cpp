// auto against the linear oracle on every space, on each side of its
// crossover and across it (grown by insertion past n*), and the crossover
// itself: where the kd-tree takes over, that it never moves back, and that
// the work of either structure is counted as auto's.

#include <gtest/gtest.h>

#include <cmath>

#include "nn_oracle.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/nn/auto_index.hpp"
#include "nncd/space/euclidean.hpp"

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

}  // namespace
}  // namespace nncd
