#include "nncd/volume/radius.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "nncd/volume/ball_volume.hpp"

namespace nncd {
namespace {

double measure_of(const std::vector<Atom>& atoms) {
  double mu = 1.0;
  for (const Atom& a : atoms) mu *= a.measure();
  return mu;
}

// Runs of identical atoms as one power: "SO2:0.5^8", not eight factors.
std::string spec_of(const std::vector<Atom>& atoms) {
  std::string out;
  for (std::size_t i = 0; i < atoms.size();) {
    const std::string one = atoms[i].spec();
    std::size_t run = 1;
    while (i + run < atoms.size() && atoms[i + run].spec() == one) ++run;
    if (!out.empty()) out += 'x';
    out += one;
    if (run > 1) out += '^' + std::to_string(run);
    i += run;
  }
  return out;
}

}  // namespace

double radius_rn(int d, double free_measure, double zeta, double eta, double n) {
  if (d < 1 || !(free_measure > 0.0) || !(zeta > 0.0) || !(eta > 0.0) || !(n >= 1.0))
    throw std::invalid_argument("radius_rn: need d >= 1, measure > 0, zeta > 0, eta > 0, n >= 1");
  const double inv_d = 1.0 / d;
  return 2.0 * eta * std::pow(free_measure / zeta, inv_d) * std::pow(inv_d, inv_d) * std::pow(std::log(n) / n, inv_d);
}

double k_n_real(int d, double n) { return std::numbers::e * (1.0 + 1.0 / d) * std::log(n); }

long long k_n(int d, double n) { return static_cast<long long>(std::ceil(k_n_real(d, n) - 1e-12)); }

ConnectionRadius connection_radius(const std::vector<Atom>& atoms, double n, double eta, double free_measure) {
  ConnectionRadius out;
  const double full_measure = measure_of(atoms);
  out.dimension = dimension_of(atoms);
  out.measure = free_measure < 0.0 ? full_measure : free_measure;
  out.unit_ball_volume = unit_ball_volume(atoms);
  out.r_n = radius_rn(out.dimension, out.measure, out.unit_ball_volume, eta, n);

  // Project off the factors with the smallest weighted extent while r_n
  // exceeds it, all tied factors at once (identical robots stay alike), and
  // never the last ones: the paper's X2 is always the smaller factor.
  const double free_fraction = out.measure / full_measure;
  std::vector<Atom> kept = atoms;
  double r = out.r_n;
  for (;;) {
    double smallest = INFINITY;
    for (const Atom& a : kept) smallest = std::min(smallest, a.weight * a.extent());
    if (!(smallest < r)) break;
    std::vector<Atom> rest;
    for (const Atom& a : kept)
      if (a.weight * a.extent() > smallest * (1.0 + 1e-12)) rest.push_back(a);
    if (rest.empty()) break;
    kept = std::move(rest);
    out.effective_dimension = dimension_of(kept);
    out.effective_measure = free_fraction * measure_of(kept);
    out.effective_unit_ball_volume = unit_ball_volume(kept);
    r = radius_rn(out.effective_dimension, out.effective_measure, out.effective_unit_ball_volume, eta, n);
    out.heuristic_applies = true;
  }
  if (out.heuristic_applies) {
    out.heuristic_r_n = r;
    out.effective_atoms = kept;
    out.effective_space = spec_of(kept);
  }
  return out;
}

}  // namespace nncd
