#pragma once
// What the planner tests share: counting / recording wrappers of CD and LP,
// the inflation margin that makes a discrete LP safe, and the independent
// path check every returned path must pass.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "nncd/collision/checker.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/local/inflation.hpp"
#include "nncd/nn/state_store.hpp"
#include "nncd/planner/options.hpp"
#include "nncd/planner/result.hpp"
#include "nncd/scenario/problem.hpp"
#include "nncd/scenario/problem_space.hpp"

namespace nncd {

// For gtest's parameter names (ADL finds it next to Connection).
inline void PrintTo(Connection c, std::ostream* os) { *os << connection_name(c); }

}  // namespace nncd

namespace nncd::testing_planners {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// `text` with every character gtest does not allow in a name made '_'.
inline std::string test_name(std::string text) {
  for (char& ch : text)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return text;
}

struct CountingChecker {
  Checker& inner;
  std::uint64_t calls = 0;
  bool valid(const double* s) {
    ++calls;
    return inner.valid(s);
  }
};

// Records every LP call as a pair of store ids, with its answer.
template <class Lp>
struct RecordingLp {
  Lp& inner;
  const StateStore& store;
  std::vector<std::array<Id, 2>> asked;
  std::vector<bool> answers;
  bool valid_motion(const double* a, const double* b, MotionLabel label) {
    const auto id = [&](const double* s) { return static_cast<Id>((s - store[0]) / store.state_size()); };
    asked.push_back({id(a), id(b)});
    answers.push_back(inner.valid_motion(a, b, label));
    return answers.back();
  }
};

inline PlannerOptions options_for(std::size_t samples, Connection connection, std::uint64_t seed = 1) {
  PlannerOptions o;
  o.samples = samples;
  o.connection = connection;
  o.seed = seed;
  return o;
}

// The margin that makes the planner's discrete LP safe (Sec. 4.4): a point
// robot in R^d moves 1 per unit distance; scenes by their robots.
template <class S>
double safe_margin(const Problem& problem, const S& space, const PlannerOptions& options) {
  const double segment = options.spacing.segment_length(space.extent());
  const double l = problem.scene ? displacement_per_distance(*problem.scene, 1.0, 1.0) : 1.0;
  return inflation_margin(l, segment);
}

// The independent check: a fresh, uninflated checker at 1/20 of the
// planner's spacing along every segment; start and goal the problem's; the
// cost the sum of the segments' distances.
inline void expect_valid_path(const Problem& problem, const PlannerOptions& options, const PlannerResult& result) {
  ASSERT_TRUE(result.solved);
  ASSERT_GE(result.path.size(), 2u);
  EXPECT_EQ(result.path.front(), problem.start);
  EXPECT_EQ(result.path.back(), problem.goal);
  with_problem_space(problem, [&](const auto& space) {
    const auto checker = problem.make_checker();
    const double step = options.spacing.segment_length(space.extent()) / 20.0;
    std::vector<double> s(static_cast<std::size_t>(space.state_size()));
    double cost = 0.0;
    for (std::size_t i = 0; i + 1 < result.path.size(); ++i) {
      const double* a = result.path[i].data();
      const double* b = result.path[i + 1].data();
      const double d = space.distance(a, b);
      cost += d;
      const int n = std::max(1, static_cast<int>(std::ceil(d / step)));
      for (int j = 0; j <= n; ++j) {
        space.interpolate(a, b, static_cast<double>(j) / n, s.data());
        ASSERT_TRUE(checker->valid(s.data())) << "segment " << i << " at " << j << "/" << n;
      }
    }
    EXPECT_NEAR(result.cost, cost, 1e-9 * std::max(1.0, cost));
  });
}

}  // namespace nncd::testing_planners
