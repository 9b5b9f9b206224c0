// random_grid: soundness against the linear oracle on every space (it may
// miss neighbours, never invent one); the recall it claims, measured against
// the oracle's all pairs in R^6, R^9, R^12 (n = 2000, r = r_n) and on SE(2),
// SE(3), SO(3); the worst-case model's per-pair guarantee on its worst
// (diagonal) pairs; the double cover of SO(3) and the seam of SO(2); exact
// answers at distance 0; determinism; and every error it promises.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "nn_oracle.hpp"
#include "nncd/nn/random_grid.hpp"

namespace nncd {
namespace {

constexpr double kTarget = 0.99;

std::vector<Id> iota_ids(std::size_t n) {
  std::vector<Id> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  return ids;
}

// For the harness: designed for the radius r_n it queries with (0.5 when it
// has fewer than two states, as the harness does); larger radii scan.
test::Backend grid_maker(RandomGridOptions base = {}) {
  // Through the registry's option schema, as a user of the factory sets them.
  ComponentOptions options;
  options.set("target_recall", base.target_recall).set("grids", base.grids);
  options.set("cell_side_factor", base.cell_side_factor).set("seed", static_cast<long long>(base.seed));
  options.set("model", base.model == GridRecallModel::kWorstCase ? "worst_case" : "uniform_pairs");
  options.set("max_grids", base.max_grids).set("beyond_radius", "linear_scan");
  return {"random_grid", options, [](ComponentOptions& o, const std::vector<Atom>& atoms, std::size_t n) {
            o.set("radius", n > 1 ? connection_radius(atoms, n, 1.0).r_n : 0.5);
          }};
}

class RandomGridOracle : public ::testing::TestWithParam<std::string> {};

// n = 600 takes the data-tuned cell side, n = 300 the static default.
TEST_P(RandomGridOracle, BatchIsSound) {
  test::expect_matches_oracle(GetParam(), grid_maker(), {.n = 600, .seed = 3, .exact = false});
}
TEST_P(RandomGridOracle, IncrementalIsSound) {
  test::expect_matches_oracle(GetParam(), grid_maker(), {.n = 300, .seed = 4, .incremental = true, .exact = false});
}
TEST_P(RandomGridOracle, WorstCaseModelIsSound) {
  test::expect_matches_oracle(GetParam(), grid_maker({.model = GridRecallModel::kWorstCase}),
                              {.n = 200, .queries = 20, .seed = 5, .exact = false});
}
TEST_P(RandomGridOracle, EmptyAndSingleton) {
  test::expect_matches_oracle(GetParam(), grid_maker(), {.n = 0, .queries = 5, .seed = 7, .exact = false});
  test::expect_matches_oracle(GetParam(), grid_maker(), {.n = 1, .queries = 5, .seed = 8, .exact = false});
  test::expect_matches_oracle(GetParam(), grid_maker(),
                              {.n = 1, .queries = 5, .seed = 9, .incremental = true, .exact = false});
}

INSTANTIATE_TEST_SUITE_P(AllSpaces, RandomGridOracle, ::testing::ValuesIn(test::oracle_specs()), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

// --- recall ------------------------------------------------------------------

struct Measured {
  double ap = 0.0, within = 0.0;  // fractions of the oracle's pairs / neighbours found
  int grids = 0;
  double factor = 0.0, expected = 0.0;
};

// n uniform states, r = r_n; AP and within() (at 100 stored states) against
// the oracle. Every reported pair must be one of the oracle's.
template <Space S>
Measured measure(const S& space, int n, std::uint64_t seed, RandomGridOptions o = {}) {
  StateStore store(space.state_size());
  Rng rng(1000 + seed);
  std::vector<double> x(space.state_size());
  for (int i = 0; i < n; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  const std::vector<Id> ids = iota_ids(n);
  o.radius = connection_radius(space.atoms(), n, 1.0).r_n;
  o.seed = seed;
  RandomGrid grid(space, store, o);
  grid.build(ids);
  LinearIndex oracle(space, store);
  oracle.build(ids);
  std::vector<NeighborPair> got, want;
  grid.all_pairs_within(o.radius, got);
  oracle.all_pairs_within(o.radius, want);
  for (const NeighborPair& p : got) {
    const auto at = std::lower_bound(want.begin(), want.end(), p, pair_before);
    EXPECT_TRUE(at != want.end() && *at == p) << "false pair " << p.i << ", " << p.j;
  }
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end(), pair_before));
  EXPECT_TRUE(std::adjacent_find(got.begin(), got.end(), [](const NeighborPair& a, const NeighborPair& b) {
                return a.i == b.i && a.j == b.j;
              }) == got.end());
  Measured m;
  m.ap = want.empty() ? 1.0 : double(got.size()) / want.size();
  std::size_t found = 0, total = 0;
  std::vector<Neighbor> near, truth;
  for (Id q = 0; q < 100; ++q) {
    grid.within(store[q], o.radius, near);
    oracle.within(store[q], o.radius, truth);
    found += near.size();
    total += truth.size();
  }
  m.within = double(found) / total;
  m.grids = grid.grids();
  m.factor = grid.cell_side_factor();
  m.expected = grid.expected_recall();
  return m;
}

// The recall claim: E[recall] >= target over pairs whose offset is uniform
// in the r-ball (and, with stratified shifts, the design value is a lower
// bound). Realised recall of one structure varies a little with the seed:
// the mean of three seeds must reach the target within 0.003, each seed
// within 0.01.
template <Space S>
void expect_recall(const std::string& label, const S& space, int n) {
  double sum = 0.0;
  Measured m;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    m = measure(space, n, seed);
    EXPECT_GE(m.expected, kTarget) << label;
    EXPECT_GE(m.ap, kTarget - 0.01) << label << " seed " << seed;
    EXPECT_GE(m.within, kTarget - 0.01) << label << " seed " << seed;
    sum += m.ap;
  }
  EXPECT_GE(sum / 3, kTarget - 0.003) << label;
  std::printf(
      "[ recall   ] %-5s n=%d: %d grids, cell side %.2f r, expected recall %.4f, measured AP %.4f (mean of 3)\n",
      label.c_str(), n, m.grids, m.factor, m.expected, sum / 3);
}

TEST(RandomGridRecall, R6) { expect_recall("R6", RealVector(6), 2000); }
TEST(RandomGridRecall, R9) { expect_recall("R9", RealVector(9), 2000); }
TEST(RandomGridRecall, R12) { expect_recall("R12", RealVector(12), 2000); }
TEST(RandomGridRecall, SE2) { expect_recall("SE2", make_se2(), 2000); }
TEST(RandomGridRecall, SE3) { expect_recall("SE3", make_se3(), 2000); }
TEST(RandomGridRecall, SO3) { expect_recall("SO3", SO3(), 2000); }

TEST(RandomGridRecall, StaticDefaultAndExplicitFactors) {
  // The insert-grown path (no tuning) and explicit factors keep the claim.
  for (double factor : {0.0, 1.0, 2.0}) {
    const Measured m = measure(RealVector(9), 2000, 11, {.cell_side_factor = factor});
    EXPECT_GE(m.expected, kTarget);
    EXPECT_GE(m.ap, kTarget - 0.01) << "factor " << factor;
  }
}

TEST(RandomGridRecall, OneGridMatchesTheSingleGridProbability) {
  // With L = 1 the model's recall is its mean p(D); averaged over seeds the
  // measured fraction must agree (a check of the model itself, not of a
  // bound).
  double sum = 0.0, p = 0.0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Measured m = measure(RealVector(6), 1500, seed, {.grids = 1, .cell_side_factor = 1.5});
    sum += m.ap;
    p = m.expected;
  }
  EXPECT_NEAR(sum / 12, p, 0.03);
}

