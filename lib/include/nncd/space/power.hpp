#pragma once
// m copies of one C-space, each with the same weight: the C-space of m
// identical robots, rho = sum_i w rho_S(a_i, b_i). (SE(2))^m, (SE(3))^m,
// (R^2)^m, (R^3)^m and the torus T(m) = SO(2)^m are all Powers.

#include <limits>
#include <stdexcept>
#include <vector>

#include "nncd/space/space.hpp"

namespace nncd {

template <Space S>
class Power {
 public:
  static constexpr int kStaticSize = kDynamic;

  Power(S copy, int copies, double weight = 1.0) : copy_(std::move(copy)), copies_(copies), weight_(weight) {
    if (copies < 1) throw std::invalid_argument("Power: need at least one copy");
    if (!(weight > 0.0)) throw std::invalid_argument("Power: weight must be positive");
    stride_ = copy_.state_size();
  }

  const S& copy() const { return copy_; }
  int copies() const { return copies_; }
  double weight() const { return weight_; }

  int dimension() const { return copies_ * copy_.dimension(); }
  int state_size() const { return copies_ * stride_; }

  double distance(const double* a, const double* b) const {
    double sum = 0.0;
    for (int i = 0; i < copies_; ++i) sum += copy_.distance(a + i * stride_, b + i * stride_);
    return weight_ * sum;
  }

  double distance_within(const double* a, const double* b, double bound) const {
    const double limit = share_of(bound, 0.0, weight_);
    double sum = 0.0;
    for (int i = 0; i < copies_; ++i) {
      const double share = share_of(limit, sum, 1.0);
      const double part = copy_.distance_within(a + i * stride_, b + i * stride_, share);
      if (part > share || sum + part > limit) return std::numeric_limits<double>::infinity();
      sum += part;
    }
    return weight_ * sum;
  }

  void interpolate(const double* a, const double* b, double t, double* out) const {
    for (int i = 0; i < copies_; ++i) copy_.interpolate(a + i * stride_, b + i * stride_, t, out + i * stride_);
  }

  void sample(Rng& rng, double* out) const {
    for (int i = 0; i < copies_; ++i) copy_.sample(rng, out + i * stride_);
  }

  double box_lower_bound(const double* q, const double* lo, const double* hi) const {
    double sum = 0.0;
    for (int i = 0; i < copies_; ++i) {
      const int o = i * stride_;
      sum += copy_.box_lower_bound(q + o, lo + o, hi + o);
    }
    return weight_ * sum;
  }

  double box_box_lower_bound(const double* lo1, const double* hi1, const double* lo2, const double* hi2) const {
    double sum = 0.0;
    for (int i = 0; i < copies_; ++i) {
      const int o = i * stride_;
      sum += copy_.box_box_lower_bound(lo1 + o, hi1 + o, lo2 + o, hi2 + o);
    }
    return weight_ * sum;
  }

  void canonicalize(double* x) const {
    for (int i = 0; i < copies_; ++i) copy_.canonicalize(x + i * stride_);
  }

  double extent() const { return weight_ * copies_ * copy_.extent(); }

  double measure() const {
    double volume = 1.0;
    for (int i = 0; i < copies_; ++i) volume *= copy_.measure();
    return volume;
  }

  std::vector<Atom> atoms() const {
    std::vector<Atom> out;
    const std::vector<Atom> one = copy_.atoms();
    for (int i = 0; i < copies_; ++i) append_atoms(out, one, weight_);
    return out;
  }

 private:
  S copy_;
  int copies_;
  double weight_;
  int stride_;
};

}  // namespace nncd
