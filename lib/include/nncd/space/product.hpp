#pragma once
// A weighted product of C-spaces, rho = sum_i w_i rho_i (the paper's Eq. 4
// with p = 1, OMPL's CompoundStateSpace). The components are laid out one
// after another in the state; the distance is a fold that inlines.

#include <array>
#include <cassert>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "nncd/space/space.hpp"

namespace nncd {

template <Space... Parts>
class Product {
 public:
  static constexpr std::size_t kParts = sizeof...(Parts);
  static constexpr int kStaticSize = ((Parts::kStaticSize != kDynamic) && ...) ? (Parts::kStaticSize + ...) : kDynamic;

  explicit Product(std::array<double, kParts> weights, Parts... parts)
      : parts_(std::move(parts)...), weights_(weights) {
    for (double w : weights_)
      if (!(w > 0.0)) throw std::invalid_argument("Product: weights must be positive");
    int offset = 0;
    for_each([&](std::size_t i, const auto& part) {
      offsets_[i] = offset;
      offset += part.state_size();
    });
    state_size_ = offset;
    assert(kStaticSize == kDynamic || offsets_ == kOffsets);
  }

  template <std::size_t I>
  const auto& part() const {
    return std::get<I>(parts_);
  }
  template <std::size_t I>
  auto& part() {
    return std::get<I>(parts_);
  }
  const std::array<double, kParts>& weights() const { return weights_; }

  int dimension() const {
    int d = 0;
    for_each([&](std::size_t, const auto& part) { d += part.dimension(); });
    return d;
  }
  int state_size() const { return state_size_; }

  double distance(const double* a, const double* b) const {
    return distance_impl(a, b, std::index_sequence_for<Parts...>{});
  }

  /// distance(a, b) when <= bound (the same value: the same sum in the same
  /// order), else a partial sum already > bound.
  double distance_within(const double* a, const double* b, double bound) const {
    return within_impl<0>(a, b, bound, 0.0);
  }

  void interpolate(const double* a, const double* b, double t, double* out) const {
    for_each(
        [&](std::size_t i, const auto& part) { part.interpolate(a + offset(i), b + offset(i), t, out + offset(i)); });
  }

  void sample(Rng& rng, double* out) const {
    for_each([&](std::size_t i, const auto& part) { part.sample(rng, out + offset(i)); });
  }

  double box_lower_bound(const double* q, const double* lo, const double* hi) const {
    double sum = 0.0;
    for_each([&](std::size_t i, const auto& part) {
      sum += weights_[i] * part.box_lower_bound(q + offset(i), lo + offset(i), hi + offset(i));
    });
    return sum;
  }

  double box_box_lower_bound(const double* lo1, const double* hi1, const double* lo2, const double* hi2) const {
    double sum = 0.0;
    for_each([&](std::size_t i, const auto& part) {
      const int o = offset(i);
      sum += weights_[i] * part.box_box_lower_bound(lo1 + o, hi1 + o, lo2 + o, hi2 + o);
    });
    return sum;
  }

  void canonicalize(double* x) const {
    for_each([&](std::size_t i, const auto& part) { part.canonicalize(x + offset(i)); });
  }

  double extent() const {
    double sum = 0.0;
    for_each([&](std::size_t i, const auto& part) { sum += weights_[i] * part.extent(); });
    return sum;
  }

  double measure() const {
    double volume = 1.0;
    for_each([&](std::size_t, const auto& part) { volume *= part.measure(); });
    return volume;
  }

  std::vector<Atom> atoms() const {
    std::vector<Atom> out;
    for_each([&](std::size_t i, const auto& part) { append_atoms(out, part.atoms(), weights_[i]); });
    return out;
  }

 private:
  template <std::size_t... I>
  double distance_impl(const double* a, const double* b, std::index_sequence<I...>) const {
    return ((weights_[I] * std::get<I>(parts_).distance(a + offset(I), b + offset(I))) + ...);
  }

  template <std::size_t I>
  double within_impl(const double* a, const double* b, double bound, double partial) const {
    const double share = share_of(bound, partial, weights_[I]);
    const double part = std::get<I>(parts_).distance_within(a + offset(I), b + offset(I), share);
    if (part > share) return std::numeric_limits<double>::infinity();
    const double term = weights_[I] * part;
    const double sum = I == 0 ? term : partial + term;  // the order of distance()'s fold
    if constexpr (I + 1 < kParts) {
      if (sum > bound) return sum;
      return within_impl<I + 1>(a, b, bound, sum);
    } else {
      return sum;
    }
  }

  // Where every part's size is static, the offsets are constants: after
  // inlining, a product's per-part loops (distances, box bounds) then read
  // no offset from memory.
  static constexpr std::array<int, kParts> kOffsets = [] {
    std::array<int, kParts> out{};
    if (kStaticSize == kDynamic) return out;  // not read: the offsets come from the parts
    int offset = 0;
    std::size_t i = 0;
    ((out[i++] = offset, offset += Parts::kStaticSize), ...);
    return out;
  }();
  int offset(std::size_t i) const {
    if constexpr (kStaticSize != kDynamic) return kOffsets[i];
    return offsets_[i];
  }

  template <class F>
  void for_each(F&& f) const {
    [&]<std::size_t... I>(std::index_sequence<I...>) { (f(I, std::get<I>(parts_)), ...); }
    (std::index_sequence_for<Parts...>{});
  }

  std::tuple<Parts...> parts_;
  std::array<double, kParts> weights_;
  std::array<int, kParts> offsets_{};
  int state_size_ = 0;
};

}  // namespace nncd
