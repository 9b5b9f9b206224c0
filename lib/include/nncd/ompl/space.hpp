#pragma once
// nncd's C-spaces and OMPL's state spaces, both ways, with one state layout:
// OMPL's value order (getValueAddressAtIndex), which is nncd's: x, y, z,
// qx, qy, qz, qw per rigid body, an SO(2) angle as one value.
//
//   nncd_spec_of(space)   the nncd spec whose distance is the OMPL space's
//                         (nullopt when nncd has none): RealVectorStateSpace
//                         (L2), SO2StateSpace, SO3StateSpace, SE2StateSpace,
//                         SE3StateSpace with their subspace weights, and
//                         CompoundStateSpace nests of them (weights multiply
//                         down the nest). Only these exact classes: a
//                         subclass may redefine the distance (Dubins and
//                         Reeds-Shepp derive from SE2StateSpace), so it is
//                         not trusted to be the parent's metric.
//   nncd_atoms_of(space)  its atoms, with the OMPL space's bounds.
//   make_ompl_space(spec) the OMPL space of an nncd spec, from OMPL's own
//                         classes and default weights (R^d in [0, 1]^d).
//   copy_to_ompl / copy_from_ompl   values between the two layouts.
//
// One known difference at the metric's edge: OMPL's SO(3) distance is 0
// when |q1.q2| > 1 - 1e-9 (rotations closer than ~4.5e-5 rad), nncd's is
// acos|q1.q2| everywhere. Elsewhere the two agree to rounding (tested).

#include <optional>
#include <stdexcept>
#include <typeinfo>
#include <vector>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>

#include "nncd/space/spec.hpp"