TEST(RandomGridRecall, LowerTargetsNeedFewerGrids) {
  StateStore store(6);
  RandomGrid<RealVector> a(RealVector(6), store, {.radius = 0.3, .target_recall = 0.9, .cell_side_factor = 1.3});
  RandomGrid<RealVector> b(RealVector(6), store, {.radius = 0.3, .target_recall = 0.999, .cell_side_factor = 1.3});
  EXPECT_LT(a.grids(), b.grids());
  EXPECT_GE(a.expected_recall(), 0.9);
  EXPECT_GE(b.expected_recall(), 0.999);
  EXPECT_LT(a.single_grid_probability(), 1.0);
}

// The worst-case model: every pair at distance <= r is found with
// probability >= target; its worst pairs lie along a diagonal at distance r.
// 4000 such pairs, far apart, each an independent trial.
TEST(RandomGridWorstCase, DiagonalPairsAtTheRadiusAreFound) {
  const int d = 6, pairs = 4000;
  const double r = 0.1;
  RealVector space(d);
  StateStore store(d);
  Rng rng(21);
  std::vector<double> x(d), y(d);
  for (int k = 0; k < pairs; ++k) {
    for (int c = 0; c < d; ++c) {
      x[c] = rng.uniform(0.0, 1000.0);
      y[c] = x[c] + (rng.uniform01() < 0.5 ? -1.0 : 1.0) * r * (1.0 - 1e-9) / std::sqrt(double(d));
    }
    store.add(x.data());
    store.add(y.data());
  }
  RandomGrid grid(space, store, {.radius = r, .seed = 3, .model = GridRecallModel::kWorstCase});
  grid.build(iota_ids(store.size()));
  const double p = std::pow(1.0 - 1.0 / (2.0 * std::sqrt(double(d))), d);
  EXPECT_NEAR(grid.single_grid_probability(), p, 1e-12);
  EXPECT_EQ(grid.grids(), static_cast<int>(std::ceil(std::log(1.0 - kTarget) / std::log(1.0 - p))));
  EXPECT_GE(grid.expected_recall(), kTarget);
  std::vector<NeighborPair> got;
  grid.all_pairs_within(r, got);
  std::size_t found = 0;
  for (const NeighborPair& q : got) found += q.j == q.i + 1 && q.i % 2 == 0;
  EXPECT_EQ(found, got.size());  // no other pairs exist
  EXPECT_GE(double(found) / pairs, kTarget - 0.006);
}

