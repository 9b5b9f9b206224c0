#pragma once
// From a runtime spec to a typed space, once, at the top of a program: the
// callable is instantiated for each typed space below and called with the one
// the spec names, so everything under it runs on inlined distances. Specs
// with no typed equivalent run on CompoundSpace.

#include <utility>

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
#define NNCD_FOR_EACH_DISPATCHED_SPACE(X)                                                                \
  X(::nncd::RealVector)                                                                                  \
  X(::nncd::RealVectorL1) X(::nncd::SO2) X(::nncd::SO3) X(::nncd::Torus) X(::nncd::SE2) X(::nncd::SE3)   \
      X(::nncd::Power<::nncd::SE2>) X(::nncd::Power<::nncd::SE3>) X(::nncd::Power<::nncd::Euclidean<2>>) \
          X(::nncd::Power<::nncd::Euclidean<3>>) X(::nncd::CompoundSpace)

template <class F>
decltype(auto) with_space(const SpaceSpec& spec, F&& f) {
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

}  // namespace nncd
