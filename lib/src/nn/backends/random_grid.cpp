// Randomly shifted grids for R-NN and all pairs (nn/random_grid.hpp).
#include <limits>

#include "maker.hpp"
#include "nncd/nn/random_grid.hpp"

namespace nncd {
namespace {

template <class S>
std::unique_ptr<NearestNeighbors> make(const S& space, const StateStore& store, const ResolvedOptions& o) {
  RandomGridOptions options;
  options.radius = o.real("radius");
  options.target_recall = o.real("target_recall");
  options.grids = static_cast<int>(o.integer("grids"));
  options.cell_side_factor = o.real("cell_side_factor");
  options.seed = static_cast<std::uint64_t>(o.integer("seed"));
  options.model = o.choice("model") == "worst_case" ? GridRecallModel::kWorstCase : GridRecallModel::kUniformPairs;
  options.beyond_radius =
      o.choice("beyond_radius") == "linear_scan" ? GridBeyondRadius::kLinearScan : GridBeyondRadius::kThrow;
  options.max_grids = static_cast<int>(o.integer("max_grids"));
  return std::make_unique<RandomGrid<S>>(space, store, options);
}

}  // namespace

NnBackendEntry random_grid_backend() {
  using T = OptionSpec::Type;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {{"random_grid",
           "randomly shifted grids built for one radius: R-NN and all pairs, may miss a neighbour",
           {"approximate", "within", "all_pairs", "self_join", "insert", "remove"},
           {{"radius", T::kReal, "the R-NN radius the grids are built for (the CLI sets r)", 0, kInf, true, {}, ""},
            {"target_recall", T::kReal, "expected share of true neighbours found", 0, 0.999999, true, {}, "0.99"},
            {"grids", T::kInt, "number of grids; 0: the least reaching target_recall", 0, 4096, false, {}, "0"},
            {"cell_side_factor", T::kReal, "cell side over radius; 0: tuned", 0, 1e6, false, {}, "0"},
            {"seed", T::kInt, "the grids' shifts", 0, 9007199254740992.0, false, {}, "1"},
            {"model", T::kChoice, "recall model", 0, 0, false, {"uniform_pairs", "worst_case"}, "uniform_pairs"},
            {"beyond_radius",
             T::kChoice,
             "a query beyond the radius: refuse, or scan",
             0,
             0,
             false,
             {"throw", "linear_scan"},
             "throw"},
            {"max_grids", T::kInt, "refuse designs that need more grids", 1, 1 << 20, false, {}, "4096"}}},
          NNCD_INDEX_MAKERS(make)};
}

}  // namespace nncd
