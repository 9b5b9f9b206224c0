// cgal_kd against the linear oracle on every space, batch-built and grown by
// insertion, with tiny and default buckets, with removals; ties at the k-th
// distance, interleaved updates, and that the box bounds actually prune.

#include <gtest/gtest.h>

#include <array>
#include <numeric>

#include "nn_oracle.hpp"
#include "nncd/nn/cgal_kd.hpp"

namespace nncd {
namespace {

auto cgal_maker(int bucket_size) {
  ComponentOptions options;
  options.set("bucket_size", bucket_size);
  return test::backend_maker("cgal_kd", options);
}

class CgalKdOracle : public ::testing::TestWithParam<std::string> {};

TEST_P(CgalKdOracle, Batch) { test::expect_matches_oracle(GetParam(), cgal_maker(10), {.n = 400, .seed = 3}); }
TEST_P(CgalKdOracle, Incremental) {
  test::expect_matches_oracle(GetParam(), cgal_maker(10), {.n = 400, .seed = 4, .incremental = true});
}
TEST_P(CgalKdOracle, TinyBuckets) {
  test::expect_matches_oracle(GetParam(), cgal_maker(1), {.n = 150, .seed = 5});
  test::expect_matches_oracle(GetParam(), cgal_maker(2), {.n = 150, .seed = 6, .incremental = true});
}
TEST_P(CgalKdOracle, EmptyAndSingleton) {
  test::expect_matches_oracle(GetParam(), cgal_maker(4), {.n = 0, .queries = 5, .seed = 7});
  test::expect_matches_oracle(GetParam(), cgal_maker(4), {.n = 1, .queries = 5, .seed = 8});
  test::expect_matches_oracle(GetParam(), cgal_maker(4), {.n = 1, .queries = 5, .seed = 9, .incremental = true});
}

INSTANTIATE_TEST_SUITE_P(AllSpaces, CgalKdOracle, ::testing::ValuesIn(test::oracle_specs()), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

// A lattice has many exactly equal distances; ids are shuffled so that
// CGAL's order among equals has nothing to do with the order of ids.
TEST(CgalKd, BreaksTiesById) {
  RealVector space(2);
  StateStore store(2);
  std::vector<std::array<double, 2>> cells;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) cells.push_back({double(i), double(j)});
  Rng rng(21);
  for (std::size_t i = cells.size(); i > 1; --i) std::swap(cells[i - 1], cells[rng.below(i)]);
  for (const auto& c : cells) store.add(c.data());
  std::vector<Id> ids(store.size());
  std::iota(ids.begin(), ids.end(), 0);
  for (int bucket : {1, 3, 10}) {
    SCOPED_TRACE("bucket " + std::to_string(bucket));
    CgalKdTree tree(space, store, {bucket});
    LinearIndex oracle(space, store);
    tree.build(ids);
    oracle.build(ids);
    std::vector<Neighbor> got, want;
    for (const std::array<double, 2> q : {std::array{5.0, 5.0}, std::array{5.5, 5.5}, std::array{0.0, 0.0},
                                          std::array{5.5, 3.0}, std::array{-1.0, 6.0}}) {
      EXPECT_EQ(tree.nearest(q.data()), oracle.nearest(q.data()));
      for (std::size_t k = 1; k <= 30; ++k) {
        tree.nearest_k(q.data(), k, got);
        oracle.nearest_k(q.data(), k, want);
        EXPECT_EQ(got, want) << "k = " << k << " at (" << q[0] << ", " << q[1] << ")";
      }
      for (double r : {0.0, 1.0, std::sqrt(2.0), 2.0, 2.5}) {
        tree.within(q.data(), r, got);
        oracle.within(q.data(), r, want);
        EXPECT_EQ(got, want) << "r = " << r;
      }
    }
  }
}

// A line of integers, with queries at multiples of 1/2: box faces are
// integers and distances multiples of 1/2, so rounding the box bound to the
// nearest 1/2 undoes the widening of faces in CutRegion and keeps the bound
// valid on this data. CGAL then prunes a subtree holding a tied state at a
// bound of exactly d_k, and the tie is settled by the second search,
// within(q, d_k).
class HalfLine : public RealVector {
 public:
  HalfLine() : RealVector(1) {}
  double box_lower_bound(const double* q, const double* lo, const double* hi) const {
    return std::round(2.0 * RealVector::box_lower_bound(q, lo, hi)) / 2.0;
  }
};

TEST(CgalKd, BreaksTiesAcrossAPrunedSubtree) {
  static_assert(BoxBoundedSpace<HalfLine>);
  StateStore store(1);
  std::vector<double> line(64);
  std::iota(line.begin(), line.end(), 0.0);
  Rng rng(22);
  for (std::size_t i = line.size(); i > 1; --i) std::swap(line[i - 1], line[rng.below(i)]);
  for (const double& x : line) store.add(&x);
  std::vector<Id> ids(store.size());
  std::iota(ids.begin(), ids.end(), 0);
  for (int bucket : {1, 4}) {
    CgalKdTree tree(HalfLine(), store, {bucket});
    LinearIndex oracle(HalfLine(), store);
    tree.build(ids);
    oracle.build(ids);
    std::vector<Neighbor> got, want;
    for (double q = -0.5; q < 64.0; q += 0.5)
      for (std::size_t k : {1, 2, 3, 4}) {
        tree.nearest_k(&q, k, got);
        oracle.nearest_k(&q, k, want);
        EXPECT_EQ(got, want) << "bucket " << bucket << ", k = " << k << " at " << q;
      }
  }
}

TEST(CgalKd, AllDuplicatesOfOneRotation) {
  SO3 space;
  StateStore store(4);
  const double q[] = {0, 0, 0, 1}, minus_q[] = {0, 0, 0, -1};
  for (int i = 0; i < 100; ++i) store.add(i % 2 ? q : minus_q);
  CgalKdTree tree(space, store, {4});
  for (Id i = 0; i < 100; ++i) tree.insert(i);
  std::vector<Neighbor> out;
  tree.within(q, 0.0, out);
  EXPECT_EQ(out.size(), 100u);
  tree.nearest_k(minus_q, 3, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].id, 0u);
  EXPECT_EQ(out[2].id, 2u);
  EXPECT_TRUE(tree.remove(0));
  EXPECT_EQ(tree.nearest(q)->id, 1u);
}

// Inserts, removals and queries mixed, so that removals meet pending
// inserts and inserts meet a tree with removals; down to empty and back.
TEST(CgalKd, InterleavedUpdatesMatchTheOracle) {
  const SE3 space = make_se3(1.0, 0.5);
  StateStore store(space.state_size());
  Rng rng(31);
  std::vector<double> x(space.state_size());
  for (int i = 0; i < 300; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  CgalKdTree tree(space, store, {3});
  LinearIndex oracle(space, store);
  std::vector<Neighbor> got, want;
  for (int step = 0; step < 1500; ++step) {
    const Id id = static_cast<Id>(rng.below(store.size()));
    const double what = rng.uniform01();
    const bool emptying = step >= 900 && step < 1100;  // mostly removals: reach empty
    if (what < (emptying ? 0.1 : 0.5)) {
      tree.insert(id);
      oracle.insert(id);
    } else if (what < (emptying ? 0.95 : 0.75)) {
      ASSERT_EQ(tree.remove(id), oracle.remove(id)) << "remove " << id << " at step " << step;
    } else {
      space.sample(rng, x.data());
      tree.nearest_k(x.data(), 5, got);
      oracle.nearest_k(x.data(), 5, want);
      ASSERT_EQ(got, want) << "step " << step;
      tree.within(x.data(), 1.0, got);
      oracle.within(x.data(), 1.0, want);
      ASSERT_EQ(got, want) << "step " << step;
    }
    ASSERT_EQ(tree.size(), oracle.size());
  }
  std::vector<Id> a, b;
  tree.list(a);
  oracle.list(b);
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
}

// Larger data and deep trees: long chains of live cuts in CutRegion, many
// bounds nudged to stay distinct, and the hard cases of the oracle data.
TEST(CgalKd, DeepTreesMatchTheOracle) {
  for (const char* spec : {"SE3", "SO3", "SO2^2xSO3", "R2:1xSO2:0.5xR3"}) {
    const SpaceSpec parsed = parse_space_spec(spec);
    with_space(parsed, [&](const auto& space) {
      const int n = 3000;
      const std::vector<double> data = test::hard_states(space, parsed.atoms(), n, 51);
      const std::vector<double> queries = test::hard_queries(space, parsed.atoms(), data, 60, 52);
      StateStore store(space.state_size());
      for (int i = 0; i < n; ++i) store.add(data.data() + std::size_t(i) * space.state_size());
      std::vector<Id> ids(n);
      std::iota(ids.begin(), ids.end(), 0);
      LinearIndex oracle(space, store);
      oracle.build(ids);
      const double r_n = connection_radius(parsed.atoms(), n, 1.0).r_n;
      for (int bucket : {1, 10}) {
        SCOPED_TRACE(std::string(spec) + " bucket " + std::to_string(bucket));
        CgalKdTree tree(space, store, {bucket});
        tree.build(ids);
        std::vector<Neighbor> got, want;
        for (std::size_t qi = 0; qi < queries.size() / space.state_size(); ++qi) {
          const double* q = queries.data() + qi * space.state_size();
          for (std::size_t k : {1, 5, 20}) {
            tree.nearest_k(q, k, got);
            oracle.nearest_k(q, k, want);
            ASSERT_EQ(got, want) << "k = " << k << ", query " << qi;
          }
          for (double r : {0.5 * r_n, r_n}) {
            tree.within(q, r, got);
            oracle.within(q, r, want);
            ASSERT_EQ(got, want) << "r = " << r << ", query " << qi;
          }
        }
      }
    });
  }
}

TEST(CgalKd, PrunesSe3) {
  // Exactness alone would pass a search that visits everything.
  const SE3 space = make_se3(1.0, 1.0);
  StateStore store(space.state_size());
  Rng rng(11);
  const int n = 20000, queries = 100;
  std::vector<double> x(space.state_size());
  for (int i = 0; i < n; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  CgalKdTree tree(space, store);
  std::vector<Id> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  tree.build(ids);
  std::vector<Neighbor> out;
  for (int i = 0; i < queries; ++i) {
    space.sample(rng, x.data());
    tree.nearest(x.data());
  }
  EXPECT_LT(tree.stats().dist_evals, std::uint64_t{queries} * n / 20);
  EXPECT_GT(tree.stats().nodes_visited, 0u);
  tree.reset_stats();
  const std::size_t k = static_cast<std::size_t>(k_n(space.dimension(), n));
  for (int i = 0; i < queries; ++i) {
    space.sample(rng, x.data());
    tree.nearest_k(x.data(), k, out);
  }
  EXPECT_LT(tree.stats().dist_evals, std::uint64_t{queries} * n / 5);
  tree.reset_stats();
  for (int i = 0; i < queries; ++i) {
    space.sample(rng, x.data());
    tree.within(x.data(), 0.5, out);
  }
  EXPECT_LT(tree.stats().dist_evals, std::uint64_t{queries} * n / 10);
}

TEST(CgalKd, RejectsIdsOutsideTheStore) {
  StateStore store(2);
  const double x[] = {0.5, 0.5};
  store.add(x);
  CgalKdTree tree(RealVector(2), store);
  EXPECT_THROW(tree.insert(1), std::out_of_range);
  tree.insert(0);
  const std::vector<Id> bad = {0, 7};
  EXPECT_THROW(tree.build(bad), std::out_of_range);
  EXPECT_EQ(tree.size(), 1u);  // a failed build leaves the index as it was
  EXPECT_EQ(tree.nearest(x)->id, 0u);
  EXPECT_THROW(CgalKdTree(RealVector(3), store), std::invalid_argument);
  EXPECT_THROW(CgalKdTree(RealVector(2), store, {0}), std::invalid_argument);
}

// CGAL's furthest search (not used by nncd) relies on this bound; check it
// holds for states sampled in a box.
TEST(CgalKd, BoxUpperBoundHolds) {
  for (const char* spec : {"SE3:1,0.3", "R2:1xSO2:0.5xR3", "R5/L1", "SO2^2xSO3"}) {
    SCOPED_TRACE(spec);
    with_space(parse_space_spec(spec), [&](const auto& space) {
      const int size = space.state_size();
      const std::vector<Atom> atoms = space.atoms();
      Rng rng(41);
      std::vector<double> q(size), lo(size), hi(size), p(size);
      for (int trial = 0; trial < 200; ++trial) {
        space.sample(rng, q.data());
        space.sample(rng, lo.data());
        space.sample(rng, hi.data());
        space.canonicalize(lo.data());
        space.canonicalize(hi.data());
        for (int i = 0; i < size; ++i)
          if (lo[i] > hi[i]) std::swap(lo[i], hi[i]);
        const double upper = cgal_kd_detail::box_upper_bound(atoms, q.data(), lo.data(), hi.data());
        for (int s = 0; s < 20; ++s) {
          // A point of the box; SO(3) parts are renormalised (their bound,
          // pi/2, holds for any rotation).
          space.sample(rng, p.data());
          for (int i = 0; i < size; ++i) p[i] = std::clamp(p[i], lo[i], hi[i]);
          for (const Atom& a : atoms)
            if (a.kind == AtomKind::kSO3) {
              double norm = 0.0;
              for (int i = 0; i < 4; ++i) norm += p[a.offset + i] * p[a.offset + i];
              for (int i = 0; i < 4; ++i) p[a.offset + i] /= std::sqrt(norm);
            }
          EXPECT_LE(space.distance(q.data(), p.data()), upper);
        }
      }
    });
  }
}

}  // namespace
}  // namespace nncd
