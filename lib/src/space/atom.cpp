#include "nncd/space/atom.hpp"

#include <cmath>
#include <sstream>

#include "nncd/core/format.hpp"

namespace nncd {

double Atom::extent() const {
  switch (kind) {
    case AtomKind::kSO2:
      return std::numbers::pi;
    case AtomKind::kSO3:
      return std::numbers::pi / 2.0;
    case AtomKind::kEuclideanL2:
    case AtomKind::kEuclideanL1:
      break;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < lower.size(); ++i) {
    const double side = upper[i] - lower[i];
    sum += kind == AtomKind::kEuclideanL2 ? side * side : side;
  }
  return kind == AtomKind::kEuclideanL2 ? std::sqrt(sum) : sum;
}

double Atom::measure() const {
  switch (kind) {
    case AtomKind::kSO2:
      return 2.0 * std::numbers::pi;
    case AtomKind::kSO3:
      return std::numbers::pi * std::numbers::pi;
    case AtomKind::kEuclideanL2:
    case AtomKind::kEuclideanL1:
      break;
  }
  double volume = 1.0;
  for (std::size_t i = 0; i < lower.size(); ++i) volume *= upper[i] - lower[i];
  return volume;
}

std::string Atom::spec() const {
  std::ostringstream out;
  switch (kind) {
    case AtomKind::kEuclideanL2:
      out << 'R' << dim;
      break;
    case AtomKind::kEuclideanL1:
      out << 'R' << dim << "/L1";
      break;
    case AtomKind::kSO2:
      out << "SO2";
      break;
    case AtomKind::kSO3:
      out << "SO3";
      break;
  }
  out << ':' << format_number(weight);
  return out.str();
}

int dimension_of(const std::vector<Atom>& atoms) {
  int d = 0;
  for (const Atom& a : atoms) d += a.dim;
  return d;
}

int state_size_of(const std::vector<Atom>& atoms) {
  int n = 0;
  for (const Atom& a : atoms) n += a.state_size();
  return n;
}

void append_atoms(std::vector<Atom>& out, const std::vector<Atom>& atoms, double scale) {
  const int base = state_size_of(out);
  for (Atom a : atoms) {
    a.offset += base;
    a.weight *= scale;
    out.push_back(std::move(a));
  }
}

}  // namespace nncd
