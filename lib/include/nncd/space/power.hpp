#pragma once
// m copies of one C-space, each with the same weight: the C-space of m
// robots of one kind, rho = sum_i w rho_S(a_i, b_i). (SE(2))^m, (SE(3))^m,
// (R^2)^m, (R^3)^m and the torus T(m) = SO(2)^m are all Powers. The copies
// share a type and a metric (the same atoms and weights: checked); each may
// have its own bounds (robot i in its own section of the world, the paper's
// multi-robot set-up), which its sampling, extent, measure and atoms follow.
// Distances, interpolation and box bounds, which bounds do not change, go
// through one copy, so the hot loops read one object.

#include <limits>
#include <stdexcept>
#include <vector>

#include "nncd/space/space.hpp"

namespace nncd {

template <Space S>
class Power {
 public:
  static constexpr int kStaticSize = kDynamic;
  using Copy = S;

  /// `copies` identical copies of `copy`.
  Power(S copy, int copies, double weight = 1.0)
      : Power(copies < 1 ? std::vector<S>{} : std::vector<S>(static_cast<std::size_t>(copies), copy), weight) {}

  /// One copy per element, in order (each with its own bounds).
  explicit Power(std::vector<S> copies, double weight = 1.0)
      : parts_(std::move(copies)), metric_(first(parts_)), weight_(weight) {
    if (!(weight > 0.0)) throw std::invalid_argument("Power: weight must be positive");
    copies_ = static_cast<int>(parts_.size());
    stride_ = parts_[0].state_size();
    const std::vector<Atom> reference = parts_[0].atoms();
    for (const S& part : parts_) {
      if (part.state_size() != stride_) throw std::invalid_argument("Power: copies of different state sizes");
      const std::vector<Atom> atoms = part.atoms();
      bool same = atoms.size() == reference.size();
      for (std::size_t i = 0; same && i < atoms.size(); ++i)
        same = atoms[i].kind == reference[i].kind && atoms[i].dim == reference[i].dim &&
               atoms[i].weight == reference[i].weight;
      if (!same) throw std::invalid_argument("Power: copies with different metrics (atoms or weights)");
    }
  }

  /// Copy i (0 by default; every copy has the same metric).
  const S& copy(int i = 0) const { return parts_.at(static_cast<std::size_t>(i)); }
  int copies() const { return copies_; }
  double weight() const { return weight_; }

  int dimension() const { return copies_ * parts_[0].dimension(); }
  int state_size() const { return copies_ * stride_; }

  double distance(const double* a, const double* b) const {
    double sum = 0.0;
    for (int i = 0; i < copies_; ++i) sum += metric_.distance(a + i * stride_, b + i * stride_);
    return weight_ * sum;
  }

  double distance_within(const double* a, const double* b, double bound) const {
    const double limit = share_of(bound, 0.0, weight_);
    double sum = 0.0;
    for (int i = 0; i < copies_; ++i) {
      const double share = share_of(limit, sum, 1.0);
      const double part = metric_.distance_within(a + i * stride_, b + i * stride_, share);
      if (part > share || sum + part > limit) return std::numeric_limits<double>::infinity();
      sum += part;
    }
    return weight_ * sum;
  }

  void interpolate(const double* a, const double* b, double t, double* out) const {
    for (int i = 0; i < copies_; ++i) metric_.interpolate(a + i * stride_, b + i * stride_, t, out + i * stride_);
  }

  void sample(Rng& rng, double* out) const {
    for (int i = 0; i < copies_; ++i) parts_[i].sample(rng, out + i * stride_);
  }

  double box_lower_bound(const double* q, const double* lo, const double* hi) const {
    double sum = 0.0;
    for (int i = 0; i < copies_; ++i) {
      const int o = i * stride_;
      sum += metric_.box_lower_bound(q + o, lo + o, hi + o);
    }
    return weight_ * sum;
  }

  double box_box_lower_bound(const double* lo1, const double* hi1, const double* lo2, const double* hi2) const {
    double sum = 0.0;
    for (int i = 0; i < copies_; ++i) {
      const int o = i * stride_;
      sum += metric_.box_box_lower_bound(lo1 + o, hi1 + o, lo2 + o, hi2 + o);
    }
    return weight_ * sum;
  }

  void canonicalize(double* x) const {
    for (int i = 0; i < copies_; ++i) metric_.canonicalize(x + i * stride_);
  }

  double extent() const {
    double sum = 0.0;
    for (const S& part : parts_) sum += part.extent();
    return weight_ * sum;
  }

  double measure() const {
    double volume = 1.0;
    for (const S& part : parts_) volume *= part.measure();
    return volume;
  }

  std::vector<Atom> atoms() const {
    std::vector<Atom> out;
    for (const S& part : parts_) append_atoms(out, part.atoms(), weight_);
    return out;
  }

 private:
  static const S& first(const std::vector<S>& parts) {
    if (parts.empty()) throw std::invalid_argument("Power: need at least one copy");
    return parts[0];
  }

  std::vector<S> parts_;  // each copy, with its bounds
  S metric_;              // copy 0: what every distance goes through
  int copies_;
  double weight_;
  int stride_;
};

}  // namespace nncd
