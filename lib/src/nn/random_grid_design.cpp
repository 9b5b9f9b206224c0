// The design of RandomGrid: cell side, number of grids, shifts
// (nn/random_grid_design.hpp).
#include "nncd/nn/random_grid_design.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "nncd/core/rng.hpp"

namespace nncd {
namespace {

constexpr int kModelBits = 13;
constexpr int kModelSamples = 1 << kModelBits;  // offsets of the recall model
constexpr int kTuningSamples = 1024;            // of them, to compare factors
constexpr double kGridCost = 30.0;
constexpr double kFactors[] = {1.0, 1.1, 1.2, 1.3, 1.45, 1.6, 1.8, 2.0, 2.3};

std::uint32_t bit_reverse(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// Two independent standard normals (Marsaglia's polar method: one log
// and one root for two, against a log, a root and a cosine for one).
std::pair<double, double> normal_pair(Rng& rng) {
  for (;;) {
    const double u = 2.0 * rng.uniform01() - 1.0, v = 2.0 * rng.uniform01() - 1.0;
    const double q = u * u + v * v;
    if (q > 0.0 && q < 1.0) {
      const double f = std::sqrt(-2.0 * std::log(q) / q);
      return {u * f, v * f};
    }
  }
}

double gamma_integer(Rng& rng, int shape) {
  double sum = 0.0;
  for (int i = 0; i < shape; ++i) sum -= std::log(1.0 - rng.uniform01());
  return sum;
}

}  // namespace

double default_cell_side_factor(int dimension, GridRecallModel model) {
  if (model == GridRecallModel::kWorstCase) return 2.0;
  return dimension <= 3 ? 1.8 : dimension == 4 ? 1.5 : 1.3;
}

GridDesign::GridDesign(std::vector<Atom> atoms, const RandomGridOptions& options)
    : atoms_(std::move(atoms)), options_(options), dim_(state_size_of(atoms_)) {
  if (!(options_.target_recall > 0.0 && options_.target_recall < 1.0))
    throw std::invalid_argument("RandomGrid: target_recall must be in (0, 1)");
  if (options_.grids < 0 || options_.max_grids < 1)
    throw std::invalid_argument("RandomGrid: grids must be >= 0 and max_grids >= 1");
  if (options_.cell_side_factor < 0.0 || !std::isfinite(options_.cell_side_factor))
    throw std::invalid_argument("RandomGrid: cell_side_factor must be >= 0 (0: automatic)");
}

double GridDesign::initial_factor() const {
  if (options_.cell_side_factor > 0.0) return options_.cell_side_factor;
  return default_cell_side_factor(dimension_of(atoms_), options_.model);
}

void GridDesign::design(double r, double factor) {
  if (!(r > 0.0) || !std::isfinite(r))
    throw std::invalid_argument(
        "RandomGrid: radius must be positive and finite (RandomGridOptions::radius = " + std::to_string(r) + ")");
  if (options_.model == GridRecallModel::kWorstCase && factor < 2.0)
    throw std::invalid_argument("RandomGrid: the worst-case recall model needs cell_side_factor >= 2 (got " +
                                std::to_string(factor) + ")");
  if (r != radius_ || model_offsets_.empty()) {
    radius_ = r;
    if (options_.model == GridRecallModel::kUniformPairs) model_offsets();
  }
  set_geometry(factor);
  choose_grids();
}

// Shifts in cells, stratified across grids: in coordinate c grid g gets
// (pi_c(g) + U) / L, pi_c an independent random permutation, U uniform.
// Each grid's shift is still uniform (p(D) is unchanged), but no two grids
// nearly coincide, and a pair's miss chance is at most (1 - p(D))^L, the
// independent-shift value the design uses: given how many grids split the
// pair along c (a sum of Bernoullis with mean a_c L here, Binomial(L, a_c)
// for independent shifts), which grids they are is a uniform random
// subset either way; the chance that such subsets cover all L grids is
// convex in each subset's size (a mixture of falling factorials), and the
// binomial is the most spread sum of Bernoullis with that mean (Hoeffding
// 1956). Measured: 3-10 times fewer misses than the bound at the same L,
// and far less spread between seeds. SO(2) coordinates add pi * scale, so
// that angles in [-pi, pi) map to [0, period) before the shift.
std::vector<std::vector<double>> GridDesign::draw_shifts() const {
  Rng rng(options_.seed);
  const int grids = grid_count_;
  std::vector<std::vector<double>> shifts(static_cast<std::size_t>(grids), std::vector<double>(dim_));
  std::vector<int> stratum(grids);
  for (int c = 0; c < dim_; ++c) {
    for (int g = 0; g < grids; ++g) stratum[g] = g;
    for (int g = grids - 1; g > 0; --g) std::swap(stratum[g], stratum[rng.below(g + 1)]);
    for (int g = 0; g < grids; ++g) {
      double& shift = shifts[g][c];
      shift = (stratum[g] + rng.uniform01()) / grids;
      if (period_[c] > 0) shift += std::numbers::pi * scale_[c];
    }
  }
  return shifts;
}

// Per coordinate: cells per unit of state coordinate, the period of an
// SO(2) coordinate in cells (0: none), and the cell side in distance units
// (what the recall model divides offsets by).
void GridDesign::set_geometry(double factor) {
  factor_ = factor;
  cell_side_ = factor * radius_;
  scale_.assign(dim_, 0.0);
  period_.assign(dim_, 0);
  width_.assign(dim_, cell_side_);
  so3_.clear();
  for (const Atom& a : atoms_) {
    for (int i = 0; i < a.state_size(); ++i) scale_[a.offset + i] = a.weight / cell_side_;
    if (a.kind == AtomKind::kSO2) {
      const double around = 2.0 * std::numbers::pi * a.weight;
      const int cells = static_cast<int>(std::clamp(std::floor(around / cell_side_), 1.0, 1e9));
      period_[a.offset] = cells;
      scale_[a.offset] = cells / (2.0 * std::numbers::pi);
      width_[a.offset] = cells == 1 ? INFINITY : around / cells;
    }
    if (a.kind == AtomKind::kSO3) so3_.push_back({a.offset, a.weight});
  }
}

void GridDesign::choose_grids() {
  const double target = options_.target_recall;
  if (options_.model == GridRecallModel::kWorstCase) {
    double p = 1.0;
    for (const Atom& a : atoms_) {
      const double w = a.kind == AtomKind::kSO2 ? width_[a.offset] : cell_side_;
      const int k = a.kind == AtomKind::kEuclideanL2 ? a.dim : a.kind == AtomKind::kSO3 ? 4 : 1;
      p = std::min(p, std::pow(1.0 - radius_ / (w * std::sqrt(double(k))), k));
    }
    single_grid_probability_ = p;
    const int need = p >= 1.0 ? 1 : static_cast<int>(std::ceil(std::log1p(-target) / std::log1p(-p) - 1e-9));
    grid_count_ = options_.grids > 0 ? options_.grids : std::max(1, need);
    if (grid_count_ > options_.max_grids) too_many(need);
    expected_recall_ = 1.0 - std::pow(1.0 - p, grid_count_);
    return;
  }
  single_grid_probability_ = log_miss(kModelSamples);
  if (options_.grids > 0) {
    grid_count_ = options_.grids;
    if (grid_count_ > options_.max_grids) too_many(grid_count_);
  } else {
    grid_count_ = least_grids(kModelSamples, single_grid_probability_);
    if (grid_count_ == 0) {
      throw std::invalid_argument(
          "RandomGrid: target_recall " + std::to_string(target) + " is out of reach with cell side factor " +
          std::to_string(factor_) + " and at most " + std::to_string(options_.max_grids) + " grids (a fraction " +
          std::to_string(1.0 - recall(options_.max_grids, kModelSamples)) +
          " of neighbour pairs stays apart; offsets along an axis longer than a cell never meet): use a larger "
          "cell_side_factor or a lower target");
    }
  }
  expected_recall_ = recall(grid_count_, kModelSamples);
}

void GridDesign::too_many(int need) const {
  throw std::invalid_argument("RandomGrid: the design needs " + std::to_string(need) + " grids, more than max_grids " +
                              std::to_string(options_.max_grids) + ": use a larger cell_side_factor");
}

// kModelSamples offsets D uniform in the r-ball of the space's metric, in
// distance units per state coordinate (|D_c|), into model_offsets_. The
// metric is sum_a w_a rho_a, so the atoms' shares t_a of r are Dirichlet
// (dim_1, ..., dim_m, 1) (uniform in a ball of an l1-sum of norms; for one
// atom t = r U^(1/d), stratified here); within an atom the direction is
// uniform for its norm (L2, and SO(3) as R^4 chords, taken as long as the
// angle: conservative; L1: normalised exponentials). A fixed seed: the
// design depends only on the space, the radius and the options.
void GridDesign::model_offsets() {
  Rng rng(0x243F6A8885A308D3ull);
  model_offsets_.assign(static_cast<std::size_t>(kModelSamples) * dim_, 0.0);
  const int d = dimension_of(atoms_);
  std::vector<double> share(atoms_.size());
  for (int s = 0; s < kModelSamples; ++s) {
    if (atoms_.size() == 1) {
      // Stratified radii, in an order that keeps any prefix stratified.
      const int stratum = static_cast<int>(bit_reverse(static_cast<std::uint32_t>(s)) >> (32 - kModelBits));
      share[0] = radius_ * std::pow((stratum + rng.uniform01()) / kModelSamples, 1.0 / d);
    } else {
      double total = gamma_integer(rng, 1);
      for (std::size_t a = 0; a < atoms_.size(); ++a) total += share[a] = gamma_integer(rng, atoms_[a].dim);
      for (double& t : share) t *= radius_ / total;
    }
    double* x = model_offsets_.data() + static_cast<std::size_t>(s) * dim_;
    for (std::size_t k = 0; k < atoms_.size(); ++k) {
      const Atom& a = atoms_[k];
      const int n = a.state_size();
      double* y = x + a.offset;
      double t = share[k];
      if (a.kind == AtomKind::kSO2) {
        y[0] = std::min(t, std::numbers::pi * a.weight);
      } else if (a.kind == AtomKind::kEuclideanL1) {
        double sum = 0.0;
        for (int i = 0; i < n; ++i) sum += y[i] = -std::log(1.0 - rng.uniform01());
        for (int i = 0; i < n; ++i) y[i] *= t / sum;
      } else {
        if (a.kind == AtomKind::kSO3) t = std::min(t, std::numbers::sqrt2 * a.weight);
        for (int i = 0; i < n; i += 2) {
          const auto [u, v] = normal_pair(rng);
          y[i] = u;
          if (i + 1 < n) y[i + 1] = v;
        }
        double sum = 0.0;
        for (int i = 0; i < n; ++i) sum += y[i] * y[i];
        const double norm = t / std::sqrt(sum);
        for (int i = 0; i < n; ++i) y[i] = std::abs(y[i]) * norm;
      }
    }
  }
}

// log(1 - p(D)) for the first `samples` model offsets under the current
// geometry, into log_miss_ (-inf for p = 1: never missed); returns the
// mean p.
double GridDesign::log_miss(int samples) {
  log_miss_.resize(samples);
  double p_sum = 0.0;
  for (int s = 0; s < samples; ++s) {
    const double* x = model_offsets_.data() + static_cast<std::size_t>(s) * dim_;
    double p = 1.0;
    for (int c = 0; c < dim_; ++c) p *= std::max(0.0, 1.0 - x[c] / width_[c]);
    p_sum += p;
    log_miss_[s] = std::log1p(-p);
  }
  return p_sum / samples;
}

double GridDesign::recall(int grids, int samples) const {
  double miss = 0.0;
  for (int s = 0; s < samples; ++s) miss += std::exp(grids * log_miss_[s]);
  return 1.0 - miss / samples;
}

// The least L with recall(L) >= target, or 0 if max_grids do not reach it.
// The search starts from Jensen's bound: E[(1 - p)^L] >= (1 - E p)^L, so
// no L below log(1 - target) / log(1 - E p) reaches the target.
int GridDesign::least_grids(int samples, double mean_p) const {
  const double target = options_.target_recall;
  if (recall(options_.max_grids, samples) < target) return 0;
  int lo = 0;  // recall(lo) < target <= recall(hi)
  if (mean_p < 1.0) {
    const double bound = std::ceil(std::log1p(-target) / std::log1p(-mean_p)) - 1.0;
    lo = static_cast<int>(std::clamp(bound, 0.0, options_.max_grids - 1.0));
  }
  int hi = std::max(1, lo + 1);
  while (recall(hi, samples) < target) lo = hi, hi = std::min(2 * hi, options_.max_grids);
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (recall(mid, samples) < target ? lo : hi) = mid;
  }
  return hi;
}

// The candidate that minimises the modelled AP cost L(f) * (kGridCost + 2 *
// state size + S(f)). S(f) is the expected number of other states sharing a
// state's cell in one grid, (n - 1) E[p(x - y)] over random pairs of the
// data (p as in the recall model: exact over the shift, no sampling of
// grids); the rest is what one more grid costs per state (hashing, the cell
// lookup, the loop) in units of one cell member scanned (fitted on
// R^6..R^12, n = 1e4..1e5). L(f) uses the first kTuningSamples model offsets
// (a stratified prefix).
double GridDesign::tuned_factor(const std::vector<double>& gaps, std::size_t n) {
  const double per_grid = kGridCost + 2.0 * dim_;
  double best_cost = INFINITY, best = initial_factor();
  for (double factor : kFactors) {
    set_geometry(factor);
    const int grids = least_grids(kTuningSamples, log_miss(kTuningSamples));
    if (grids == 0) continue;
    double together = 0.0;
    for (int k = 0; k < kTuningPairs; ++k) {
      const double* gap = gaps.data() + static_cast<std::size_t>(k) * dim_;
      double p = 1.0;
      for (int c = 0; c < dim_ && p > 0.0; ++c) p *= std::max(0.0, 1.0 - gap[c] / width_[c]);
      together += p;
    }
    const double shared = (double(n) - 1.0) * together / kTuningPairs;
    const double cost = grids * (per_grid + shared);
    if (cost < best_cost) best_cost = cost, best = factor;
  }
  return best;
}

}  // namespace nncd
