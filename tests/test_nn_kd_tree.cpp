// kd_tree against the linear oracle on every space, batch-built and grown
// by insertion, with tiny and default leaves; and its balance under
// adversarial insertion orders.

#include <gtest/gtest.h>

#include "nn_oracle.hpp"
#include "nncd/nn/kd_tree.hpp"

namespace nncd {
namespace {

auto kd_maker(int leaf_size) {
  ComponentOptions options;
  options.set("leaf_size", leaf_size);
  return test::backend_maker("kd_tree", options);
}

class KdTreeOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(KdTreeOracle, Batch) { test::expect_matches_oracle(GetParam(), kd_maker(12), {.n = 400, .seed = 3}); }
TEST_P(KdTreeOracle, Incremental) {
  test::expect_matches_oracle(GetParam(), kd_maker(12), {.n = 400, .seed = 4, .incremental = true});
}
TEST_P(KdTreeOracle, TinyLeaves) {
  test::expect_matches_oracle(GetParam(), kd_maker(1), {.n = 150, .seed = 5});
  test::expect_matches_oracle(GetParam(), kd_maker(2), {.n = 150, .seed = 6, .incremental = true});
}
TEST_P(KdTreeOracle, EmptyAndSingleton) {
  test::expect_matches_oracle(GetParam(), kd_maker(4), {.n = 0, .queries = 5, .seed = 7});
  test::expect_matches_oracle(GetParam(), kd_maker(4), {.n = 1, .queries = 5, .seed = 8});
  test::expect_matches_oracle(GetParam(), kd_maker(4), {.n = 1, .queries = 5, .seed = 9, .incremental = true});
}

INSTANTIATE_TEST_SUITE_P(AllSpaces, KdTreeOracle, ::testing::ValuesIn(test::oracle_specs()), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

TEST(KdTree, StaysBalancedUnderSortedInsertion) {
  RealVector space(2);
  StateStore store(2);
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x[] = {i / double(n), 0.5};
    store.add(x);
  }
  KdTree tree(space, store, {8});
  for (Id i = 0; i < n; ++i) tree.insert(i);
  EXPECT_LE(tree.depth(), 3 * static_cast<int>(std::log2(n / 8.0)) + 4);
  const double q[] = {0.123456, 0.5};
  EXPECT_EQ(tree.nearest(q)->id, static_cast<Id>(std::lround(0.123456 * n)));
}

TEST(KdTree, AllDuplicatesMakeOneLeafNotALoop) {
  SO3 space;
  StateStore store(4);
  const double q[] = {0, 0, 0, 1}, minus_q[] = {0, 0, 0, -1};
  for (int i = 0; i < 100; ++i) store.add(i % 2 ? q : minus_q);
  KdTree tree(space, store, {4});
  for (Id i = 0; i < 100; ++i) tree.insert(i);
  std::vector<Neighbor> out;
  tree.within(q, 0.0, out);
  EXPECT_EQ(out.size(), 100u);
  tree.nearest_k(minus_q, 3, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].id, 0u);
  EXPECT_EQ(out[2].id, 2u);
}

TEST(KdTree, PrunesSo3) {
  // Exactness alone would pass a tree that visits everything: check it
  // actually prunes on SO(3) and SE(3).
  SO3 space;
  StateStore store(4);
  Rng rng(11);
  const int n = 20000;
  std::vector<double> x(4);
  for (int i = 0; i < n; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  KdTree tree(space, store);
  std::vector<Id> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  tree.build(ids);
  for (int i = 0; i < 100; ++i) {
    space.sample(rng, x.data());
    tree.nearest(x.data());
  }
  EXPECT_LT(tree.stats().dist_evals, 100u * n / 20);
}

TEST(KdTree, RejectsIdsOutsideTheStore) {
  StateStore store(2);
  KdTree tree(RealVector(2), store);
  EXPECT_THROW(tree.insert(0), std::out_of_range);
}

}  // namespace
}  // namespace nncd
