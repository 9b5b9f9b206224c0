// KBest, which every k-NN query of every backend (the linear oracle's too)
// keeps its answer in, against sorting every candidate: the same k, in the
// same order, ties at the k-th distance keeping the smaller ids, on both of
// its layouts (a sorted array up to KBest::kSortedMax, cut back to k at 2k
// above), and with k above the candidates (every one kept, one sort at the
// end).

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "nncd/nn/k_best.hpp"

namespace nncd {
namespace {

// n candidates with distinct ids in random order and distances from a few
// values, so that ties at the k-th distance are the rule, not the exception.
std::vector<Neighbor> candidates(std::size_t n, std::mt19937& rng) {
  std::vector<Id> ids(n);
  std::iota(ids.begin(), ids.end(), Id{0});
  std::shuffle(ids.begin(), ids.end(), rng);
  std::uniform_int_distribution<int> level(0, 9);
  std::vector<Neighbor> out;
  for (Id id : ids) out.push_back({id, 0.25 * level(rng)});
  return out;
}

TEST(KBest, KeepsTheKClosestInOrderOnBothLayouts) {
  std::mt19937 rng(7);
  const std::size_t big = KBest::kSortedMax;
  for (std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{7}, big - 1, big, big + 1,
                        std::size_t{300}, std::size_t{5000}})
    for (std::size_t n : {std::size_t{0}, std::size_t{5}, big, std::size_t{1000}})
      for (int trial = 0; trial < 5; ++trial) {
        const std::vector<Neighbor> all = candidates(n, rng);
        std::vector<Neighbor> got, seen;
        KBest best(k, got);
        const std::size_t every = n > 100 ? 47 : 1;  // checking the bound sorts what was seen
        for (const Neighbor& c : all) {
          if (seen.size() % every != 0) {
            best.offer(c.id, c.distance);
            seen.push_back(c);
            continue;
          }
          // The bound is the k-th best of what was offered so far (sorted
          // layout), or between that and the k-th best of the first k
          // offered (the cut layout's, which lags between cuts).
          std::vector<Neighbor> sorted = seen;
          std::sort(sorted.begin(), sorted.end(), closer);
          const double inf = std::numeric_limits<double>::infinity();
          const double want_bound = k > 0 && sorted.size() >= k ? sorted[k - 1].distance : inf;
          if (k <= KBest::kSortedMax) {
            ASSERT_EQ(best.bound(), want_bound) << "k = " << k << ", n = " << n << ", after " << seen.size();
          } else {
            ASSERT_GE(best.bound(), want_bound) << "k = " << k << ", n = " << n << ", after " << seen.size();
            std::vector<Neighbor> first(seen.begin(), seen.begin() + std::ptrdiff_t(std::min(k, seen.size())));
            std::sort(first.begin(), first.end(), closer);
            const double loosest = seen.size() >= k ? first.back().distance : inf;
            ASSERT_LE(best.bound(), loosest) << "k = " << k << ", n = " << n << ", after " << seen.size();
          }
          best.offer(c.id, c.distance);
          seen.push_back(c);
        }
        best.finish();
        std::vector<Neighbor> want = all;
        std::sort(want.begin(), want.end(), closer);
        want.resize(std::min(k, want.size()));
        EXPECT_EQ(got, want) << "k = " << k << ", n = " << n << ", trial " << trial;
      }
}

TEST(KBest, AnOfferAtTheKthDistanceEntersOnlyWithASmallerId) {
  for (std::size_t k : {std::size_t{3}, KBest::kSortedMax + 3}) {
    std::vector<Neighbor> got;
    KBest best(k, got);
    for (Id id = 10; id < 10 + k; ++id) best.offer(id, 1.0);
    best.offer(100, 1.0);  // a larger id at the k-th distance: out
    best.offer(5, 1.0);    // a smaller one: in, and the largest id leaves
    best.finish();
    ASSERT_EQ(got.size(), k);
    EXPECT_EQ(got.front().id, Id{5});
    EXPECT_EQ(got.back().id, Id(10 + k - 2)) << "k = " << k;
  }
}

}  // namespace
}  // namespace nncd
