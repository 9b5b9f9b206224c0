#pragma once
// The design of a RandomGrid (nn/random_grid.hpp): from the space's atoms, a
// radius and the options, the cell side, the number of grids L and the
// grids' shifts. It sees the space only through its atoms, so it is no
// template and is compiled once (src/nn/random_grid_design.cpp).
//
// Recall. A pair with grid offset D shares a cell of one shifted grid with
// probability p(D) = prod_c (1 - |D_c| / w_c)_+; L grids miss it with
// probability at most (1 - p(D))^L. L is the least number of grids whose
// recall reaches target_recall, under one of two models:
//  * kUniformPairs (default): the expected recall over pairs whose offset is
//    uniform in the r-ball of the metric, E[1 - (1 - p(D))^L]. That is the
//    pair distribution of uniformly (or smoothly) sampled states at scale r,
//    the planners' case. Computed deterministically by Monte Carlo over 8192
//    offsets (radii stratified for a single atom). Near the faces of a box,
//    uniform samples have shorter offsets, so there recall is higher than
//    the model's. Data lying along a diagonal would get less, and an offset
//    along an axis longer than a cell is never found, so small cells cap the
//    reachable recall (an error says so).
//  * kWorstCase: every pair at distance <= r is found with probability >=
//    target. For w >= 2r the worst offset of an L2 block of k coordinates
//    spreads evenly, p = (1 - r / (w sqrt k))^k (log(1 - a) is convex in a^2
//    for a <= 1/2), and across atoms the whole budget goes to one atom (each
//    atom's bound is concave in its share): p_worst is the least over atoms
//    of that, 1 - r / w for L1 and SO(2), k = 4 for SO(3). It needs
//    cell_side_factor >= 2 (the default then); at r_n, n = 1e4 in R^6..R^12
//    its build + AP take 1.2-2.4 times as long.
// grids() and expected_recall() report the design; with an explicit number
// of grids, expected_recall() is the model's recall for it. Pairs at
// distance 0 share every cell, so they are found with probability 1.
//
// Cell side. The cost of AP is about L(f) * (c + S(f)) per state, S(f) the
// expected number of other states in a state's cell. With cell_side_factor
// 0 (default), RandomGrid::build() of 512 or more states picks f from a few
// candidates by that model, S measured on the data (tuned_factor());
// otherwise default_cell_side_factor().

#include <cstdint>
#include <utility>
#include <vector>

#include "nncd/space/atom.hpp"

namespace nncd {

enum class GridRecallModel { kUniformPairs, kWorstCase };
enum class GridBeyondRadius { kThrow, kLinearScan };

struct RandomGridOptions {
  double radius = 0.0;            // r the grids are designed for; > 0
  double target_recall = 0.99;    // in (0, 1)
  int grids = 0;                  // explicit L; 0: the least L reaching target_recall
  double cell_side_factor = 0.0;  // w = factor * radius; 0: default_cell_side_factor()
  std::uint64_t seed = 1;
  GridRecallModel model = GridRecallModel::kUniformPairs;
  GridBeyondRadius beyond_radius = GridBeyondRadius::kThrow;
  int max_grids = 4096;  // refuse designs that need more
};

/// The cell side factor used when RandomGridOptions::cell_side_factor is 0
/// and there is no data to tune it on (the constructor, and indexes grown by
/// insert()): the minimum 2 for kWorstCase; for kUniformPairs, the factors
/// that minimised build + AP time on uniform data at the connection radius
/// r_n (n = 1e4): about 1.8 in R^2, R^3, 1.3-1.5 above. RandomGrid::build()
/// of 512 or more states replaces it by a factor tuned on the data.
double default_cell_side_factor(int dimension, GridRecallModel model);

/// The geometry and the number of grids of a RandomGrid for one radius.
/// Coordinates are in cells after scaling by scale(); an SO(2) coordinate
/// wraps after period() cells. Errors are std::invalid_argument, their
/// messages as RandomGrid's.
class GridDesign {
 public:
  /// Random pairs of the data that tuned_factor() takes.
  static constexpr int kTuningPairs = 4096;

  GridDesign() = default;
  /// Checks the options the radius does not enter (target_recall, grids,
  /// max_grids, cell_side_factor); design() checks the rest.
  GridDesign(std::vector<Atom> atoms, const RandomGridOptions& options);

  /// The cell side factor when none is tuned: the option, or
  /// default_cell_side_factor() (the minimum 2 for kWorstCase).
  double initial_factor() const;

  /// Sets radius, cell side and the number of grids for cell side factor
  /// `factor`.
  void design(double r, double factor);

  /// The factor among a few candidates that minimises the modelled AP cost
  /// of n states, given `gaps`: kTuningPairs rows of state_size() values,
  /// per coordinate |x_c - y_c| in distance units for random pairs of the
  /// data. Leaves the geometry of the last candidate: design() again.
  double tuned_factor(const std::vector<double>& gaps, std::size_t n);

  /// The shifts of the grids() grids, per grid one per coordinate in cells
  /// (SO(2) coordinates: plus pi * scale), drawn from the options' seed.
  std::vector<std::vector<double>> draw_shifts() const;

  const RandomGridOptions& options() const { return options_; }
  const std::vector<Atom>& atoms() const { return atoms_; }
  double radius() const { return radius_; }
  double cell_side() const { return cell_side_; }
  /// cell_side() / radius().
  double factor() const { return factor_; }
  /// L, the number of grids.
  int grids() const { return grid_count_; }
  /// The recall the model promises for L grids (kUniformPairs: expected
  /// fraction of pairs found; kWorstCase: the least chance of any one pair).
  double expected_recall() const { return expected_recall_; }
  /// The chance that one grid puts a pair in one cell (kUniformPairs: the
  /// mean over pairs; kWorstCase: the least over pairs).
  double single_grid_probability() const { return single_grid_probability_; }
  /// Per coordinate: cells per unit of state coordinate.
  const std::vector<double>& scale() const { return scale_; }
  /// Per coordinate: the period of an SO(2) coordinate in cells (0: none).
  const std::vector<int>& period() const { return period_; }
  /// (offset, weight) of every SO(3) factor.
  const std::vector<std::pair<int, double>>& so3() const { return so3_; }

 private:
  void set_geometry(double factor);
  void choose_grids();
  [[noreturn]] void too_many(int need) const;
  void model_offsets();
  double log_miss(int samples);
  double recall(int grids, int samples) const;
  int least_grids(int samples, double mean_p) const;

  std::vector<Atom> atoms_;
  RandomGridOptions options_;
  int dim_ = 0;
  double radius_ = 0.0, factor_ = 0.0, cell_side_ = 0.0;
  int grid_count_ = 0;
  double expected_recall_ = 0.0, single_grid_probability_ = 0.0;
  std::vector<double> scale_, width_, model_offsets_, log_miss_;
  std::vector<int> period_;
  std::vector<std::pair<int, double>> so3_;
};

}  // namespace nncd
