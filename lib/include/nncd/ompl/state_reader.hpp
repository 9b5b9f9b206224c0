#pragma once
// OMPL states read into nncd's state layout (ompl/space.hpp's value order),
// and the check that an OMPL state space has a problem's layout: what the
// validity checker and motion validator of ompl/collision_checker.hpp and
// make_ompl_problem_definition build on.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>

#include "nncd/core/error.hpp"
#include "nncd/ompl/space.hpp"
#include "nncd/scenario/problem.hpp"
#include "nncd/space/spec.hpp"

namespace nncd {

namespace detail {

// Reads an OMPL state's values in OMPL's value order into a double array,
// by the parts found once at construction (a path of component indices to
// each RealVector, SO2 or SO3 part): no virtual call, no allocation.
class OmplStateReader {
 public:
  explicit OmplStateReader(const ompl::base::StateSpace& space) { collect(space); }

  /// The first part that holds values nncd cannot read (its OMPL name);
  /// empty when every part is readable.
  const std::string& unsupported() const { return unsupported_; }
  /// One letter per value: 'R' a real coordinate, 'A' an SO(2) angle, 'Q' a
  /// quaternion component.
  const std::string& value_kinds() const { return kinds_; }
  int size() const { return static_cast<int>(kinds_.size()); }

  /// The parts, e.g. "R3 x SO3 x R3 x SO3".
  std::string describe() const {
    std::string out;
    for (const Part& p : parts_) {
      if (!out.empty()) out += " x ";
      out += p.kind == Kind::kReal ? std::string("R") + std::to_string(p.values) : p.kind == Kind::kSO2 ? "SO2" : "SO3";
    }
    if (!unsupported_.empty()) {
      if (!out.empty()) out += " x ";
      out += "'";
      out += unsupported_;
      out += "' (not readable)";
    }
    return out.empty() ? "no values" : out;
  }

  void read(const ompl::base::State* state, double* out) const {
    namespace ob = ompl::base;
    for (const Part& p : parts_) {
      const ob::State* s = state;
      for (std::uint32_t i = p.path_begin; i < p.path_end; ++i) s = s->as<ob::CompoundState>()->components[path_[i]];
      switch (p.kind) {
        case Kind::kReal: {
          const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
          for (unsigned k = 0; k < p.values; ++k) *out++ = v[k];
          break;
        }
        case Kind::kSO2:
          *out++ = s->as<ob::SO2StateSpace::StateType>()->value;
          break;
        case Kind::kSO3: {
          const auto* q = s->as<ob::SO3StateSpace::StateType>();
          out[0] = q->x;
          out[1] = q->y;
          out[2] = q->z;
          out[3] = q->w;
          out += 4;
          break;
        }
      }
    }
  }

 private:
  enum class Kind { kReal, kSO2, kSO3 };
  struct Part {
    Kind kind;
    unsigned values;
    std::uint32_t path_begin, path_end;  // into path_
  };

  void collect(const ompl::base::StateSpace& space) {
    namespace ob = ompl::base;
    if (const auto* r = dynamic_cast<const ob::RealVectorStateSpace*>(&space)) {
      add(Kind::kReal, r->getDimension(), 'R');
    } else if (dynamic_cast<const ob::SO2StateSpace*>(&space) != nullptr) {
      add(Kind::kSO2, 1, 'A');
    } else if (dynamic_cast<const ob::SO3StateSpace*>(&space) != nullptr) {
      add(Kind::kSO3, 4, 'Q');
    } else if (const auto* c = dynamic_cast<const ob::CompoundStateSpace*>(&space)) {
      for (unsigned i = 0; i < c->getSubspaceCount() && unsupported_.empty(); ++i) {
        stack_.push_back(i);
        collect(*c->getSubspace(i));
        stack_.pop_back();
      }
    } else if (unsupported_.empty()) {
      unsupported_ = space.getName();
    }
  }

  void add(Kind kind, unsigned values, char letter) {
    const auto begin = static_cast<std::uint32_t>(path_.size());
    path_.insert(path_.end(), stack_.begin(), stack_.end());
    parts_.push_back(Part{kind, values, begin, static_cast<std::uint32_t>(path_.size())});
    kinds_.append(values, letter);
  }

  std::vector<Part> parts_;
  std::vector<unsigned> path_;
  std::vector<unsigned> stack_;  // during collect()
  std::string kinds_;
  std::string unsupported_;
};

// The value kinds of the problem's state layout, and its description.
inline std::pair<std::string, std::string> problem_layout(const Problem& problem) {
  if (problem.hypercube) {
    const int d = problem.hypercube->dimension;
    return {std::string(static_cast<std::size_t>(d), 'R'),
            std::string("R") + std::to_string(d) + " (the point's coordinates)"};
  }
  if (!problem.scene) throw InputError("problem '" + problem.name + "' has no geometry");
  const Scene& scene = *problem.scene;
  const bool planar = scene.pose == PoseKind::kPlanar;
  const int k = scene.robot_count();
  std::string kinds, parts;
  for (int i = 0; i < k; ++i) {
    kinds += planar ? "RRA" : "RRRQQQQ";
    parts += std::string(i > 0 ? " x " : "") + (planar ? "R2 x SO2" : "R3 x SO3");
  }
  const std::string robots = std::to_string(k) + (planar ? " SE(2) robot" : " SE(3) robot") + (k == 1 ? "" : "s");
  return {kinds, robots + ", " + (planar ? "x,y,theta" : "x,y,z,qx,qy,qz,qw") + (k == 1 ? "" : " each") + ": " + parts};
}

// InputError unless `reader` (of `space`) reads exactly the problem's layout.
inline void check_layout(const OmplStateReader& reader, const ompl::base::StateSpace& space, const Problem& problem) {
  const auto [kinds, expected] = problem_layout(problem);
  if (reader.unsupported().empty() && reader.value_kinds() == kinds) return;
  const std::optional<SpaceSpec> spec = nncd_spec_of(space);
  const std::string found = reader.describe();
  const std::string name = spec ? spec->to_string() : "";
  throw InputError("nncd: the OMPL state space does not match problem '" + problem.name + "': expected " +
                   problem.space() + " (" + expected + "), got " +
                   (name.empty() || name == found ? found : name + " (" + found + ")"));
}

}  // namespace detail

}  // namespace nncd
