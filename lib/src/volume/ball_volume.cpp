#include "nncd/volume/ball_volume.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "nncd/volume/closed_forms.hpp"
#include "nncd/volume/quadrature.hpp"

namespace nncd {
namespace {

constexpr int kDegree = 20;     // Chebyshev degree on each piece
constexpr int kMaxPieces = 64;  // past this, pieces are uniform (see below)

// x^p for a small whole p >= 0.
double power_of(double x, int p) {
  double result = 1.0;
  for (int i = 0; i < p; ++i) result *= x;
  return result;
}

// A function g(x) = x^power h(x) on [breaks.front(), breaks.back()], zero
// outside, with h interpolated on each piece at the kDegree + 1 Chebyshev
// points of the first kind. Factoring out the power at which g vanishes at 0
// (a law of d compact dimensions has density ~ x^(d-1)) keeps g *relatively*
// accurate near 0, so balls of tiny radius keep their digits; first-kind
// points never evaluate h at 0 itself.
class Piecewise {
 public:
  template <class F>
  static Piecewise sample(std::vector<double> breaks, int power, F&& f) {
    Piecewise p;
    p.breaks_ = std::move(breaks);
    p.power_ = power;
    for (std::size_t k = 0; k + 1 < p.breaks_.size(); ++k) {
      const double mid = 0.5 * (p.breaks_[k] + p.breaks_[k + 1]);
      const double half = 0.5 * (p.breaks_[k + 1] - p.breaks_[k]);
      for (int j = 0; j <= kDegree; ++j) {
        const double x = mid + half * node(j);
        p.values_.push_back(f(x) / power_of(x, power));
      }
    }
    return p;
  }

  double operator()(double x) const {
    if (x < breaks_.front() || x > breaks_.back()) return 0.0;
    const auto it = std::upper_bound(breaks_.begin(), breaks_.end(), x);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - breaks_.begin()), breaks_.size() - 1) - 1;
    const double mid = 0.5 * (breaks_[k] + breaks_[k + 1]);
    const double half = 0.5 * (breaks_[k + 1] - breaks_[k]);
    const double s = (x - mid) / half;
    const double* f = values_.data() + k * (kDegree + 1);
    double num = 0.0, den = 0.0, h = 0.0;
    bool at_node = false;
    for (int j = 0; j <= kDegree; ++j) {
      const double diff = s - node(j);
      if (diff == 0.0) {
        h = f[j];
        at_node = true;
        break;
      }
      const double w = weight(j) / diff;
      num += w * f[j];
      den += w;
    }
    if (!at_node) h = num / den;
    return power_of(x, power_) * h;
  }

  const std::vector<double>& breaks() const { return breaks_; }
  double hi() const { return breaks_.back(); }
  int power() const { return power_; }

 private:
  static double node(int j) {
    static const std::vector<double> nodes = [] {
      std::vector<double> x(kDegree + 1);
      for (int i = 0; i <= kDegree; ++i) x[i] = std::cos(std::numbers::pi * (2 * i + 1) / (2.0 * kDegree + 2.0));
      return x;
    }();
    return nodes[j];
  }
  // Barycentric weights of first-kind Chebyshev points.
  static double weight(int j) {
    const double w = std::sin(std::numbers::pi * (2 * j + 1) / (2.0 * kDegree + 2.0));
    return (j & 1) ? -w : w;
  }

  std::vector<double> breaks_;
  int power_ = 0;
  std::vector<double> values_;
};

// Sorted, with points closer than a relative 1e-12 merged.
std::vector<double> clean_breaks(std::vector<double> b) {
  std::sort(b.begin(), b.end());
  const double tol = 1e-12 * std::max(1.0, b.back());
  std::vector<double> out{b.front()};
  for (double x : b)
    if (x - out.back() > tol) out.push_back(x);
  out.back() = b.back();
  return out;
}

// Integrates f over [lo, hi], split at every cut inside it, with an n-point
// Gauss-Legendre rule on each part.
template <class F>
double integrate_split(double lo, double hi, std::vector<double> cuts, int n, F&& f) {
  if (!(hi > lo)) return 0.0;
  cuts.push_back(lo);
  cuts.push_back(hi);
  std::sort(cuts.begin(), cuts.end());
  double sum = 0.0;
  double a = lo;
  for (double c : cuts) {
    if (c <= a) continue;
    const double b = std::min(c, hi);
    sum += gauss_legendre_integrate(a, b, n, f);
    a = b;
    if (a >= hi) break;
  }
  return sum;
}