TEST(RandomGridWorstCase, NeedsCellsTwiceTheRadius) {
  StateStore store(3);
  EXPECT_THROW(
      RandomGrid(RealVector(3), store, {.radius = 0.1, .cell_side_factor = 1.5, .model = GridRecallModel::kWorstCase}),
      std::invalid_argument);
}

// --- the double cover and the seam ---------------------------------------------

// Pairs of rotations close to one another but on opposite sides of qw = 0:
// their canonical quaternions (qw >= 0) are far apart in R^4, and only the
// negated entries bring them together.
TEST(RandomGridSo3, PairsAcrossTheDoubleCoverAreFound) {
  SO3 space;
  StateStore store(4);
  Rng rng(31);
  const int pairs = 2000;
  const double r = 0.05;
  double q1[4], q2[4];
  for (int k = 0; k < pairs; ++k) {
    double u[3], norm = 0.0;
    for (double& c : u) {
      c = rng.normal();
      norm += c * c;
    }
    for (int i = 0; i < 3; ++i) q1[i] = q2[i] = u[i] / std::sqrt(norm);
    q1[3] = 0.3 * r * rng.uniform01();
    q2[3] = -0.3 * r * rng.uniform01();
    for (int i = 0; i < 3; ++i) q2[i] += 0.2 * r * (rng.uniform01() - 0.5);
    for (double* q : {q1, q2}) {
      double s = 0.0;
      for (int i = 0; i < 4; ++i) s += q[i] * q[i];
      for (int i = 0; i < 4; ++i) q[i] /= std::sqrt(s);
    }
    ASSERT_LE(space.distance(q1, q2), r);
    store.add(q1);
    store.add(q2);
  }
  RandomGrid grid(space, store, {.radius = r, .seed = 5, .model = GridRecallModel::kWorstCase});
  grid.build(iota_ids(store.size()));
  std::vector<NeighborPair> got;
  grid.all_pairs_within(r, got);
  std::size_t found = 0;
  for (const NeighborPair& q : got) found += q.j == q.i + 1 && q.i % 2 == 0;
  EXPECT_GE(double(found) / pairs, kTarget - 0.01);
  // within() from either side, and with the query negated (the same rotation).
  std::size_t hits = 0;
  std::vector<Neighbor> near;
  for (Id k = 0; k < 400; k += 2) {
    double minus[4];
    for (int i = 0; i < 4; ++i) minus[i] = -store[k][i];
    for (const double* q : {store[k], static_cast<const double*>(minus)}) {
      grid.within(q, r, near);
      hits += std::any_of(near.begin(), near.end(), [&](const Neighbor& nb) { return nb.id == k + 1; });
    }
  }
  EXPECT_GE(hits, 0.97 * 400);
}

