#pragma once
// Every backend the NN benchmarks run, nncd's and the peers', made for a
// data set through one function so that the benchmark bodies stay generic.

#include <memory>
#include <string>
#include <vector>

#include "nn_data.hpp"
#include "nncd/nn/index.hpp"

namespace nncd::bench {

/// nncd's backends (the registry), then for each exact one that answers all
/// pairs by a self-join "<name>_rnn" (the same index answering all pairs by
/// n R-NN queries, the baseline the join must beat), then the peers.
const std::vector<std::string>& bench_backends();

/// `auto` held to its scan (no trial tree): NN_Grow's row from which
/// tools/calibrate_auto.py prices the scan's bounding pass.
inline const std::string kAutoScan = "auto_scan";

/// The backend under a "<name>_rnn" baseline, or empty for any other name.
std::string rnn_baseline_of(const std::string& bench_backend);

/// Whether `backend` runs on `spec` (nanoflann: R^d only) for an operation
/// that needs nearest / k-nearest queries or not (random_grid has neither).
bool backend_applies(const std::string& backend, const std::string& spec, bool needs_nearest);

std::unique_ptr<NearestNeighbors> make_bench_index(const std::string& backend, const NnDataset& data);

}  // namespace nncd::bench