// Density of the law of w * rho for one compact atom.
Piecewise compact_density(const Atom& a) {
  const double w = a.weight;
  if (a.kind == AtomKind::kSO2)
    return Piecewise::sample({0.0, std::numbers::pi * w}, 0, [w](double) { return 2.0 / w; });
  return Piecewise::sample({0.0, 0.5 * std::numbers::pi * w}, 2, [w](double t) {
    const double s = std::sin(t / w);
    return 4.0 * std::numbers::pi * s * s / w;
  });
}

// Density of the sum of two independent laws: h(t) = int g1(u) g2(t - u) du.
Piecewise convolve(const Piecewise& g1, const Piecewise& g2) {
  std::vector<double> sums;
  for (double a : g1.breaks())
    for (double b : g2.breaks()) sums.push_back(a + b);
  std::vector<double> breaks = clean_breaks(std::move(sums));
  // Many atoms with unrelated weights put kinks everywhere; by then the sum
  // of several laws is smooth (each convolution adds a derivative), so
  // uniform pieces lose nothing measurable.
  if (breaks.size() > kMaxPieces + 1) {
    const double hi = breaks.back();
    breaks.resize(kMaxPieces + 1);
    for (int k = 0; k <= kMaxPieces; ++k) breaks[k] = hi * k / kMaxPieces;
  }
  return Piecewise::sample(std::move(breaks), g1.power() + g2.power() + 1, [&](double t) {
    std::vector<double> cuts = g1.breaks();
    for (double b : g2.breaks()) cuts.push_back(t - b);
    return integrate_split(std::max(0.0, t - g2.hi()), std::min(t, g1.hi()), std::move(cuts), kDegree + 2,
                           [&](double u) { return g1(u) * g2(t - u); });
  });
}

// The Euclidean atoms folded into one power law, B = exp(log_c) r^power:
// int_0^{r/w} c_b q rho^{q-1} w^{-q} a (r - w rho)^p ... gives
// a c_b w^{-q} r^{p+q} Gamma(q+1) Gamma(p+1) / Gamma(p+q+1).
struct PowerLaw {
  double log_c = 0.0;
  int power = 0;
};

PowerLaw fold_euclidean(const std::vector<Atom>& atoms) {
  PowerLaw law;
  for (const Atom& a : atoms) {
    if (a.compact()) continue;
    const int d = a.dim;
    const double log_unit = a.kind == AtomKind::kEuclideanL2 ? std::log(closed_form::unit_ball_l2(d))
                                                             : d * std::log(2.0) - std::lgamma(d + 1.0);
    law.log_c += log_unit - d * std::log(a.weight) + std::lgamma(d + 1.0);
    law.power += d;
  }
  law.log_c -= std::lgamma(law.power + 1.0);
  return law;
}

}  // namespace

std::vector<double> ball_volumes(const std::vector<Atom>& atoms, const std::vector<double>& radii) {
  if (atoms.empty()) throw std::invalid_argument("ball_volume: a space needs at least one atom");
  for (double r : radii)
    if (!(r >= 0.0) || !std::isfinite(r)) throw std::invalid_argument("ball_volume: radius must be finite and >= 0");
  const PowerLaw law = fold_euclidean(atoms);
  std::vector<Piecewise> densities;
  for (const Atom& a : atoms)
    if (a.compact()) densities.push_back(compact_density(a));

  std::vector<double> out;
  out.reserve(radii.size());
  if (densities.empty()) {
    for (double r : radii) out.push_back(r == 0.0 ? 0.0 : std::exp(law.log_c + law.power * std::log(r)));
    return out;
  }
  // Convolving the narrowest laws first keeps the kinks few for longest.
  std::sort(densities.begin(), densities.end(), [](const Piecewise& a, const Piecewise& b) { return a.hi() < b.hi(); });
  Piecewise g = densities.front();
  for (std::size_t i = 1; i < densities.size(); ++i) g = convolve(g, densities[i]);

  const int points = std::min(64, std::max(kDegree + 2, (kDegree + law.power) / 2 + 2));
  for (double r : radii) {
    const double top = std::min(r, g.hi());
    if (law.power == 0) {
      out.push_back(integrate_split(0.0, top, g.breaks(), points, [&](double t) { return g(t); }));
    } else {
      out.push_back(integrate_split(0.0, top, g.breaks(), points, [&](double t) {
        return r - t > 0.0 ? g(t) * std::exp(law.log_c + law.power * std::log(r - t)) : 0.0;
      }));
    }
  }
  return out;
}

double ball_volume(const std::vector<Atom>& atoms, double r) { return ball_volumes(atoms, {r}).front(); }

}  // namespace nncd
