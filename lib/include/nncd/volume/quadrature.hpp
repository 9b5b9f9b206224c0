#pragma once
// Gauss-Legendre quadrature: the rule the volume module integrates with.

#include <vector>

namespace nncd {

struct GaussLegendreRule {
  std::vector<double> nodes;  // on [-1, 1]
  std::vector<double> weights;
};

/// The n-point rule (exact for polynomials of degree 2n - 1), 1 <= n <= 256;
/// computed once per n and cached.
const GaussLegendreRule& gauss_legendre(int n);

template <class F>
double gauss_legendre_integrate(double a, double b, int n, F&& f) {
  const GaussLegendreRule& rule = gauss_legendre(n);
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double sum = 0.0;
  for (std::size_t i = 0; i < rule.nodes.size(); ++i) sum += rule.weights[i] * f(mid + half * rule.nodes[i]);
  return half * sum;
}

}  // namespace nncd