namespace nncd {

namespace detail {

// Appends the components of `space`, weights scaled by `scale`; false when
// some part has no nncd equivalent.
inline bool append_ompl_components(const ompl::base::StateSpace& space, double scale, std::vector<SpecComponent>& out) {
  namespace ob = ompl::base;
  const std::type_info& type = typeid(space);
  const auto atom = [&](SpecBase base, int n, std::vector<double> weights) {
    for (double w : weights)
      if (!(w > 0.0)) return false;  // nncd weights are positive
    out.push_back(SpecComponent{base, n, false, std::move(weights), 1});
    return true;
  };
  if (type == typeid(ob::RealVectorStateSpace))
    return atom(SpecBase::kR, static_cast<int>(space.getDimension()), {scale});
  if (type == typeid(ob::SO2StateSpace)) return atom(SpecBase::kSO2, 1, {scale});
  if (type == typeid(ob::SO3StateSpace)) return atom(SpecBase::kSO3, 1, {scale});
  if (type == typeid(ob::SE2StateSpace) || type == typeid(ob::SE3StateSpace)) {
    const auto& rigid = static_cast<const ob::CompoundStateSpace&>(space);
    return atom(type == typeid(ob::SE2StateSpace) ? SpecBase::kSE2 : SpecBase::kSE3, 1,
                {scale * rigid.getSubspaceWeight(0), scale * rigid.getSubspaceWeight(1)});
  }
  if (type == typeid(ob::CompoundStateSpace)) {
    const auto& compound = static_cast<const ob::CompoundStateSpace&>(space);
    for (unsigned i = 0; i < compound.getSubspaceCount(); ++i)
      if (!append_ompl_components(*compound.getSubspace(i), scale * compound.getSubspaceWeight(i), out)) return false;
    return compound.getSubspaceCount() > 0;
  }
  return false;
}

}  // namespace detail

/// The nncd spec with the OMPL space's distance and value order, if any.
/// Runs of equal components become copies (SE3 x SE3 -> SE3^2), so that
/// dispatch picks the typed power space.
inline std::optional<SpaceSpec> nncd_spec_of(const ompl::base::StateSpace& space) {
  std::vector<SpecComponent> flat;
  if (!detail::append_ompl_components(space, 1.0, flat)) return std::nullopt;
  SpaceSpec spec;
  for (SpecComponent& c : flat) {
    SpecComponent* last = spec.components.empty() ? nullptr : &spec.components.back();
    if (last != nullptr && last->base == c.base && last->n == c.n && last->weights == c.weights)
      ++last->copies;
    else
      spec.components.push_back(std::move(c));
  }
  return spec;
}

/// The atoms of nncd_spec_of(space), each Euclidean one bounded by its
/// RealVectorStateSpace's bounds (a spec carries no bounds, and Eq. 1 needs
/// the space's measure), if the space has an nncd equivalent.
inline std::optional<std::vector<Atom>> nncd_atoms_of(const ompl::base::StateSpace& space) {
  namespace ob = ompl::base;
  const std::optional<SpaceSpec> spec = nncd_spec_of(space);
  if (!spec) return std::nullopt;
  std::vector<const ob::RealVectorBounds*> boxes;  // depth first: the atoms' order
  const auto collect = [&](const auto& self, const ob::StateSpace& s) -> void {
    if (const auto* r = dynamic_cast<const ob::RealVectorStateSpace*>(&s)) {
      boxes.push_back(&r->getBounds());
    } else if (const auto* c = dynamic_cast<const ob::CompoundStateSpace*>(&s)) {
      for (unsigned i = 0; i < c->getSubspaceCount(); ++i) self(self, *c->getSubspace(i));
    }
  };
  collect(collect, space);
  std::vector<Atom> atoms = spec->atoms();
  std::size_t next = 0;
  for (Atom& a : atoms) {
    if (a.compact()) continue;
    if (next == boxes.size() || boxes[next]->low.size() != static_cast<std::size_t>(a.dim)) return std::nullopt;
    a.lower = boxes[next]->low;
    a.upper = boxes[next]->high;
    ++next;
  }
  if (next != boxes.size()) return std::nullopt;
  return atoms;
}

inline ompl::base::StateSpacePtr make_ompl_component(const SpecComponent& c) {
  namespace ob = ompl::base;
  auto unit_bounds = [](int d) {
    ob::RealVectorBounds bounds(d);
    bounds.setLow(0.0);
    bounds.setHigh(1.0);
    return bounds;
  };
  const auto rigid = [&](auto s, int d) -> ob::StateSpacePtr {  // translation, then rotation
    s->setBounds(unit_bounds(d));
    s->setSubspaceWeight(0, c.weights[0]);
    s->setSubspaceWeight(1, c.weights[1]);
    return s;
  };
  switch (c.base) {
    case SpecBase::kR: {
      if (c.l1) throw std::invalid_argument("OMPL has no L1 real-vector space");
      auto s = std::make_shared<ob::RealVectorStateSpace>(c.n);
      s->setBounds(unit_bounds(c.n));
      return s;
    }
    case SpecBase::kSO2:
      return std::make_shared<ob::SO2StateSpace>();
    case SpecBase::kSO3:
      return std::make_shared<ob::SO3StateSpace>();
    case SpecBase::kTorus: {
      auto s = std::make_shared<ob::CompoundStateSpace>();
      for (int i = 0; i < c.n; ++i) s->addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
      s->lock();
      return s;
    }
    case SpecBase::kSE2:
      return rigid(std::make_shared<ob::SE2StateSpace>(), 2);
    case SpecBase::kSE3:
      return rigid(std::make_shared<ob::SE3StateSpace>(), 3);
  }
  throw std::logic_error("unreachable");
}

/// The OMPL space of a spec; a single unweighted component is used as is.
inline ompl::base::StateSpacePtr make_ompl_space(const SpaceSpec& spec) {
  const bool rigid = spec.components.size() == 1 &&
                     (spec.components[0].base == SpecBase::kSE2 || spec.components[0].base == SpecBase::kSE3);
  if (spec.components.size() == 1 && spec.components[0].copies == 1 && (rigid || spec.components[0].weights[0] == 1.0))
    return make_ompl_component(spec.components[0]);
  auto compound = std::make_shared<ompl::base::CompoundStateSpace>();
  for (const SpecComponent& c : spec.components) {
    const bool has_weights_inside = c.base == SpecBase::kSE2 || c.base == SpecBase::kSE3;
    for (int i = 0; i < c.copies; ++i)
      compound->addSubspace(make_ompl_component(c), has_weights_inside ? 1.0 : c.weights[0]);
  }
  compound->lock();
  return compound;
}

/// Copies an nncd state (OMPL's value order) into an OMPL state.
inline void copy_to_ompl(const ompl::base::StateSpace& space, const double* x, ompl::base::State* out) {
  for (unsigned i = 0;; ++i) {
    double* value = space.getValueAddressAtIndex(out, i);
    if (value == nullptr) break;
    *value = x[i];
  }
}

/// Copies the first `state_size` values of an OMPL state into nncd's layout.
inline void copy_from_ompl(const ompl::base::StateSpace& space, const ompl::base::State* state, int state_size,
                           double* out) {
  for (int i = 0; i < state_size; ++i)
    out[i] = *space.getValueAddressAtIndex(const_cast<ompl::base::State*>(state), static_cast<unsigned>(i));
}

}  // namespace nncd