TEST(RandomGridSo2, PairsAcrossTheSeamAreFound) {
  const auto space = make_torus(2);
  StateStore store(2);
  Rng rng(41);
  const int pairs = 2000;
  const double r = 0.05;
  for (int k = 0; k < pairs; ++k) {
    const double a = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const double e1 = 0.2 * r * rng.uniform01(), e2 = 0.2 * r * rng.uniform01();
    const double x[] = {std::numbers::pi - e1, a}, y[] = {-std::numbers::pi + e2, a + 0.1 * r};
    store.add(x);
    store.add(y);
  }
  RandomGrid grid(space, store, {.radius = r, .seed = 6, .model = GridRecallModel::kWorstCase});
  grid.build(iota_ids(store.size()));
  std::vector<NeighborPair> got;
  grid.all_pairs_within(r, got);
  std::size_t found = 0;
  for (const NeighborPair& q : got) found += q.j == q.i + 1 && q.i % 2 == 0;
  EXPECT_GE(double(found) / pairs, kTarget - 0.01);
}

// --- distance 0, r = 0, empty ---------------------------------------------------

// Duplicates share every cell: with a single grid of small cells, AP(0) and
// within(q, 0) are exact. SO(3) duplicates include q and -q (and qw = 0),
// SO(2) ones the two names of the seam angle, pi and -pi.
template <Space S>
void expect_exact_at_zero(const S& space, const std::vector<std::vector<double>>& distinct) {
  StateStore store(space.state_size());
  for (int copy = 0; copy < 3; ++copy)
    for (const auto& x : distinct) store.add(x.data());
  const std::vector<Id> ids = iota_ids(store.size());
  RandomGrid grid(space, store, {.radius = 0.01, .grids = 1, .cell_side_factor = 1.0, .seed = 2});
  grid.build(ids);
  LinearIndex oracle(space, store);
  oracle.build(ids);
  std::vector<NeighborPair> got, want;
  grid.all_pairs_within(0.0, got);
  oracle.all_pairs_within(0.0, want);
  EXPECT_EQ(got, want);
  EXPECT_GE(want.size(), 3 * distinct.size());
  std::vector<Neighbor> a, b;
  for (Id q : ids) {
    grid.within(store[q], 0.0, a);
    oracle.within(store[q], 0.0, b);
    EXPECT_EQ(a, b) << "query " << q;
  }
}

TEST(RandomGridZero, DuplicatesAreFoundWithCertainty) {
  RealVector r6(6);
  Rng rng(51);
  std::vector<std::vector<double>> points(60, std::vector<double>(6));
  for (auto& p : points) r6.sample(rng, p.data());
  expect_exact_at_zero(r6, points);

  SO3 so3;
  std::vector<std::vector<double>> rotations;
  for (int k = 0; k < 20; ++k) {
    std::vector<double> q(4), minus(4);
    so3.sample(rng, q.data());
    for (int i = 0; i < 4; ++i) minus[i] = -q[i];
    rotations.push_back(q);
    rotations.push_back(minus);
  }
  rotations.push_back({0.6, 0.8, 0.0, 0.0});
  rotations.push_back({-0.6, -0.8, -0.0, -0.0});
  expect_exact_at_zero(so3, rotations);

  const auto se2 = make_se2();
  std::vector<std::vector<double>> poses = {
      {0.2, 0.3, std::numbers::pi}, {0.2, 0.3, -std::numbers::pi}, {0.7, 0.1, 0.5}, {0.7, 0.1, -3.0}};
  expect_exact_at_zero(se2, poses);
}

TEST(RandomGridZero, EmptySingletonAndTinyRadii) {
  StateStore store(3);
  RandomGrid<RealVector> grid(RealVector(3), store, {.radius = 0.1});
  std::vector<NeighborPair> pairs;
  std::vector<Neighbor> near;
  const double q[] = {0.5, 0.5, 0.5};
  grid.build({});
  grid.all_pairs_within(0.1, pairs);
  grid.within(q, 0.1, near);
  EXPECT_TRUE(pairs.empty());
  EXPECT_TRUE(near.empty());
  EXPECT_EQ(grid.size(), 0u);
  store.add(q);
  grid.insert(0);
  grid.all_pairs_within(0.1, pairs);
  grid.within(q, 0.0, near);
  EXPECT_TRUE(pairs.empty());
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0], (Neighbor{0, 0.0}));
  grid.within(q, -1.0, near);
  EXPECT_TRUE(near.empty());
  grid.within(q, std::nan(""), near);
  EXPECT_TRUE(near.empty());
}

// --- determinism ------------------------------------------------------------------

