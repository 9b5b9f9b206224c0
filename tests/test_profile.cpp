// The profiler: clock calibration, time() and counts, the timed index,
// checker (call by call and batch) and local planner, and chi.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "nncd/collision/fcl_checker.hpp"
#include "nncd/collision/hypercube_checker.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/profile/profiler.hpp"
#include "nncd/profile/timed_checker.hpp"
#include "nncd/profile/timed_index.hpp"
#include "nncd/profile/timed_motion.hpp"
#include "nncd/space/euclidean.hpp"
#include "scene_fixtures.hpp"

namespace nncd {
namespace {

std::vector<double> uniform_states(int dim, int count, std::uint64_t seed, double lo = 0.0, double hi = 1.0) {
  Rng rng(seed);
  std::vector<double> s(static_cast<std::size_t>(dim) * count);
  for (double& x : s) x = rng.uniform(lo, hi);
  return s;
}

void spin_for(std::chrono::microseconds d) {
  const auto until = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < until) {
  }
}

TEST(Profiler, ClockOverheadIsPositiveAndBelowAMicrosecond) {
  const double ns = Profiler::clock_overhead_ns();
  std::printf("clock overhead: %.2f ns\n", ns);
  EXPECT_GT(ns, 0.0);
  EXPECT_LT(ns, 1000.0);
  EXPECT_EQ(Profiler::clock_overhead_ns(), ns);  // calibrated once
  Profiler on;
  EXPECT_EQ(on.profile().clock_overhead_ns, ns);
}

TEST(Profiler, TimeAddsToItsSlotAndCounts) {
  Profiler prof;
  const int r = prof.time(Primitive::kGraph, [] {
    spin_for(std::chrono::microseconds(2000));
    return 7;
  });
  EXPECT_EQ(r, 7);
  int side = 0;
  prof.time(Primitive::kGraph, [&] { ++side; });  // void bodies work too
  EXPECT_EQ(side, 1);
  const Profile& p = prof.profile();
  EXPECT_EQ(p.count(Primitive::kGraph), 2u);
  EXPECT_GE(p.time(Primitive::kGraph), 1.9e-3);
  EXPECT_LT(p.time(Primitive::kGraph), 0.5);
  for (std::size_t i = 0; i < kPrimitiveCount; ++i) {
    if (i == static_cast<std::size_t>(Primitive::kGraph)) continue;
    EXPECT_EQ(p.counts[i], 0u) << i;
    EXPECT_EQ(p.seconds[i], 0.0) << i;
  }
  // A reference comes back as a reference.
  int x = 1;
  int& ref = prof.time(Primitive::kCd, [&]() -> int& { return x; });
  EXPECT_EQ(&ref, &x);
  // An empty body costs (about) nothing once the overhead is taken off.
  // Best of 5 rounds, so a preemption in one round does not fail the test.
  double best = 1.0;
  for (int round = 0; round < 5; ++round) {
    Profiler empty;
    for (int i = 0; i < 2000; ++i) empty.time(Primitive::kNearest, [] {});
    EXPECT_EQ(empty.profile().count(Primitive::kNearest), 2000u);
    best = std::min(best, empty.profile().time(Primitive::kNearest) / 2000);
  }
  std::printf("empty body, overhead taken off: %.2f ns/call\n", best * 1e9);
  EXPECT_LT(best, 50e-9);
  prof.add(Primitive::kLp, 0.25, 3);
  EXPECT_EQ(p.time(Primitive::kLp), 0.25);
  EXPECT_EQ(p.count(Primitive::kLp), 3u);
}

TEST(Profiler, DisabledReadsNoClockButCounts) {
  Profiler prof(false);
  EXPECT_FALSE(prof.enabled());
  int runs = 0;
  for (int i = 0; i < 5; ++i)
    prof.time(Primitive::kNearest, [&] {
      ++runs;
      spin_for(std::chrono::microseconds(100));
    });
  EXPECT_EQ(runs, 5);
  EXPECT_EQ(prof.profile().count(Primitive::kNearest), 5u);
  EXPECT_EQ(prof.profile().time(Primitive::kNearest), 0.0);
  EXPECT_EQ(prof.profile().clock_overhead_ns, 0.0);
  // The run's total is still measured.
  prof.start();
  spin_for(std::chrono::microseconds(500));
  prof.stop();
  EXPECT_GT(prof.profile().total_seconds, 4e-4);
}

TEST(TimedIndex, AnswersAsTheWrappedIndexAndCountsEachQuery) {
  RealVector space(3);
  StateStore store(3);
  const auto states = uniform_states(3, 600, 11);
  for (int i = 0; i < 600; ++i) store.add(states.data() + 3 * i);
  std::vector<Id> first(500);
  for (Id i = 0; i < 500; ++i) first[i] = i;

  auto oracle = make_index("linear", space, store);
  auto tree = make_index("kd_tree", space, store);
  oracle->build(first);
  Profiler prof;
  TimedIndex timed(*tree, prof);
  NearestNeighbors& nn = timed;  // as planners hold it
  nn.build(first);
  for (Id i = 500; i < 600; ++i) {
    nn.insert(i);
    oracle->insert(i);
  }
  EXPECT_EQ(nn.size(), 600u);
  EXPECT_EQ(nn.name(), tree->name());

  const auto queries = uniform_states(3, 50, 12);
  std::vector<Neighbor> got, want;
  for (int q = 0; q < 50; ++q) {
    const double* x = queries.data() + 3 * q;
    ASSERT_EQ(nn.nearest(x), oracle->nearest(x));
    nn.nearest_k(x, 10, got);
    oracle->nearest_k(x, 10, want);
    ASSERT_EQ(got, want);
    nn.within(x, 0.2, got);
    oracle->within(x, 0.2, want);
    ASSERT_EQ(got, want);
  }
  std::vector<NeighborPair> pairs, want_pairs;
  nn.all_pairs_within(0.08, pairs);
  oracle->all_pairs_within(0.08, want_pairs);
  EXPECT_EQ(pairs, want_pairs);
  if (nn.supports(NnQuery::kRemove)) {
    EXPECT_TRUE(nn.remove(3));
    EXPECT_FALSE(nn.remove(3));
    EXPECT_EQ(nn.size(), 599u);
  }

  const Profile& p = prof.profile();
  EXPECT_EQ(p.count(Primitive::kNearest), 50u);
  EXPECT_EQ(p.count(Primitive::kKNearest), 50u);
  EXPECT_EQ(p.count(Primitive::kRNearest), 50u);
  EXPECT_EQ(p.count(Primitive::kAllPairs), 1u);
  EXPECT_EQ(p.nn_upkeep, 101u + (nn.supports(NnQuery::kRemove) ? 2u : 0u));
  EXPECT_EQ(p.dist_evals, tree->stats().dist_evals);
  EXPECT_GT(p.dist_evals, 0u);
  EXPECT_EQ(nn.stats().dist_evals, tree->stats().dist_evals);  // mirrored through the base
  EXPECT_EQ(timed.stats().reported, tree->stats().reported);
  EXPECT_GT(p.time(Primitive::kNearest), 0.0);
  EXPECT_GT(p.time(Primitive::kRNearest), 0.0);
  EXPECT_GT(p.nn_seconds(), 0.0);
}

TEST(TimedChecker, CallByCallOnFcl) {
  const Scene scene = test::spatial_scene(2, 8, 5);
  const auto poses = test::random_poses(scene, 400, 6);
  FclChecker fcl(scene), reference(scene);
  Profiler prof;
  TimedChecker timed(fcl, prof, {}, CdTiming::kCallByCall);
  EXPECT_TRUE(timed.timed_each_call());
  EXPECT_EQ(timed.name(), "fcl");
  EXPECT_EQ(timed.state_size(), scene.state_size());
  const int n = scene.state_size();
  std::uint64_t invalid = 0;
  for (int i = 0; i < 400; ++i) {
    const bool ok = timed.valid(poses.data() + n * i);
    ASSERT_EQ(ok, reference.valid(poses.data() + n * i)) << i;
    invalid += !ok;
  }
  prof.stop();
  const Profile& p = prof.profile();
  EXPECT_EQ(p.count(Primitive::kCd), 400u);
  EXPECT_EQ(p.count(Primitive::kCdInLp), 0u);
  EXPECT_EQ(timed.stats().calls, 400u);
  EXPECT_EQ(timed.stats().invalid, invalid);
  EXPECT_EQ(timed.stats().narrow_phase, reference.stats().narrow_phase);
  const double per_call = p.cd_seconds() / 400;
  std::printf("fcl call by call: %.1f ns/call\n", per_call * 1e9);
  EXPECT_GT(per_call, 0.5e-9);
  EXPECT_LT(per_call, 1e-3);
  EXPECT_TRUE(p.timing_notes.empty());

  // Auto: the probe says which mode; either way the counts are exact.
  Profiler auto_prof;
  TimedChecker probed(fcl, auto_prof, std::span<const double>(poses.data(), 300 * static_cast<std::size_t>(n)));
  std::printf("fcl probe: %.1f ns/call -> %s\n", probed.probe_ns(), probed.batch() ? "batch" : "call by call");
  EXPECT_GT(probed.probe_ns(), 0.0);
  EXPECT_EQ(probed.batch(), probed.probe_ns() < TimedChecker::kBatchFactor * Profiler::clock_overhead_ns());
  for (int i = 0; i < 400; ++i) probed.valid(poses.data() + n * i);
  auto_prof.stop();
  EXPECT_EQ(auto_prof.profile().count(Primitive::kCd), 400u);
  EXPECT_EQ(probed.stats().calls, 400u);
  EXPECT_GT(auto_prof.profile().cd_seconds(), 0.0);
}

TEST(TimedChecker, BatchOnTheHypercube) {
  const HypercubeWorld world{.dimension = 8, .lower = 0.25, .upper = 0.75};
  HypercubeChecker hc(world), reference(world);
  const auto states = uniform_states(8, 20000, 21, -0.05, 1.05);
  const auto probe = uniform_states(8, 300, 22);
  Profiler prof;
  TimedChecker timed(hc, prof, probe);
  std::printf("hypercube d=8 probe: %.2f ns/call (threshold %.1f ns)\n", timed.probe_ns(),
              TimedChecker::kBatchFactor * Profiler::clock_overhead_ns());
  ASSERT_TRUE(timed.batch());
  EXPECT_FALSE(timed.timed_each_call());
  prof.start();
  std::uint64_t invalid = 0;
  for (int i = 0; i < 20000; ++i) {
    const bool ok = timed.valid(states.data() + 8 * i);
    ASSERT_EQ(ok, reference.valid(states.data() + 8 * i));
    invalid += !ok;
  }
  EXPECT_EQ(prof.profile().time(Primitive::kCd), 0.0);  // not yet: finish() times
  prof.stop();                                          // runs finish()
  const Profile& p = prof.profile();
  EXPECT_EQ(p.count(Primitive::kCd), 20000u);
  EXPECT_EQ(timed.reservoir_size(), TimedChecker::kReservoir);
  const double per_call = p.cd_seconds() / 20000;
  std::printf("hypercube d=8 batch: %.2f ns/call\nnotes: %s", per_call * 1e9, p.timing_notes.c_str());
  EXPECT_NEAR(per_call, timed.batch_ns() * 1e-9, 1e-15);
  EXPECT_GT(per_call, 0.5e-9);
  EXPECT_LT(per_call, 1e-6);
  EXPECT_NE(p.timing_notes.find("cd: batch-timed"), std::string::npos);
  // stats(): the planner's calls only, not the probe or the timing passes.
  EXPECT_EQ(timed.stats().calls, 20000u);
  EXPECT_EQ(timed.stats().invalid, invalid);
  EXPECT_EQ(timed.stats().out_of_bounds, reference.stats().out_of_bounds);
  EXPECT_GT(hc.stats().calls, 20000u);

  // Incremental: a second stop() adds only the new calls, one note line.
  for (int i = 0; i < 1000; ++i) timed.valid(states.data() + 8 * i);
  prof.stop();
  EXPECT_EQ(p.count(Primitive::kCd), 21000u);
  EXPECT_NEAR(p.cd_seconds(), per_call * 20000 + timed.batch_ns() * 1e-9 * 1000, 1e-12);
  EXPECT_EQ(std::count(p.timing_notes.begin(), p.timing_notes.end(), '\n'), 1);
}

TEST(TimedChecker, ReservoirIsUniform) {
  // Calls ask states whose first coordinate is the call index: the kept
  // indices of 40960 calls should spread evenly over ten bins.
  const int calls = 40960;
  struct Recorder final : Checker {
    std::vector<double> seen;
    std::string name() const override { return "rec"; }
    int state_size() const override { return 1; }
    bool valid(const double* s) override {
      seen.push_back(*s);
      return true;
    }
  } rec;
  Profiler p2;
  TimedChecker t2(rec, p2, {}, CdTiming::kBatch);
  for (int i = 0; i < calls; ++i) {
    const double x = static_cast<double>(i) / calls;
    t2.valid(&x);
  }
  rec.seen.clear();
  t2.finish();  // warm-up pass + 20 passes, each >= 4096 calls, over the reservoir
  ASSERT_GE(rec.seen.size(), TimedChecker::kReservoir);
  std::array<int, 10> bins{};
  for (std::size_t i = 0; i < TimedChecker::kReservoir; ++i) ++bins[static_cast<std::size_t>(rec.seen[i] * 10)];
  for (int b : bins) {
    EXPECT_GT(b, 300) << "bin";  // expected 409.6, sd ~19
    EXPECT_LT(b, 520) << "bin";
  }
}

template <CdTiming Mode>
void check_timed_motion() {
  const HypercubeWorld world{.dimension = 2, .lower = 0.3, .upper = 0.7};
  HypercubeChecker hc(world), plain_checker(world);
  RealVector space(2);
  Profiler prof;
  TimedChecker timed(hc, prof, {}, Mode);
  TimedMotionValidator lp(space, timed, MotionSpacing::resolution(0.01), prof);
  DiscreteMotionValidator plain(space, plain_checker, MotionSpacing::resolution(0.01));
  EXPECT_EQ(lp.segment_length(), plain.segment_length());
  const auto a = uniform_states(2, 300, 31), b = uniform_states(2, 300, 32);
  std::uint64_t want_a = 0, want_b = 0;
  prof.start();
  for (int i = 0; i < 300; ++i) {
    const auto label = static_cast<MotionLabel>(i % 3);
    want_a += label == MotionLabel::kA;
    want_b += label == MotionLabel::kB;
    timed.valid(a.data() + 2 * i);  // a CD call outside LP
    ASSERT_EQ(lp.valid_motion(a.data() + 2 * i, b.data() + 2 * i, label),
              plain.valid_motion(a.data() + 2 * i, b.data() + 2 * i, label))
        << i;
  }
  EXPECT_FALSE(timed.in_lp());
  prof.stop();
  const Profile& p = prof.profile();
  EXPECT_EQ(p.count(Primitive::kLp), 300u);
  EXPECT_EQ(p.lp_a, want_a);
  EXPECT_EQ(p.lp_b, want_b);
  EXPECT_EQ(lp.stats().total_motions(), 300u);
  EXPECT_EQ(lp.stats().cd_calls, plain.stats().cd_calls);
  EXPECT_EQ(p.count(Primitive::kCdInLp), lp.stats().total_cd_calls());
  EXPECT_EQ(p.count(Primitive::kCd), lp.stats().total_cd_calls() + 300u);
  EXPECT_GE(p.count(Primitive::kCd), p.count(Primitive::kCdInLp));
  EXPECT_GT(p.time(Primitive::kCdInLp), 0.0);
  EXPECT_GE(p.time(Primitive::kCd), p.time(Primitive::kCdInLp));
  EXPECT_GE(p.time(Primitive::kLp), p.time(Primitive::kCdInLp) * (Mode == CdTiming::kBatch ? 0.5 : 1.0));
  std::printf("%s: lp %.1f ns/motion, cd_in_lp %.1f ns/call, cd %.1f ns/call\n",
              Mode == CdTiming::kBatch ? "batch" : "call by call", p.time(Primitive::kLp) / 300 * 1e9,
              p.time(Primitive::kCdInLp) / static_cast<double>(p.count(Primitive::kCdInLp)) * 1e9,
              p.cd_seconds() / static_cast<double>(p.count(Primitive::kCd)) * 1e9);
}

TEST(TimedMotionValidator, CountsLpLabelsAndCdInLpCallByCall) { check_timed_motion<CdTiming::kCallByCall>(); }
TEST(TimedMotionValidator, CountsLpLabelsAndCdInLpBatch) { check_timed_motion<CdTiming::kBatch>(); }

TEST(TimedMotionValidator, OverAPlainCheckerCountsCdInLpFromTheLp) {
  const HypercubeWorld world{.dimension = 2, .lower = 0.3, .upper = 0.7};
  HypercubeChecker hc(world);
  RealVector space(2);
  Profiler prof;
  TimedMotionValidator<RealVector, HypercubeChecker> lp(space, hc, MotionSpacing::step(0.05), prof);
  const double a[2] = {0.1, 0.1}, b[2] = {0.9, 0.1};
  EXPECT_TRUE(lp.valid_motion(a, b, MotionLabel::kA));
  EXPECT_EQ(prof.profile().count(Primitive::kLp), 1u);
  EXPECT_EQ(prof.profile().lp_a, 1u);
  EXPECT_EQ(prof.profile().count(Primitive::kCdInLp), lp.stats().total_cd_calls());
  EXPECT_EQ(prof.profile().count(Primitive::kCdInLp), hc.stats().calls);
}

TEST(TimedMotionValidator, DisabledCountsOnly) {
  const HypercubeWorld world{.dimension = 2, .lower = 0.3, .upper = 0.7};
  HypercubeChecker hc(world);
  RealVector space(2);
  Profiler prof(false);
  TimedChecker timed(hc, prof, uniform_states(2, 300, 1));
  EXPECT_FALSE(timed.batch());
  EXPECT_FALSE(timed.timed_each_call());
  TimedMotionValidator lp(space, timed, MotionSpacing::step(0.05), prof);
  const double a[2] = {0.1, 0.1}, b[2] = {0.9, 0.1};
  EXPECT_TRUE(lp.valid_motion(a, b, MotionLabel::kB));
  prof.stop();
  const Profile& p = prof.profile();
  EXPECT_EQ(p.count(Primitive::kLp), 1u);
  EXPECT_EQ(p.lp_b, 1u);
  EXPECT_EQ(p.count(Primitive::kCdInLp), lp.stats().total_cd_calls());
  EXPECT_EQ(p.count(Primitive::kCd), lp.stats().total_cd_calls());
  for (double s : p.seconds) EXPECT_EQ(s, 0.0);
  EXPECT_TRUE(p.timing_notes.empty());
}

TEST(Profile, OtherSecondsAndChi) {
  Profile p;
  EXPECT_EQ(p.chi(), 0.0);
  p.total_seconds = 10.0;
  p.time(Primitive::kNearest) = 1.0;
  p.time(Primitive::kKNearest) = 0.5;
  p.time(Primitive::kRNearest) = 0.25;
  p.time(Primitive::kAllPairs) = 0.25;
  p.time(Primitive::kCd) = 4.0;
  p.time(Primitive::kCdInLp) = 3.0;
  p.time(Primitive::kLp) = 3.5;
  p.time(Primitive::kGraph) = 1.0;
  EXPECT_DOUBLE_EQ(p.nn_seconds(), 2.0);
  EXPECT_DOUBLE_EQ(p.cd_seconds(), 4.0);
  EXPECT_DOUBLE_EQ(p.chi(), 0.5);
  EXPECT_DOUBLE_EQ(p.other_seconds(), 10.0 - 2.0 - 4.0 - 1.0 - 0.5);
  p.total_seconds = 1.0;  // clamped, never negative
  EXPECT_EQ(p.other_seconds(), 0.0);
}

}  // namespace
}  // namespace nncd
