// sort_closest_first(), which orders every backend's results, against
// std::sort under closer(): the same order, ties by id, on both of its
// paths (std::sort below kRadixSortMin, the radix sort above), including
// distances that share the radix key and differ only in their low bits.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "nncd/nn/neighbor_sort.hpp"

namespace nncd {
namespace {

// Distinct ids in random order, distances from `distance(i, rng)`.
template <class Distance>
std::vector<Neighbor> results(std::size_t n, std::mt19937& rng, Distance distance) {
  std::vector<Id> ids(n);
  std::iota(ids.begin(), ids.end(), Id{0});
  std::shuffle(ids.begin(), ids.end(), rng);
  std::vector<Neighbor> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back({ids[i], distance(i, rng)});
  return out;
}

void expect_sorted_as_std_sort(std::vector<Neighbor> got, const char* what) {
  std::vector<Neighbor> want = got;
  std::sort(want.begin(), want.end(), closer);
  sort_closest_first(got);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    ASSERT_EQ(got[i], want[i]) << what << ", n = " << got.size() << ", at " << i;
}

const std::vector<std::size_t> kSizes = {0, 1, 2, kRadixSortMin - 1, kRadixSortMin, kRadixSortMin + 1, 1000, 20000};

TEST(SortClosestFirst, OrdersUniformDistancesAsStdSort) {
  std::mt19937 rng(11);
  for (std::size_t n : kSizes)
    expect_sorted_as_std_sort(
        results(n, rng,
                [](std::size_t, std::mt19937& g) { return std::uniform_real_distribution<double>(0.0, 3.0)(g); }),
        "uniform");
}

TEST(SortClosestFirst, BreaksTiesByIdOnLongRunsOfEqualDistances) {
  std::mt19937 rng(12);
  for (std::size_t n : kSizes)
    expect_sorted_as_std_sort(
        results(n, rng, [](std::size_t, std::mt19937& g) { return 0.5 * std::uniform_int_distribution<int>(0, 4)(g); }),
        "five levels");
}

TEST(SortClosestFirst, OrdersDistancesThatDifferOnlyInTheirLowBits) {
  // 1 + i ulp: every key equal (the upper 32 bits), every distance distinct.
  std::mt19937 rng(13);
  for (std::size_t n : kSizes)
    expect_sorted_as_std_sort(results(n, rng,
                                      [](std::size_t i, std::mt19937&) {
                                        double d = 1.0;
                                        for (std::size_t step = 0; step < i % 97; ++step) d = std::nextafter(d, 2.0);
                                        return d;
                                      }),
                              "ulps apart");
}

TEST(SortClosestFirst, OrdersZerosSubnormalsHugeAndInfiniteDistances) {
  const std::vector<double> odd = {0.0,
                                   -0.0,
                                   std::numeric_limits<double>::denorm_min(),
                                   1e-310,
                                   1e-300,
                                   1.0,
                                   1e300,
                                   std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::infinity()};
  std::mt19937 rng(14);
  for (std::size_t n : kSizes)
    expect_sorted_as_std_sort(results(n, rng,
                                      [&](std::size_t, std::mt19937& g) {
                                        return odd[std::uniform_int_distribution<std::size_t>(0, odd.size() - 1)(g)];
                                      }),
                              "odd values");
}

}  // namespace
}  // namespace nncd