TEST(RandomGridDeterminism, SameSeedSameOutput) {
  RealVector space(9);
  StateStore store(9);
  Rng rng(61);
  std::vector<double> x(9);
  for (int i = 0; i < 1500; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  const std::vector<Id> ids = iota_ids(store.size());
  const double r = connection_radius(space.atoms(), 1500, 1.0).r_n;
  auto run = [&](std::uint64_t seed, bool incremental, std::vector<Id> order) {
    RandomGrid grid(space, store, {.radius = r, .cell_side_factor = 1.3, .seed = seed});
    if (incremental) {
      for (Id id : order) grid.insert(id);
    } else {
      grid.build(order);
    }
    std::vector<NeighborPair> out;
    grid.all_pairs_within(r, out);
    return out;
  };
  const auto first = run(7, false, ids);
  EXPECT_EQ(run(7, false, ids), first);
  // The answer is a function of the grids and the set, not of the order.
  std::vector<Id> shuffled = ids;
  for (std::size_t k = shuffled.size() - 1; k > 0; --k) std::swap(shuffled[k], shuffled[rng.below(k + 1)]);
  EXPECT_EQ(run(7, true, shuffled), first);
  EXPECT_NE(run(8, false, ids), first);

  // The tuned design is deterministic too.
  RandomGrid a(space, store, {.radius = r, .seed = 3}), b(space, store, {.radius = r, .seed = 3});
  a.build(ids);
  b.build(ids);
  EXPECT_EQ(a.grids(), b.grids());
  EXPECT_EQ(a.cell_side_factor(), b.cell_side_factor());
  std::vector<NeighborPair> pa, pb;
  a.all_pairs_within(r, pa);
  b.all_pairs_within(r, pb);
  EXPECT_EQ(pa, pb);
}

// --- contents, stats, radius ----------------------------------------------------

TEST(RandomGrid, RemoveAndReinsert) {
  RealVector space(4);
  StateStore store(4);
  Rng rng(71);
  std::vector<double> x(4);
  for (int i = 0; i < 800; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  const double r = 0.25;
  RandomGrid grid(space, store, {.radius = r, .seed = 1});
  grid.build(iota_ids(800));
  for (Id id = 0; id < 800; id += 3) EXPECT_TRUE(grid.remove(id));
  EXPECT_FALSE(grid.remove(0));
  EXPECT_FALSE(grid.remove(5000));
  std::vector<NeighborPair> pairs;
  grid.all_pairs_within(r, pairs);
  for (const NeighborPair& p : pairs) EXPECT_TRUE(p.i % 3 != 0 && p.j % 3 != 0);
  std::vector<Neighbor> near;
  grid.within(store[1], r, near);
  for (const Neighbor& n : near) EXPECT_NE(n.id % 3, 0u);
  std::vector<Id> listed;
  grid.list(listed);
  EXPECT_EQ(listed.size(), grid.size());
  EXPECT_EQ(grid.size(), 800u - 267u);
  for (Id id = 0; id < 800; id += 3) grid.insert(id);
  EXPECT_EQ(grid.size(), 800u);
  RandomGrid fresh(space, store, {.radius = r, .cell_side_factor = grid.cell_side_factor(), .seed = 1});
  fresh.build(iota_ids(800));
  std::vector<NeighborPair> again, want;
  grid.all_pairs_within(r, again);
  fresh.all_pairs_within(r, want);
  EXPECT_EQ(again, want);
}

TEST(RandomGrid, CountsItsWorkAndPrunes) {
  RealVector space(6);
  StateStore store(6);
  Rng rng(81);
  std::vector<double> x(6);
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  const double r = connection_radius(space.atoms(), n, 1.0).r_n;
  RandomGrid grid(space, store, {.radius = r});
  grid.build(iota_ids(n));
  std::vector<NeighborPair> pairs;
  grid.all_pairs_within(r, pairs);
  EXPECT_EQ(grid.stats().reported, pairs.size());
  EXPECT_EQ(grid.stats().nodes_visited, static_cast<std::uint64_t>(n) * grid.grids());
  EXPECT_GE(grid.stats().dist_evals, pairs.size());
  EXPECT_LT(grid.stats().dist_evals, n * (n - 1) / 2 / 4);  // far from all pairs
  grid.reset_stats();
  std::vector<Neighbor> near;
  grid.within(store[0], r, near);
  EXPECT_EQ(grid.stats().reported, near.size());
  EXPECT_LE(grid.stats().nodes_visited, static_cast<std::uint64_t>(grid.grids()));
  EXPECT_GE(grid.stats().dist_evals, near.size());
}

TEST(RandomGrid, RadiusBeyondTheDesign) {
  RealVector space(3);
  StateStore store(3);
  Rng rng(91);
  std::vector<double> x(3);
  for (int i = 0; i < 300; ++i) {
    space.sample(rng, x.data());
    store.add(x.data());
  }
  const std::vector<Id> ids = iota_ids(300);
  std::vector<NeighborPair> pairs, want;
  std::vector<Neighbor> near, truth;
  RandomGrid strict(space, store, {.radius = 0.1});
  strict.build(ids);
  EXPECT_THROW(strict.all_pairs_within(0.2, pairs), std::invalid_argument);
  EXPECT_THROW(strict.within(store[0], 0.2, near), std::invalid_argument);
  try {
    strict.within(store[0], 0.2, near);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the radius"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(strict.all_pairs_within(0.05, pairs));  // smaller radii use the grids

  LinearIndex oracle(space, store);
  oracle.build(ids);
  RandomGrid scan(space, store, {.radius = 0.1, .beyond_radius = GridBeyondRadius::kLinearScan});
  scan.build(ids);
  scan.all_pairs_within(0.2, pairs);
  oracle.all_pairs_within(0.2, want);
  EXPECT_EQ(pairs, want);
  scan.within(store[0], 0.2, near);
  oracle.within(store[0], 0.2, truth);
  EXPECT_EQ(near, truth);

  strict.set_radius(0.2);
  EXPECT_EQ(strict.radius(), 0.2);
  EXPECT_EQ(strict.size(), 300u);
  strict.all_pairs_within(0.2, pairs);
  EXPECT_GE(double(pairs.size()) / want.size(), kTarget - 0.01);
}

TEST(RandomGrid, ContractAndErrors) {
  StateStore store(3);
  RandomGrid<RealVector> grid(RealVector(3), store, {.radius = 0.1});
  EXPECT_EQ(grid.name(), "random_grid");
  EXPECT_FALSE(grid.exact());
  EXPECT_FALSE(grid.supports(NnQuery::kNearest));
  EXPECT_FALSE(grid.supports(NnQuery::kNearestK));
  EXPECT_TRUE(grid.supports(NnQuery::kWithin));
  EXPECT_TRUE(grid.supports(NnQuery::kAllPairs));
  EXPECT_TRUE(grid.supports(NnQuery::kInsert));
  EXPECT_TRUE(grid.supports(NnQuery::kRemove));
  const double q[] = {0, 0, 0};
  std::vector<Neighbor> out;
  EXPECT_THROW(grid.nearest(q), std::logic_error);
  EXPECT_THROW(grid.nearest_k(q, 3, out), std::logic_error);
  EXPECT_THROW(grid.insert(0), std::out_of_range);
  const Id missing[] = {4};
  EXPECT_THROW(grid.build(missing), std::out_of_range);

  auto make = [&](RandomGridOptions o) { RandomGrid<RealVector> g(RealVector(3), store, o); };
  EXPECT_THROW(make({}), std::invalid_argument);  // no radius
  EXPECT_THROW(make({.radius = -1.0}), std::invalid_argument);
  EXPECT_THROW(make({.radius = INFINITY}), std::invalid_argument);
  EXPECT_THROW(make({.radius = 0.1, .target_recall = 1.0}), std::invalid_argument);
  EXPECT_THROW(make({.radius = 0.1, .target_recall = 0.0}), std::invalid_argument);
  EXPECT_THROW(make({.radius = 0.1, .grids = -1}), std::invalid_argument);
  EXPECT_THROW(make({.radius = 0.1, .cell_side_factor = -1.0}), std::invalid_argument);
  EXPECT_THROW(make({.radius = 0.1, .grids = 50, .max_grids = 10}), std::invalid_argument);
  try {  // cells much smaller than r: many neighbours can never share one
    make({.radius = 0.1, .cell_side_factor = 0.4});
    ADD_FAILURE() << "an unreachable target was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("out of reach"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RandomGrid(RealVector(4), store, {.radius = 0.1}), std::invalid_argument);  // state sizes
  StateStore quaternions(20);
  EXPECT_THROW(RandomGrid(Power<SO3>(SO3(), 5), quaternions, {.radius = 0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace nncd
