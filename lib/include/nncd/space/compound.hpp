#pragma once
// A C-space assembled at run time from a list of atoms: the fallback for any
// weighted product a spec can name that has no typed equivalent in
// dispatch.hpp (for example R2:1xSO2:0.5xR3). It pays one branch per atom per
// distance, never a virtual call.

#include <limits>
#include <variant>
#include <vector>

#include "nncd/space/euclidean.hpp"
#include "nncd/space/so2.hpp"
#include "nncd/space/so3.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

class CompoundSpace {
 public:
  static constexpr int kStaticSize = kDynamic;

  /// Offsets of the atoms are recomputed; weights must be positive.
  explicit CompoundSpace(std::vector<Atom> atoms);

  /// The same space as any typed Space, atom for atom.
  template <Space S>
  static CompoundSpace of(const S& space) {
    return CompoundSpace(space.atoms());
  }

  const std::vector<Atom>& atom_list() const { return atoms_; }

  /// The distance between a and b in atom i alone, unweighted (out of
  /// line: its callers count segments once per motion, not per distance).
  double atom_distance(std::size_t i, const double* a, const double* b) const;

  int dimension() const { return dimension_; }
  int state_size() const { return state_size_; }

  double distance(const double* a, const double* b) const {
    double sum = 0.0;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const int off = atoms_[i].offset;
      sum +=
          atoms_[i].weight * std::visit([&](const auto& part) { return part.distance(a + off, b + off); }, parts_[i]);
    }
    return sum;
  }

  double box_lower_bound(const double* q, const double* lo, const double* hi) const {
    double sum = 0.0;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const int o = atoms_[i].offset;
      sum += atoms_[i].weight *
             std::visit([&](const auto& part) { return part.box_lower_bound(q + o, lo + o, hi + o); }, parts_[i]);
    }
    return sum;
  }

  double box_box_lower_bound(const double* lo1, const double* hi1, const double* lo2, const double* hi2) const {
    double sum = 0.0;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const int o = atoms_[i].offset;
      sum += atoms_[i].weight *
             std::visit([&](const auto& part) { return part.box_box_lower_bound(lo1 + o, hi1 + o, lo2 + o, hi2 + o); },
                        parts_[i]);
    }
    return sum;
  }

  void canonicalize(double* x) const;
  double distance_within(const double* a, const double* b, double bound) const {
    double sum = 0.0;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const int off = atoms_[i].offset;
      const double share = share_of(bound, sum, atoms_[i].weight);
      const double part =
          std::visit([&](const auto& p) { return p.distance_within(a + off, b + off, share); }, parts_[i]);
      if (part > share) return std::numeric_limits<double>::infinity();
      sum += atoms_[i].weight * part;
      if (sum > bound) return sum;
    }
    return sum;
  }

  void interpolate(const double* a, const double* b, double t, double* out) const;
  void sample(Rng& rng, double* out) const;
  double extent() const;
  double measure() const;
  std::vector<Atom> atoms() const { return atoms_; }

 private:
  using Part = std::variant<RealVector, RealVectorL1, SO2, SO3>;
  std::vector<Atom> atoms_;
  std::vector<Part> parts_;
  int dimension_ = 0;
  int state_size_ = 0;
};

}  // namespace nncd
