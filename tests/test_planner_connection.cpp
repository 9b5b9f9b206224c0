// The connection rule every planner uses (planner/connection.hpp): rnn and
// knn are Eq. 1 / k_n at n; rnn-heuristic connects within the Sec. 5.3
// radius *in the projection* onto the factors it keeps, checked here against
// brute force on SE(3), SE(2)^2 and a weighted compound, on every exact
// backend, with angles across the seam and antipodal quaternions in the set.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "nncd/core/rng.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/planner/connection.hpp"
#include "nncd/space/compound.hpp"
#include "nncd/space/power.hpp"
#include "nncd/space/se2.hpp"
#include "nncd/space/se3.hpp"
#include "nncd/space/spec.hpp"

namespace nncd {
namespace {

PlannerOptions heuristic_options(double eta = 1.0) {
  PlannerOptions o;
  o.connection = Connection::kRadiusHeuristic;
  o.eta = eta;
  return o;
}

// The weighted distance over the atoms of `kept` only, written from the
// atoms' definitions (not through CompoundSpace): Euclidean L2, SO(2) wrap,
// SO(3) acos|q1.q2|.
double brute_projected_distance(const std::vector<Atom>& kept, const double* a, const double* b) {
  double sum = 0.0;
  for (const Atom& atom : kept) {
    const double* x = a + atom.offset;
    const double* y = b + atom.offset;
    double d = 0.0;
    switch (atom.kind) {
      case AtomKind::kEuclideanL2: {
        for (int i = 0; i < atom.dim; ++i) d += (x[i] - y[i]) * (x[i] - y[i]);
        d = std::sqrt(d);
        break;
      }
      case AtomKind::kEuclideanL1:
        for (int i = 0; i < atom.dim; ++i) d += std::abs(x[i] - y[i]);
        break;
      case AtomKind::kSO2: {
        const double t = std::fmod(std::abs(x[0] - y[0]), 2 * std::numbers::pi);
        d = std::min(t, 2 * std::numbers::pi - t);
        break;
      }
      case AtomKind::kSO3: {
        double dot = 0.0;
        for (int i = 0; i < 4; ++i) dot += x[i] * y[i];
        d = std::acos(std::min(1.0, std::abs(dot)));
        break;
      }
    }
    sum += atom.weight * d;
  }
  return sum;
}

// Random states, plus for each a copy with the compact factors replaced by
// their far side (antipodal quaternion, angle half a turn on across the seam): the
// projection must not see the difference.
template <class S>
std::vector<double> states_with_seam_twins(const S& space, std::size_t count, std::uint64_t seed) {
  Rng rng(seed);
  const auto size = static_cast<std::size_t>(space.state_size());
  std::vector<double> out(2 * count * size);
  for (std::size_t i = 0; i < count; ++i) {
    double* s = out.data() + 2 * i * size;
    space.sample(rng, s);
    double* twin = s + size;
    std::copy(s, s + size, twin);
    for (const Atom& a : space.atoms()) {
      if (a.kind == AtomKind::kSO3)
        for (int j = 0; j < 4; ++j) twin[a.offset + j] = -twin[a.offset + j];
      if (a.kind == AtomKind::kSO2)  // the angle half a turn on, wrapped into [-pi, pi): across the seam
        twin[a.offset] += twin[a.offset] >= 0 ? -std::numbers::pi : std::numbers::pi;
    }
  }
  return out;
}

template <class S>
void expect_projected_balls(const S& space, std::size_t count, const std::vector<std::string>& expected_kept) {
  const std::vector<double> states = states_with_seam_twins(space, count, 7);
  const std::size_t n = states.size() / static_cast<std::size_t>(space.state_size());
  const PlannerOptions options = heuristic_options();
  const ConnectionSchedule schedule(space, options, n);
  ASSERT_TRUE(schedule.projected());
  const ConnectionRadius expected = connection_radius(space.atoms(), static_cast<double>(n), options.eta);
  ASSERT_TRUE(expected.heuristic_applies);
  std::vector<std::string> kept;
  for (const Atom& a : expected.effective_atoms) kept.push_back(a.spec());
  EXPECT_EQ(kept, expected_kept);
  const ConnectionRule rule = schedule.at(n);
  EXPECT_DOUBLE_EQ(rule.radius, expected.heuristic_r_n);
  EXPECT_GT(rule.radius, expected.r_n);  // the projected ball contains the plain one
  EXPECT_GT(rule.query_radius, rule.radius);

  for (const char* backend : {"linear", "kd_tree", "gnat", "cgal_kd"}) {
    SCOPED_TRACE(backend);
    StateStore store(space.state_size());
    for (std::size_t i = 0; i < n; ++i) store.add(states.data() + i * space.state_size());
    const auto index = make_index(backend, space, store);
    std::vector<Id> ids(n);
    for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<Id>(i);
    index->build(ids);
    std::vector<Neighbor> near;
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; i += 7) {
      const double* q = store[static_cast<Id>(i)];
      within_rule(*index, q, rule, near);
      std::set<Id> got;
      for (const Neighbor& nb : near) {
        got.insert(nb.id);
        EXPECT_NEAR(nb.distance, space.distance(q, store[nb.id]), 1e-12);  // costs: the full metric
      }
      std::set<Id> want;
      for (std::size_t j = 0; j < n; ++j)
        if (brute_projected_distance(expected.effective_atoms, q, store[static_cast<Id>(j)]) <= rule.radius)
          want.insert(static_cast<Id>(j));
      EXPECT_EQ(got, want) << "query " << i;
      // The seam twin is at projected distance 0: always a neighbour.
      EXPECT_TRUE(got.count(static_cast<Id>(i % 2 == 0 ? i + 1 : i - 1))) << "query " << i;
      total += got.size();
    }
    EXPECT_GT(total, 2 * n / 7) << "balls too small to test anything";
  }
}

TEST(Connection, HeuristicConnectsWithinTheProjectedBallOnSE3) {
  SE3 se3 = make_se3();
  se3.part<0>().set_bounds({0, 0, 0}, {100, 100, 100});
  expect_projected_balls(se3, 300, {"R3:1"});
}

TEST(Connection, HeuristicConnectsWithinTheProjectedBallOnSE2Squared) {
  SE2 se2 = make_se2(1.0, 0.5);
  se2.part<0>().set_bounds({0, 0}, {100, 100});
  expect_projected_balls(Power<SE2>(se2, 2), 300, {"R2:1", "R2:1"});
}

TEST(Connection, HeuristicConnectsWithinTheProjectedBallOnAWeightedCompound) {
  // R2 x SO2:0.25 x SO3:0.5: both compact factors saturate at this n.
  CompoundSpace space(parse_space_spec("R2:1xSO2:0.25xSO3:0.5").atoms());
  std::vector<Atom> atoms = space.atoms();
  atoms[0].lower = {0, 0};
  atoms[0].upper = {100, 100};
  const CompoundSpace bounded(atoms);
  expect_projected_balls(bounded, 300, {"R2:1"});
}

TEST(Connection, WithoutSaturationTheHeuristicIsPlainRnn) {
  SE3 se3 = make_se3();
  se3.part<0>().set_bounds({0, 0, 0}, {1, 1, 1});
  const PlannerOptions options = heuristic_options();
  const ConnectionSchedule schedule(se3, options, 1'000'000);
  const ConnectionRadius r = connection_radius(se3.atoms(), 1e6, 1.0);
  ASSERT_FALSE(r.heuristic_applies) << r.r_n;
  EXPECT_FALSE(schedule.projected());
  const ConnectionRule rule = schedule.at(1'000'000);
  EXPECT_EQ(rule.radius, r.r_n);
  EXPECT_EQ(rule.query_radius, r.r_n);
  EXPECT_EQ(rule.projection, nullptr);
}

TEST(Connection, HeuristicKeepsPlainRnnWhereTheProjectionWouldShrinkTheBall) {
  // Small translations next to SO(3)'s pi/2: a factor saturates, but the
  // radius of R^3 alone is below r_n, so projecting would lose neighbours.
  SE3 se3 = make_se3();
  se3.part<0>().set_bounds({0, 0, 0}, {4, 4, 4});
  const ConnectionRadius r = connection_radius(se3.atoms(), 600.0, 1.0);
  ASSERT_TRUE(r.heuristic_applies);
  ASSERT_LT(r.heuristic_r_n, r.r_n);
  const ConnectionSchedule schedule(se3, heuristic_options(), 600);
  EXPECT_FALSE(schedule.projected());
  EXPECT_EQ(schedule.at(600).radius, r.r_n);
  EXPECT_EQ(schedule.at(600).projection, nullptr);
}

TEST(Connection, RadiusAndKFollowNAsEq1AndKnSay) {
  SE3 se3 = make_se3();
  se3.part<0>().set_bounds({0, 0, 0}, {100, 100, 100});
  PlannerOptions options;
  options.eta = 1.5;
  options.connection = Connection::kRadius;
  const ConnectionSchedule rnn(se3, options, 5000);
  EXPECT_FALSE(rnn.projected());
  for (std::size_t n : {2u, 10u, 100u, 5000u})
    EXPECT_EQ(rnn.at(n).radius, connection_radius(se3.atoms(), static_cast<double>(n), 1.5).r_n) << n;
  EXPECT_GT(rnn.at(100).radius, rnn.at(5000).radius);
  options.connection = Connection::kRadiusHeuristic;
  const ConnectionSchedule heuristic(se3, options, 5000);
  ASSERT_TRUE(heuristic.projected());
  // Decided at n_max: applies at every smaller n, with the projected radius there.
  for (std::size_t n : {10u, 100u, 5000u}) {
    const ConnectionRadius r = connection_radius(se3.atoms(), static_cast<double>(n), 1.5);
    ASSERT_TRUE(r.heuristic_applies) << n;
    EXPECT_DOUBLE_EQ(heuristic.at(n).radius, r.heuristic_r_n) << n;
  }
  options.connection = Connection::kKNearest;
  const ConnectionSchedule knn(se3, options, 5000);
  for (std::size_t n : {2u, 100u, 5000u}) {
    EXPECT_EQ(knn.at(n).k, static_cast<std::size_t>(k_n(6, static_cast<double>(n)))) << n;
    EXPECT_EQ(knn.at(n).radius, 0.0);
  }
}

TEST(Connection, KNearestAsksForKPlusExtra) {
  RealVector box(2);
  box.set_bounds({0, 0}, {1, 1});
  StateStore store(2);
  Rng rng(3);
  std::vector<double> s(2);
  for (int i = 0; i < 100; ++i) {
    box.sample(rng, s.data());
    store.add(s.data());
  }
  const auto index = make_index("kd_tree", box, store);
  std::vector<Id> ids(100);
  for (Id i = 0; i < 100; ++i) ids[i] = i;
  index->build(ids);
  PlannerOptions options;
  options.connection = Connection::kKNearest;
  const ConnectionRule rule = ConnectionSchedule(box, options, 100).at(100);
  std::vector<Neighbor> near;
  connection_neighbors(*index, store[0], rule, near, 1);
  EXPECT_EQ(near.size(), rule.k + 1);
  EXPECT_EQ(near.front().id, 0u);  // the query itself, at distance 0
}

}  // namespace
}  // namespace nncd
