// NN_Grow/<backend>/<space>/n:<n>: the NN access pattern of a tree planner,
// from an empty index. Step i (0 .. n-1) takes state s_i of the data set
// (uniform in the space, as RRT*'s steered states are to first order): the
// nearest tree state to it (RRT*'s nearest, the start of the extension),
// the tree states within r_i of it (its neighbours, r_i = min(r_n(i + 1),
// range) with r_n of Eq. 1 at the tree size the new state makes, range a
// fifth of the extent, as OMPL's RRTstar clamps it), then s_i is inserted.
// Step 0 inserts only. One iteration is a whole growth, the time of n steps.
// Every backend that inserts one at a time runs it: nncd's, OMPL's GNAT and
// nanoflann's dynamic (logarithmic) index; and auto_scan, auto held to its
// scan, for tools/calibrate_auto.py.
//
// Counters per step: dist_evals, nodes_visited, reported (from one growth
// apart from the timed ones, so they do not depend on the iteration count).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "nn_backends.hpp"
#include "nn_data.hpp"
#include "nncd/nn/auto_index.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/space/spec.hpp"
#include "nncd/volume/radius.hpp"

namespace nncd::bench {
namespace {

// d from 2 to 36 (R2 .. R32, SE3 = 6, SE3^2 .. SE3^4 = 12 .. 24, SE2^8 = 24,
// SE3^6 = 36: the multi-robot spaces of the study's Figs. 4-5); sizes in half
// decades to 1e4 everywhere (tools/calibrate_auto.py needs the steps
// between them), and 1e5 where a tree pays (d <= 6) for the backends that
// insert without rebuilding and do not scan.
const std::vector<std::string> kGrowSpaces = {"R2",  "R3",  "R6",    "R9",    "R12",   "R16",   "R32",
                                              "SO3", "SE3", "SE3^2", "SE3^3", "SE3^4", "SE2^8", "SE3^6"};
const std::vector<int> kGrowSizes = {100, 300, 1000, 3000, 10000, 100000};

bool worth_growing(const std::string& backend, const std::string& spec, int n) {
  const NnBackendEntry* entry = nn_backends().find(backend);  // nullptr: a peer
  if (entry != nullptr && entry->info.has("rebuilds")) return n <= 1000;
  if (n <= 10000) return true;
  const bool scans = backend == kAutoScan || (entry != nullptr && entry->info.has("scan"));
  return !scans && dimension_of(parse_space_spec(spec).atoms()) <= 6;
}

// r_i for i = 0 .. n-1: Eq. 1 at i + 1 states, clamped to the range. The
// unit-ball volume is worked out once (per call it costs more than the
// growth it measures: an integral on compound spaces), as the planners'
// ConnectionSchedule does.
std::vector<double> grow_radii(const NnDataset& data, double range) {
  const ConnectionRadius eq1 = connection_radius(data.atoms, 2.0, 1.0);
  std::vector<double> r(static_cast<std::size_t>(data.n), 0.0);
  for (int i = 1; i < data.n; ++i)
    r[static_cast<std::size_t>(i)] =
        std::min(range, radius_rn(eq1.dimension, eq1.measure, eq1.unit_ball_volume, 1.0, i + 1.0));
  return r;
}

NnStats grow(const NnDataset& data, const std::string& backend, const std::vector<double>& radii,
             std::vector<Neighbor>& out) {
  const std::unique_ptr<NearestNeighbors> index = make_bench_index(backend, data);
  index->insert(data.ids[0]);
  for (int i = 1; i < data.n; ++i) {
    const double* s = data.data[data.ids[static_cast<std::size_t>(i)]];
    benchmark::DoNotOptimize(index->nearest(s));
    index->within(s, radii[static_cast<std::size_t>(i)], out);
    benchmark::DoNotOptimize(out.data());
    index->insert(data.ids[static_cast<std::size_t>(i)]);
  }
  return index->stats();
}

void run_grow(benchmark::State& state, const std::string& backend, const std::string& spec, int n) {
  const NnDataset& data = nn_dataset(spec, n);
  const double range = 0.2 * with_space(data.spec, [](const auto& space) { return space.extent(); });
  const std::vector<double> radii = grow_radii(data, range);
  std::vector<Neighbor> out;
  for (auto _ : state) grow(data, backend, radii, out);
  const NnStats stats = grow(data, backend, radii, out);
  state.counters["dist_evals"] = double(stats.dist_evals) / n;
  state.counters["nodes_visited"] = double(stats.nodes_visited) / n;
  state.counters["reported"] = double(stats.reported) / n;
  state.counters["r_last"] = radii.back();
  state.counters["us_per_step"] =
      benchmark::Counter(n * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The backends that take one insert at a time and answer nearest and R-NN
// (nncd's by their capabilities; the peers, OMPL's GNAT and nanoflann's
// dynamic index, all do), not the all-pairs baselines.
bool grows(const std::string& backend, const std::string& spec) {
  // auto_scan, where auto's scan is not the plain one: it bounds states
  // first, or compares bounded distances (an SO(3) atom).
  if (backend == kAutoScan) {
    const std::vector<Atom> atoms = parse_space_spec(spec).atoms();
    return scan_bounds_first(atoms) || has_rotation3(atoms);
  }
  if (!rnn_baseline_of(backend).empty()) return false;
  if (const NnBackendEntry* entry = nn_backends().find(backend))
    if (!(entry->info.has("insert") && entry->info.has("nearest") && entry->info.has("within"))) return false;
  return backend_applies(backend, spec, true);
}

std::vector<std::string> grow_backends() {
  std::vector<std::string> all = bench_backends();
  all.push_back(kAutoScan);
  return all;
}

const bool registered = [] {
  for (const std::string& spec : kGrowSpaces)
    for (int n : kGrowSizes)
      for (const std::string& backend : grow_backends()) {
        if (!grows(backend, spec) || !worth_growing(backend, spec, n)) continue;
        const std::string name = "NN_Grow/" + backend + "/" + spec + "/n:" + std::to_string(n);
        benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
          try {
            run_grow(state, backend, spec, n);
          } catch (const std::exception& e) {  // one bad family must not end the run
            state.SkipWithError(e.what());
          }
        })->Unit(benchmark::kMillisecond);
      }
  return true;
}();

}  // namespace
}  // namespace nncd::bench
