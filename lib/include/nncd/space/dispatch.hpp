#pragma once
// From a runtime spec to a typed space, once, at the top of a program: the
// callable is instantiated for each typed space below and called with the one
// the spec names, so everything under it runs on inlined distances. Specs
// with no typed equivalent run on CompoundSpace.

#include <tuple>
#include <utility>

#include "nncd/core/error.hpp"
#include "nncd/space/compound.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/space/power.hpp"
#include "nncd/space/se2.hpp"
#include "nncd/space/se3.hpp"
#include "nncd/space/so2.hpp"
#include "nncd/space/so3.hpp"
#include "nncd/space/spec.hpp"
#include "nncd/space/torus.hpp"

namespace nncd {

/// Every type with_space() can call its callable with. Code compiled once
/// for all of them writes NNCD_FOR_EACH_DISPATCHED_SPACE(X) with a macro X
/// that explicitly instantiates for one type.
// One type a line, by hand: clang-format 14 re-wraps macro lists on every pass.
// clang-format off
#define NNCD_FOR_EACH_DISPATCHED_SPACE(X)  \
  X(::nncd::RealVector)                    \
  X(::nncd::RealVectorL1)                  \
  X(::nncd::SO2)                           \
  X(::nncd::SO3)                           \
  X(::nncd::Torus)                         \
  X(::nncd::SE2)                           \
  X(::nncd::SE3)                           \
  X(::nncd::Power<::nncd::SE2>)            \
  X(::nncd::Power<::nncd::SE3>)            \
  X(::nncd::Power<::nncd::Euclidean<2>>)   \
  X(::nncd::Power<::nncd::Euclidean<3>>)   \
  X(::nncd::CompoundSpace)
// clang-format on

template <class... T>
struct TypeList {};

namespace dispatch_detail {
template <class List>
struct DropFirst;
template <class First, class... Rest>
struct DropFirst<TypeList<First, Rest...>> {
  using type = TypeList<Rest...>;
};
#define NNCD_DISPATCHED_SPACE_LIST_ITEM(S) , S
}  // namespace dispatch_detail

/// The same types as a type list, for tables with one entry per space
/// (PerSpace below).
using DispatchedSpaces = typename dispatch_detail::DropFirst<
    TypeList<void NNCD_FOR_EACH_DISPATCHED_SPACE(NNCD_DISPATCHED_SPACE_LIST_ITEM)>>::type;
#undef NNCD_DISPATCHED_SPACE_LIST_ITEM

/// One value of Fn<S> for every dispatched space S: a table of function
/// pointers, say, each instantiated where the table is built.
template <template <class> class Fn, class List = DispatchedSpaces>
class PerSpace;
template <template <class> class Fn, class... S>
class PerSpace<Fn, TypeList<S...>> {
 public:
  PerSpace() = default;
  /// `make.template operator()<S>()` gives the value for S.
  template <class Make>
  static PerSpace build(Make&& make) {
    PerSpace out;
    out.values_ = std::tuple<Fn<S>...>(make.template operator()<S>()...);
    return out;
  }
  template <class T>
  const Fn<T>& get() const {
    return std::get<Fn<T>>(values_);
  }

 private:
  std::tuple<Fn<S>...> values_;
};

/// kAll of with_space() below: every spec, each to its most specific type.
template <class F>
decltype(auto) with_any_space(const SpaceSpec& spec, F&& f) {
  if (spec.components.size() == 1) {
    const SpecComponent& c = spec.components.front();
    const double w = c.weights[0];
    const int m = c.copies;
    switch (c.base) {
      case SpecBase::kR:
        if (m == 1 && w == 1.0) {
          if (c.l1) return f(RealVectorL1(c.n));
          return f(RealVector(c.n));
        }
        if (!c.l1 && c.n == 2) return f(Power<Euclidean<2>>(Euclidean<2>(), m, w));
        if (!c.l1 && c.n == 3) return f(Power<Euclidean<3>>(Euclidean<3>(), m, w));
        break;
      case SpecBase::kSO2:
        if (m == 1 && w == 1.0) return f(SO2());
        return f(make_torus(m, w));
      case SpecBase::kSO3:
        if (m == 1 && w == 1.0) return f(SO3());
        break;
      case SpecBase::kTorus:
        return f(make_torus(c.n * m, w));
      case SpecBase::kSE2:
        if (m == 1) return f(make_se2(c.weights[0], c.weights[1]));
        return f(Power<SE2>(make_se2(c.weights[0], c.weights[1]), m));
      case SpecBase::kSE3:
        if (m == 1) return f(make_se3(c.weights[0], c.weights[1]));
        return f(Power<SE3>(make_se3(c.weights[0], c.weights[1]), m));
    }
  }
  return f(CompoundSpace(spec.atoms()));
}

/// Which types a dispatch may call its callable with. kAll: every type of
/// DispatchedSpaces. kRobots: the three a motion-planning problem plans in,
/// so that a caller compiling whole planners compiles them three times, not
/// twelve: R^d (unweighted) as RealVector, and SE(2)^k / SE(3)^k, any k
/// including 1, as Power<SE2> / Power<SE3> (a power of one copy is the same
/// space as the copy); any other spec is an InputError.
enum class SpaceFamily { kAll, kRobots };

template <SpaceFamily Family = SpaceFamily::kAll, class F>
decltype(auto) with_space(const SpaceSpec& spec, F&& f) {
  if constexpr (Family == SpaceFamily::kRobots) {
    if (spec.components.size() == 1) {
      const SpecComponent& c = spec.components.front();
      if (c.base == SpecBase::kR && c.copies == 1 && c.weights[0] == 1.0 && !c.l1) return f(RealVector(c.n));
      if (c.base == SpecBase::kSE2) return f(Power<SE2>(make_se2(c.weights[0], c.weights[1]), c.copies));
      if (c.base == SpecBase::kSE3) return f(Power<SE3>(make_se3(c.weights[0], c.weights[1]), c.copies));
    }
    throw InputError("space " + spec.to_string() + ": a problem plans in R<d>, SE2^k or SE3^k");
  } else {
    return with_any_space(spec, std::forward<F>(f));
  }
}

}  // namespace nncd
