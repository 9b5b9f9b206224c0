// auto against the linear oracle on every space: before any trial, while a
// trial tree answers, once it has won and once it has lost (grown by
// insertion across trials, and batch-built); the trial itself: that it
// decides from counted work, on the data (not on d alone), the same way
// every run, that a won tree stays and a lost one is tried again at twice
// the size, and that either structure's work is counted as auto's. And the
// lower bounds its scan skips states by (scan_bounds.hpp), on every space.

#include <gtest/gtest.h>

#include <cmath>

#include "nn_oracle.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/nn/auto_index.hpp"
#include "nncd/nn/kd_tree.hpp"
#include "nncd/nn/linear.hpp"
#include "nncd/nn/scan_bounds.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/space/se3.hpp"

namespace nncd {
namespace {

// A trial from min_tree_size states on; node_cost 0 makes the tree win
// every trial, 1e6 lose every one.
test::Backend auto_maker(double node_cost, int min_tree_size, int probe_queries = 5) {
  ComponentOptions options;
  options.set("plane_node_cost", node_cost)
      .set("box_node_cost", node_cost)
      .set("min_tree_size", min_tree_size)
      .set("probe_queries", probe_queries)
      .set("leaf_size", 3);
  return test::backend_maker("auto", options);
}

AutoOptions options_of(double node_cost, int min_tree_size, int probe_queries) {
  AutoOptions o;
  o.min_tree_size = min_tree_size;
  o.probe_queries = probe_queries;
  o.plane_node_cost = o.box_node_cost = node_cost;
  return o;
}

class AutoOracle : public ::testing::TestWithParam<std::string> {};

// The tree wins its first trial (at 100 states, batch-built or grown).
TEST_P(AutoOracle, TreeWinsItsTrial) {
  test::expect_matches_oracle(GetParam(), auto_maker(0.0, 100), {.n = 300, .seed = 3});
  test::expect_matches_oracle(GetParam(), auto_maker(0.0, 100), {.n = 300, .seed = 4, .incremental = true});
}
// The tree loses every trial, far behind (at 20, 80 and 320 states): the
// scan answers between them, each trial tree while it lasts.
TEST_P(AutoOracle, TreeLosesEveryTrial) {
  test::expect_matches_oracle(GetParam(), auto_maker(1e6, 20), {.n = 300, .seed = 5, .incremental = true});
  test::expect_matches_oracle(GetParam(), auto_maker(1e6, 20), {.n = 300, .seed = 6});
}
// The oracle's queries all land inside one long trial.
TEST_P(AutoOracle, OnTrialThroughout) {
  test::expect_matches_oracle(GetParam(), auto_maker(1e6, 50, 1 << 20), {.n = 300, .seed = 7, .incremental = true});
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
        ASSERT_LE(lower[j], bounds.limit(d)) << "state " << order[j] << ": bound " << lower[j] << ", distance " << d;
        EXPECT_GE(lower[j], 0.0);
        const double bound = bounds.bound_of(lower[j]);
        // auto's R^d scan takes the key's root as the distance itself.
        if constexpr (is_euclidean_l2<std::decay_t<decltype(space)>>) {
          ASSERT_EQ(std::sqrt(lower[j]), d) << "state " << order[j];
        }
        if (euclidean) {
          EXPECT_NEAR(bound, d, 1e-12 * (1.0 + d)) << "state " << order[j];
        }
        // SO(3)'s chord is at least 2 sin(pi / 4) / (pi / 2) = 0.90 of its angle.
        EXPECT_GE(bound, 0.9 * d - 1e-7) << "state " << order[j];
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

// n states sampled from `space` with Rng(seed), in a new store.
template <class S>
StateStore sampled_store(const S& space, std::size_t n, std::uint64_t seed) {
  StateStore store(space.state_size());
  Rng rng(seed);
  std::vector<double> x(space.state_size());
  for (std::size_t i = 0; i < n; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  return store;
}

std::vector<double> uniform_states(const RealVector& space, int n, std::uint64_t seed, int free_coordinates) {
  Rng rng(seed);
  std::vector<double> x(space.state_size()), out;
  for (int i = 0; i < n; ++i) {
    space.sample(rng, x.data());
    for (int c = free_coordinates; c < space.state_size(); ++c) x[c] = 0.5;  // a flat set
    out.insert(out.end(), x.begin(), x.end());
  }
  return out;
}

struct Grown {
  std::string structure;
  NnStats stats;
  std::size_t next_trial;  // of the nearest queries
};

// RRT*'s pattern (nearest, then R-NN, then insert) on the states given.
Grown grow(const RealVector& space, const std::vector<double>& states, AutoOptions options, double r) {
  StateStore store(space.state_size());
  const int n = int(states.size()) / space.state_size();
  for (int i = 0; i < n; ++i) store.add(states.data() + i * space.state_size());
  AutoIndex<RealVector> index(space, store, options);
  std::vector<Neighbor> near;
  for (Id id = 0; id < Id(n); ++id) {
    if (id > 0) {
      EXPECT_TRUE(index.nearest(store[id]).has_value());
      index.within(store[id], r, near);
    }
    index.insert(id);
  }
  return {index.structure(), index.stats(), index.next_trial(NnQuery::kNearest)};
}

// The same space, size and queries: the tree is kept on states that fill 3
// of the 16 coordinates, where it prunes as in R^3, and dropped on states
// that fill all 16, where a query visits most leaves. A crossover from d
// alone gets one of them wrong. The kinds asked together (nearest and R-NN)
// are decided together.
TEST(AutoIndex, DecidesOnTheData) {
  const RealVector space(16);
  const AutoOptions defaults;
  const Grown flat = grow(space, uniform_states(space, 3000, 1, 3), defaults, 0.05);
  const Grown full = grow(space, uniform_states(space, 3000, 1, 16), defaults, 0.3);
  EXPECT_EQ(flat.structure, "kd_tree");
  EXPECT_EQ(flat.next_trial, 0u);
  EXPECT_EQ(full.structure, "linear");
  EXPECT_GT(full.next_trial, 3000u);  // every trial lost
  // The tree on the flat states computes under a fifth of the distances of
  // a plain scan (two queries a step over the states so far).
  EXPECT_LT(flat.stats.dist_evals * 5, std::uint64_t(3000) * 2999);
  // The same run, the same choice and the same work (counted, not timed).
  const Grown again = grow(space, uniform_states(space, 3000, 1, 16), defaults, 0.3);
  EXPECT_EQ(again.structure, full.structure);
  EXPECT_EQ(again.stats.dist_evals, full.stats.dist_evals);
  EXPECT_EQ(again.stats.nodes_visited, full.stats.nodes_visited);
}

TEST(AutoIndex, AWonTrialStaysALostOneIsTriedAgainAtTwiceTheSize) {
  const RealVector space(3);
  const StateStore store = sampled_store(space, 100, 7);
  constexpr NnQuery kNearest = NnQuery::kNearest;
  // The tree wins: a trial from 20 states, decided after 3 queries.
  AutoIndex<RealVector> wins(space, store, options_of(0.0, 20, 3));
  for (Id id = 0; id < 19; ++id) wins.insert(id);
  EXPECT_EQ(wins.structure(), "linear");
  wins.reset_stats();
  wins.nearest(store[0]);
  EXPECT_FALSE(wins.on_trial(kNearest));
  EXPECT_EQ(wins.stats().dist_evals, 19u);  // the scan's work, counted as auto's
  wins.insert(19);
  EXPECT_FALSE(wins.on_trial(kNearest));  // the trial starts with the next query
  EXPECT_FALSE(wins.keeps_tree());
  wins.reset_stats();
  EXPECT_EQ(wins.nearest(store[3])->id, 3u);
  EXPECT_TRUE(wins.on_trial(kNearest));
  EXPECT_EQ(wins.structure(), "linear");  // not settled while on trial
  {
    // The trial tree's work, counted as auto's, once: a kd-tree built the
    // same way does the same.
    KdTree<RealVector> same(space, store, AutoOptions{}.tree);
    std::vector<Id> first(20);
    for (Id id = 0; id < 20; ++id) first[id] = id;
    same.build(first);
    same.nearest(store[3]);
    EXPECT_EQ(wins.stats().dist_evals, same.stats().dist_evals);
    EXPECT_EQ(wins.stats().nodes_visited, same.stats().nodes_visited);
    EXPECT_EQ(wins.stats().reported, 1u);
    EXPECT_LT(wins.stats().dist_evals, 20u);
    EXPECT_GT(wins.stats().nodes_visited, 0u);
  }
  wins.insert(20);  // inserts reach the trial tree too
  EXPECT_EQ(wins.nearest(store[20])->id, 20u);
  EXPECT_TRUE(wins.remove(20));                 // and removals
  EXPECT_NE(wins.nearest(store[20])->id, 20u);  // the third query ends the trial
  EXPECT_FALSE(wins.on_trial(kNearest));
  EXPECT_EQ(wins.structure(), "kd_tree");
  EXPECT_EQ(wins.next_trial(kNearest), 0u);
  EXPECT_FALSE(wins.keeps_scan());  // the only kind asked is on the tree
  for (Id id = 0; id < 15; ++id) EXPECT_TRUE(wins.remove(id));
  EXPECT_FALSE(wins.remove(3));
  EXPECT_EQ(wins.structure(), "kd_tree");  // never moves back
  EXPECT_EQ(wins.size(), 5u);
  wins.clear();
  EXPECT_EQ(wins.structure(), "linear");
  EXPECT_EQ(wins.next_trial(kNearest), 20u);
  EXPECT_TRUE(wins.keeps_scan());
  EXPECT_FALSE(wins.keeps_tree());

  // The tree loses, far behind: dropped after kFewestProbes of its 32
  // queries, tried again at four times the size.
  AutoIndex<RealVector> loses(space, store, options_of(1e6, 20, 32));
  for (Id id = 0; id < 20; ++id) loses.insert(id);
  for (int q = 0; q < AutoIndex<RealVector>::kFewestProbes; ++q) {
    loses.nearest(store[q]);
    EXPECT_EQ(loses.on_trial(kNearest), q + 1 < AutoIndex<RealVector>::kFewestProbes);
  }
  EXPECT_EQ(loses.structure(), "linear");
  EXPECT_EQ(loses.next_trial(kNearest), 80u);
  EXPECT_FALSE(loses.keeps_tree());
  loses.reset_stats();
  loses.nearest(store[0]);
  EXPECT_EQ(loses.stats().dist_evals, 20u);
  EXPECT_EQ(loses.stats().nodes_visited, 0u);  // the scan again
  for (Id id = 20; id < 80; ++id) loses.insert(id);
  EXPECT_FALSE(loses.keeps_tree());
  loses.nearest(store[0]);
  EXPECT_TRUE(loses.on_trial(kNearest));
  // Not far behind (a tree priced at 1.5 times the scan, on 32 queries alike,
  // from the work a free-node trial counts on them): the trial runs its whole
  // course, and the next is at twice the size.
  AutoIndex<RealVector> measured(space, store, options_of(0.0, 20, 32));
  for (Id id = 0; id < 20; ++id) measured.insert(id);
  measured.reset_stats();
  for (int q = 0; q < 32; ++q) measured.nearest(store[0]);
  ASSERT_EQ(measured.structure(), "kd_tree");
  const double evals = double(measured.stats().dist_evals), nodes = double(measured.stats().nodes_visited);
  const double per_node = (1.5 * 32 * 20 - evals) / nodes;  // distances per node visit
  ASSERT_GT(per_node, 0.0);
  AutoIndex<RealVector> close(space, store, options_of(per_node, 20, 32));  // split planes: in distances
  for (Id id = 0; id < 20; ++id) close.insert(id);
  int answered = 0;
  do {
    close.nearest(store[0]);
    ++answered;
  } while (close.on_trial(kNearest) && answered < 40);
  EXPECT_EQ(answered, 32);
  EXPECT_EQ(close.structure(), "linear");
  EXPECT_EQ(close.next_trial(kNearest), 40u);

  // Batch-built: the first query after the build starts the trial.
  std::vector<Id> all(100);
  for (Id id = 0; id < 100; ++id) all[id] = id;
  AutoIndex<RealVector> built(space, store, options_of(0.0, 20, 3));
  built.build(all);
  EXPECT_FALSE(built.on_trial(kNearest));
  built.nearest(store[0]);
  EXPECT_TRUE(built.on_trial(kNearest));
  AutoIndex<RealVector> small(space, store, options_of(0.0, 200, 3));
  small.build(all);
  small.nearest(store[0]);
  EXPECT_FALSE(small.on_trial(kNearest));
  EXPECT_EQ(small.next_trial(kNearest), 200u);
}

// Every answer of `index` on the first `n` states of `store`, of both kinds,
// is the linear oracle's.
void expect_answers_as_the_scan(const AutoIndex<RealVector>& index, const LinearIndex<RealVector>& linear,
                                const StateStore& store, Id queries, double r) {
  std::vector<Neighbor> got, want;
  for (Id q = 0; q < queries; ++q) {
    ASSERT_EQ(index.nearest(store[q]), linear.nearest(store[q])) << "query " << q;
    index.within(store[q], r, got);
    linear.within(store[q], r, want);
    ASSERT_EQ(got, want) << "query " << q;
  }
}

// A kind of query first asked after a trial is decided on its own: in R^3,
// nearest queries prune on the tree, R-NN queries that report every state do
// not (the tree computes every distance and visits every node as well).
// Both structures are then kept, and both answer as the scan does through
// inserts and removals. Kinds asked on one trial are decided together.
TEST(AutoIndex, DecidesAKindFirstAskedLaterOnItsOwn) {
  const RealVector space(3);
  const std::size_t n = 2000;
  const StateStore store = sampled_store(space, n + 200, 10);
  const double everything = 2.0 * space.extent();
  AutoIndex<RealVector> index(space, store);
  LinearIndex<RealVector> linear(space, store);
  for (Id id = 0; id < n; ++id) index.insert(id), linear.insert(id);
  for (Id q = 0; q < 32; ++q) index.nearest(store[q]);
  ASSERT_EQ(index.structure(), "kd_tree");
  EXPECT_FALSE(index.keeps_scan());
  std::vector<Neighbor> out;
  for (Id q = 0; q < 32; ++q) index.within(store[q], everything, out);
  EXPECT_EQ(index.structure(NnQuery::kNearest), "kd_tree");
  EXPECT_EQ(index.structure(NnQuery::kWithin), "linear");
  EXPECT_FALSE(index.on_trial(NnQuery::kWithin));
  EXPECT_GE(index.next_trial(NnQuery::kWithin), 2 * n);
  EXPECT_EQ(index.structure(), "nearest:kd_tree,within:linear");
  EXPECT_TRUE(index.keeps_tree());
  EXPECT_TRUE(index.keeps_scan());
  // R-NN now scans: only the answers' distances are computed (no node).
  index.reset_stats();
  index.within(store[0], everything, out);
  EXPECT_EQ(out.size(), n);
  EXPECT_EQ(index.stats().nodes_visited, 0u);
  expect_answers_as_the_scan(index, linear, store, 20, 0.2);
  for (Id id = n; id < n + 200; ++id) index.insert(id), linear.insert(id);
  for (Id id = 0; id < n; id += 3) ASSERT_EQ(index.remove(id), linear.remove(id));
  EXPECT_EQ(index.size(), linear.size());
  expect_answers_as_the_scan(index, linear, store, 40, 0.2);
  // A kind first asked now has a trial of its own, on the kept tree, with
  // the scan's answers.
  std::vector<Neighbor> want;
  for (Id q = 0; q < 8; ++q) {
    index.nearest_k(store[q], 5, out);
    linear.nearest_k(store[q], 5, want);
    ASSERT_EQ(out, want) << "query " << q;
    EXPECT_TRUE(index.on_trial(NnQuery::kNearestK));
  }
  EXPECT_EQ(index.structure(), "nearest:kd_tree,knn:linear,within:linear");

  // Asked together from the start, nearest and R-NN share one trial, and
  // its summed prices: here the R-NN queries' make the tree lose for both.
  AutoIndex<RealVector> mixed(space, store);
  for (Id id = 0; id < n; ++id) mixed.insert(id);
  for (Id q = 0; q < 32; ++q) {
    mixed.nearest(store[q]);
    mixed.within(store[q], everything, out);
  }
  EXPECT_EQ(mixed.structure(), "linear");
  EXPECT_EQ(mixed.next_trial(NnQuery::kNearest), mixed.next_trial(NnQuery::kWithin));
  EXPECT_FALSE(mixed.keeps_tree());
}

// The scan is dropped once every kind asked is on the tree, and rebuilt from
// the tree for a kind first asked below its trial's size.
TEST(AutoIndex, RebuildsTheScanForAKindThatNeedsIt) {
  const RealVector space(3);
  const StateStore store = sampled_store(space, 400, 11);
  AutoIndex<RealVector> index(space, store, options_of(0.0, 300, 3));
  LinearIndex<RealVector> linear(space, store);
  for (Id id = 0; id < 400; ++id) index.insert(id), linear.insert(id);
  for (Id q = 0; q < 3; ++q) index.nearest(store[q]);
  ASSERT_EQ(index.structure(), "kd_tree");
  EXPECT_FALSE(index.keeps_scan());
  for (Id id = 0; id < 200; ++id) ASSERT_EQ(index.remove(id), linear.remove(id));
  index.insert(5), linear.insert(5);  // inserts reach the tree alone
  std::vector<Neighbor> got, want;
  index.within(store[7], 0.3, got);  // 201 states, below the trial's 300
  EXPECT_TRUE(index.keeps_scan());
  EXPECT_FALSE(index.on_trial(NnQuery::kWithin));
  EXPECT_EQ(index.structure(), "nearest:kd_tree,within:linear");
  linear.within(store[7], 0.3, want);
  EXPECT_EQ(got, want);
  expect_answers_as_the_scan(index, linear, store, 400, 0.3);
}

// A self-join on an index whose scan was dropped, and one that finds a
// trial under way: at its start it joins it (and decides its kinds with
// it), past its start it ends it first; on every structure its pairs are
// the scan's.
TEST(AutoIndex, SelfJoinAfterOtherKinds) {
  const RealVector space(3);
  const StateStore store = sampled_store(space, 400, 12);
  std::vector<Id> all(400);
  for (Id id = 0; id < 400; ++id) all[id] = id;
  LinearIndex<RealVector> linear(space, store);
  linear.build(all);
  std::vector<NeighborPair> pairs, want;
  const double r = 0.1;
  linear.all_pairs_within(r, want);
  ASSERT_FALSE(want.empty());

  AutoIndex<RealVector> dropped(space, store, options_of(0.0, 300, 3));
  dropped.build(all);
  for (Id q = 0; q < 3; ++q) dropped.nearest(store[q]);
  ASSERT_FALSE(dropped.keeps_scan());
  dropped.all_pairs_within(r, pairs);  // its own trial, on the tree alone
  EXPECT_EQ(dropped.structure(NnQuery::kAllPairs), "kd_tree");
  EXPECT_FALSE(dropped.keeps_scan());
  EXPECT_EQ(pairs, want);

  AutoIndex<RealVector> small(space, store, options_of(0.0, 300, 3));
  small.build(all);
  for (Id q = 0; q < 3; ++q) small.nearest(store[q]);
  for (Id id = 0; id < 150; ++id) ASSERT_TRUE(small.remove(id));
  LinearIndex<RealVector> rest(space, store);
  rest.build(std::span<const Id>(all).subspan(150));
  std::vector<NeighborPair> rest_pairs;
  rest.all_pairs_within(r, rest_pairs);
  small.all_pairs_within(r, pairs);  // 250 states, below its trial: the scan, rebuilt
  EXPECT_TRUE(small.keeps_scan());
  EXPECT_EQ(small.structure(NnQuery::kAllPairs), "linear");
  EXPECT_EQ(pairs, rest_pairs);

  AutoIndex<RealVector> start(space, store, options_of(0.0, 100, 8));
  start.build(all);
  start.nearest(store[0]);
  start.all_pairs_within(r, pairs);  // joins the nearest queries' trial
  EXPECT_FALSE(start.on_trial(NnQuery::kNearest));
  EXPECT_EQ(start.structure(), "kd_tree");
  EXPECT_EQ(pairs, want);

  AutoIndex<RealVector> late(space, store, options_of(0.0, 100, 8));
  late.build(all);
  for (Id q = 0; q < 5; ++q) late.nearest(store[q]);
  ASSERT_TRUE(late.on_trial(NnQuery::kNearest));
  late.all_pairs_within(r, pairs);  // ends it, then has its own
  EXPECT_FALSE(late.on_trial(NnQuery::kNearest));
  EXPECT_EQ(late.structure(), "kd_tree");
  EXPECT_EQ(pairs, want);
}

// A kind asked after a trial's start does not join it: it scans until the
// trial ends, then has its own.
TEST(AutoIndex, AKindAskedLateWaitsForItsOwnTrial) {
  const RealVector space(3);
  const StateStore store = sampled_store(space, 400, 13);
  AutoIndex<RealVector> index(space, store, options_of(0.0, 100, 8));
  for (Id id = 0; id < 400; ++id) index.insert(id);
  for (Id q = 0; q < AutoIndex<RealVector>::kFewestProbes; ++q) index.nearest(store[q]);
  ASSERT_TRUE(index.on_trial(NnQuery::kNearest));
  std::vector<Neighbor> out;
  index.reset_stats();
  index.within(store[0], 0.1, out);
  EXPECT_FALSE(index.on_trial(NnQuery::kWithin));
  EXPECT_EQ(index.stats().nodes_visited, 0u);  // the scan's
  while (index.on_trial(NnQuery::kNearest)) index.nearest(store[0]);
  EXPECT_EQ(index.structure(NnQuery::kNearest), "kd_tree");
  EXPECT_TRUE(index.keeps_scan());  // R-NN was asked, and answers on it
  index.within(store[0], 0.1, out);
  EXPECT_TRUE(index.on_trial(NnQuery::kWithin));
}

// A self-join on trial is decided before it runs, by radius queries at
// indexed states; on either structure its pairs are the scan's.
TEST(AutoIndex, SelfJoinOnTrialDecidesFirst) {
  const RealVector space(3);
  const std::size_t n = 2000;
  const double r = 0.06;
  const StateStore store = sampled_store(space, n, 8);
  std::vector<Id> all(n);
  for (Id id = 0; id < n; ++id) all[id] = id;
  LinearIndex<RealVector> linear(space, store);
  linear.build(all);
  std::vector<NeighborPair> expected, pairs;
  linear.all_pairs_within(r, expected);
  ASSERT_FALSE(expected.empty());
  for (double node_cost : {0.0, 1e6}) {
    AutoIndex<RealVector> index(space, store, options_of(node_cost, 100, 8));
    index.build(all);
    index.all_pairs_within(r, pairs);
    EXPECT_FALSE(index.on_trial(NnQuery::kAllPairs));
    EXPECT_EQ(index.structure(), node_cost == 0.0 ? "kd_tree" : "linear");
    EXPECT_EQ(pairs, expected);
  }
  // With the default costs the tree wins in R^3 at 2000 states and a small
  // radius (at 400 states, its vector scan does).
  AutoIndex<RealVector> index(space, store);
  index.build(all);
  index.all_pairs_within(r, pairs);
  EXPECT_EQ(index.structure(), "kd_tree");
  EXPECT_EQ(pairs, expected);
}

// A space whose scan bounds states first (a product with SO(3), R^d under
// L2) does so from kPrefilterSize states on: only the distances it computes
// are counted.
template <class S>
void expect_scan_computes_only_the_distances_it_needs(const S& space) {
  const std::size_t n = AutoIndex<S>::kPrefilterSize + 10;
  const StateStore store = sampled_store(space, n, 9);
  AutoIndex<S> index(space, store, options_of(0.0, 1 << 30, 1));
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
  LinearIndex<S> linear(space, store);
  for (Id id = 0; id < n; ++id) linear.insert(id);
  linear.all_pairs_within(r, plain);
  EXPECT_EQ(pairs, plain);
  EXPECT_LT(index.stats().dist_evals, every_pair / 2);
}

TEST(AutoIndex, ProductScanComputesOnlyTheDistancesItNeeds) {
  expect_scan_computes_only_the_distances_it_needs(make_se3());
}
TEST(AutoIndex, EuclideanScanComputesOnlyTheDistancesItNeeds) {
  expect_scan_computes_only_the_distances_it_needs(RealVector(6));
}

}  // namespace
}  // namespace nncd
