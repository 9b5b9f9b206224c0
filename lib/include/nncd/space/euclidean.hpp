#pragma once
// R^d with the L2 or the L1 metric, over an axis-aligned box (the unit cube
// unless set). D is the dimension at compile time, or kDynamic.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "nncd/space/box_gaps.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

enum class Norm { kL2, kL1 };

template <int D = kDynamic, Norm N = Norm::kL2>
class Euclidean {
 public:
  static constexpr int kStaticSize = D;

  Euclidean() requires(D != kDynamic) : Euclidean(D) {}
  explicit Euclidean(int d) : dim_(d), lower_(d, 0.0), upper_(d, 1.0) {
    if (d < 1 || (D != kDynamic && d != D)) throw std::invalid_argument("Euclidean: bad dimension");
  }

  /// Sets the box [lower, upper]; each upper must exceed its lower.
  void set_bounds(std::vector<double> lower, std::vector<double> upper) {
    if (static_cast<int>(lower.size()) != dim_ || static_cast<int>(upper.size()) != dim_)
      throw std::invalid_argument("Euclidean::set_bounds: wrong number of bounds");
    for (int i = 0; i < dim_; ++i)
      if (!(upper[i] > lower[i])) throw std::invalid_argument("Euclidean::set_bounds: empty box");
    lower_ = std::move(lower);
    upper_ = std::move(upper);
  }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }

  int dimension() const { return size(); }
  int state_size() const { return size(); }

  double distance(const double* a, const double* b) const {
    double sum = 0.0;
    if constexpr (N == Norm::kL2) {
      for (int i = 0; i < size(); ++i) {
        const double diff = a[i] - b[i];
        sum += diff * diff;
      }
      return std::sqrt(sum);
    } else {
      for (int i = 0; i < size(); ++i) sum += std::abs(a[i] - b[i]);
      return sum;
    }
  }

  /// distance(a, b) when it is <= bound (the very same value), else some
  /// value > bound, found sooner: L2 stops summing squares once past bound^2.
  double distance_within(const double* a, const double* b, double bound) const {
    if constexpr (N == Norm::kL2) {
      // Rounding can put bound^2 a hair below a sum whose root is exactly
      // bound; the margin keeps such ties, which the caller then compares
      // exactly.
      const double limit = bound * bound * (1.0 + 1e-12);
      double sum = 0.0;
      for (int i = 0; i < size(); ++i) {
        const double diff = a[i] - b[i];
        sum += diff * diff;
        if ((i & 3) == 3 && sum > limit) return std::sqrt(sum);
      }
      return std::sqrt(sum);
    } else {
      double sum = 0.0;
      for (int i = 0; i < size(); ++i) {
        sum += std::abs(a[i] - b[i]);
        if ((i & 3) == 3 && sum > bound) return sum;
      }
      return sum;
    }
  }

  void interpolate(const double* a, const double* b, double t, double* out) const {
    for (int i = 0; i < size(); ++i) out[i] = a[i] + t * (b[i] - a[i]);
  }

  void sample(Rng& rng, double* out) const {
    for (int i = 0; i < size(); ++i) out[i] = rng.uniform(lower_[i], upper_[i]);
  }

  /// A lower bound of distance(q, x) over every x in the box [lo, hi] (for
  /// trees): here exact, the distance to the box.
  double box_lower_bound(const double* q, const double* lo, const double* hi) const {
    constexpr int kChunk = 8;
    double gap[kChunk];
    double sum = 0.0;
    for (int start = 0; start < size(); start += kChunk) {
      const int n = std::min(kChunk, size() - start);
      box_gaps::gaps(q + start, lo + start, hi + start, n, gap);  // no branch per coordinate (box_gaps.hpp)
      for (int i = 0; i < n; ++i) sum += N == Norm::kL2 ? gap[i] * gap[i] : gap[i];
    }
    return N == Norm::kL2 ? std::sqrt(sum) : sum;
  }

  /// A lower bound of distance(x, y) over x in box 1 and y in box 2.
  double box_box_lower_bound(const double* lo1, const double* hi1, const double* lo2, const double* hi2) const {
    double sum = 0.0;
    for (int i = 0; i < size(); ++i) {
      const double gap = std::max({0.0, lo2[i] - hi1[i], lo1[i] - hi2[i]});
      sum += N == Norm::kL2 ? gap * gap : gap;
    }
    return N == Norm::kL2 ? std::sqrt(sum) : sum;
  }

  /// States are their own canonical representatives.
  void canonicalize(double*) const {}

  double extent() const {
    double sum = 0.0;
    for (int i = 0; i < size(); ++i) {
      const double side = upper_[i] - lower_[i];
      sum += N == Norm::kL2 ? side * side : side;
    }
    return N == Norm::kL2 ? std::sqrt(sum) : sum;
  }

  double measure() const {
    double volume = 1.0;
    for (int i = 0; i < size(); ++i) volume *= upper_[i] - lower_[i];
    return volume;
  }

  std::vector<Atom> atoms() const {
    Atom atom{N == Norm::kL2 ? AtomKind::kEuclideanL2 : AtomKind::kEuclideanL1, size(), 1.0, 0, lower_, upper_};
    return {atom};
  }

 private:
  // A constant when D is static, so that the loops above unroll.
  int size() const {
    if constexpr (D != kDynamic) return D;
    return dim_;
  }

  int dim_;
  std::vector<double> lower_, upper_;
};

using RealVector = Euclidean<kDynamic, Norm::kL2>;
using RealVectorL1 = Euclidean<kDynamic, Norm::kL1>;

}  // namespace nncd
