#include "nncd/space/compound.hpp"

#include <stdexcept>

namespace nncd {

double CompoundSpace::atom_distance(std::size_t i, const double* a, const double* b) const {
  const int off = atoms_[i].offset;
  return std::visit([&](const auto& part) { return part.distance(a + off, b + off); }, parts_[i]);
}

CompoundSpace::CompoundSpace(std::vector<Atom> atoms) : atoms_(std::move(atoms)) {
  if (atoms_.empty()) throw std::invalid_argument("CompoundSpace: no atoms");
  int offset = 0;
  for (Atom& a : atoms_) {
    if (!(a.weight > 0.0)) throw std::invalid_argument("CompoundSpace: weights must be positive");
    a.offset = offset;
    offset += a.state_size();
    dimension_ += a.dim;
    switch (a.kind) {
      case AtomKind::kEuclideanL2:
      case AtomKind::kEuclideanL1: {
        if (a.lower.empty()) {
          a.lower.assign(a.dim, 0.0);
          a.upper.assign(a.dim, 1.0);
        }
        auto box = [&](auto space) -> Part {
          space.set_bounds(a.lower, a.upper);
          return space;
        };
        parts_.push_back(a.kind == AtomKind::kEuclideanL2 ? box(RealVector(a.dim)) : box(RealVectorL1(a.dim)));
        break;
      }
      case AtomKind::kSO2:
        parts_.emplace_back(SO2());
        break;
      case AtomKind::kSO3:
        parts_.emplace_back(SO3());
        break;
    }
  }
  state_size_ = offset;
}

void CompoundSpace::interpolate(const double* a, const double* b, double t, double* out) const {
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const int off = atoms_[i].offset;
    std::visit([&](const auto& part) { part.interpolate(a + off, b + off, t, out + off); }, parts_[i]);
  }
}

void CompoundSpace::sample(Rng& rng, double* out) const {
  for (std::size_t i = 0; i < parts_.size(); ++i)
    std::visit([&](const auto& part) { part.sample(rng, out + atoms_[i].offset); }, parts_[i]);
}

void CompoundSpace::canonicalize(double* x) const {
  for (std::size_t i = 0; i < parts_.size(); ++i)
    std::visit([&](const auto& part) { part.canonicalize(x + atoms_[i].offset); }, parts_[i]);
}

double CompoundSpace::extent() const {
  double sum = 0.0;
  for (const Atom& a : atoms_) sum += a.weight * a.extent();
  return sum;
}

double CompoundSpace::measure() const {
  double volume = 1.0;
  for (const Atom& a : atoms_) volume *= a.measure();
  return volume;
}

}  // namespace nncd
