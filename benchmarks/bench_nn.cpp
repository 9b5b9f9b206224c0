// NN_<Op>/<backend>/<space>/n:<n>: one templated body per operation, run
// on every backend (nncd's and the peers') over the same data and queries.
// Op: Nearest, KNearest (k = k_n), Within (r = r_n), AllPairs (r = r_n),
// Build (batch, per build), Insert (one at a time, per insert).
// Counters per query (or per build): dist_evals, nodes_visited, reported.

#include <benchmark/benchmark.h>

#include <functional>
#include <tuple>

#include "nn_backends.hpp"
#include "nn_data.hpp"
#include "nncd/nn/auto_index.hpp"
#include "nncd/nn/factory.hpp"

namespace nncd::bench {
namespace {

const std::vector<std::string> kSpaces = {"R2",  "R3",  "R6",  "R9",  "R12",   "R16",
                                          "R32", "SO3", "SE2", "SE3", "SE3^2", "SE2^8"};
const std::vector<int> kSizes = {1000, 10000, 100000};
// Queries whose work the counters report (the same ones on every machine).
constexpr int kCountedQueries = 16;
// Queries run untimed before the timed loop: twice auto's trial
// (AutoOptions::probe_queries), so that a static query is timed on the
// structure auto settled on, not on its trial (docs/PERFORMANCE.md). The
// cached index is rebuilt whenever another benchmark ran in between, as
// random interleaving makes it do every repetition, and for each kind of
// query: auto settles once, on the queries it is first asked, and a
// nearest-query trial's tree is not what it would choose for R-NN (R^12 at
// 10^5: R-NN on it 4.1x slower than on the scan).
constexpr int kWarmUpQueries = 2 * AutoOptions{}.probe_queries;

enum class Op { kNearest, kKNearest, kWithin, kAllPairs, kBuild, kInsert };
const std::vector<std::pair<Op, std::string>> kOps = {{Op::kNearest, "Nearest"}, {Op::kKNearest, "KNearest"},
                                                      {Op::kWithin, "Within"},   {Op::kAllPairs, "AllPairs"},
                                                      {Op::kBuild, "Build"},     {Op::kInsert, "Insert"}};

// The built index of the benchmark being run, kept across its repetitions
// while nothing else runs in between; one per kind of query, since auto
// decides per kind and a row must time what it settles on for its own.
NearestNeighbors& cached_index(const std::string& backend, const NnDataset& data, Op op) {
  // The data set's generation, not its name: a set rebuilt for the same
  // (space, n) is a new object, and an index over the old one would read
  // freed states (nn_data.hpp).
  using Key = std::tuple<std::string, std::uint64_t, Op>;
  static Key key;
  static std::unique_ptr<NearestNeighbors> index;
  const Key wanted{backend, data.generation, op};
  if (key != wanted || !index) {
    index.reset();
    index = make_bench_index(backend, data);
    index->build(data.ids);
    key = wanted;
  }
  return *index;
}

void report(benchmark::State& state, const NnStats& before, const NnStats& after) {
  const auto avg = benchmark::Counter::kAvgIterations;
  state.counters["dist_evals"] = benchmark::Counter(double(after.dist_evals - before.dist_evals), avg);
  state.counters["nodes_visited"] = benchmark::Counter(double(after.nodes_visited - before.nodes_visited), avg);
  state.counters["reported"] = benchmark::Counter(double(after.reported - before.reported), avg);
}

void run_query(benchmark::State& state, const std::string& backend, const std::string& spec, int n, Op op) {
  const NnDataset& data = nn_dataset(spec, n);
  NearestNeighbors& index = cached_index(backend, data, op);
  std::vector<Neighbor> out;
  std::vector<NeighborPair> pairs;
  auto query = [&](std::size_t i) {
    const double* q = data.queries[static_cast<Id>(i % kQueryPool)];
    switch (op) {
      case Op::kNearest:
        benchmark::DoNotOptimize(index.nearest(q));
        break;
      case Op::kKNearest:
        index.nearest_k(q, static_cast<std::size_t>(data.k_n), out);
        break;
      case Op::kWithin:
        index.within(q, data.r_n, out);
        break;
      case Op::kAllPairs:
        index.all_pairs_within(data.r_n, pairs);
        break;
      default:
        break;
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(pairs.data());
  };
  const int warm_up = op == Op::kAllPairs ? 1 : kWarmUpQueries;
  for (int w = 0; w < warm_up; ++w) query(static_cast<std::size_t>(w));
  std::size_t i = 0;
  for (auto _ : state) query(i++);
  // Counters from a fixed, untimed set of queries: how many iterations the
  // timed loop ran depends on the machine, what a query costs must not.
  const int counted = op == Op::kAllPairs ? 1 : kCountedQueries;
  index.reset_stats();
  for (int c = 0; c < counted; ++c) query(static_cast<std::size_t>(c));
  const NnStats stats = index.stats();
  state.counters["dist_evals"] = double(stats.dist_evals) / counted;
  state.counters["nodes_visited"] = double(stats.nodes_visited) / counted;
  state.counters["reported"] = double(stats.reported) / counted;
  state.counters["k"] = double(data.k_n);
  state.counters["r"] = data.r_n;
}

void run_construction(benchmark::State& state, const std::string& backend, const std::string& spec, int n, Op op) {
  const NnDataset& data = nn_dataset(spec, n);
  NnStats total;
  for (auto _ : state) {
    std::unique_ptr<NearestNeighbors> index = make_bench_index(backend, data);
    if (op == Op::kBuild) {
      index->build(data.ids);
    } else {
      for (Id id : data.ids) index->insert(id);
    }
    total.dist_evals += index->stats().dist_evals;
    total.nodes_visited += index->stats().nodes_visited;
    state.PauseTiming();
    index.reset();
    state.ResumeTiming();
  }
  report(state, NnStats{}, total);
  if (op == Op::kInsert)
    state.counters["ns_per_insert"] =
        benchmark::Counter(n * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Combinations too slow to be worth running: all pairs at large n on
// backends that answer it by n R-NN queries (quadratic where high
// dimension defeats pruning) or by a full scan (capabilities "self_join"
// and "scan" in nn/factory.hpp).
bool worth_running(const std::string& backend, Op op, int n) {
  if (n > 100000) return op == Op::kNearest || op == Op::kBuild;
  if (op != Op::kAllPairs) return true;
  const NnBackendEntry* entry = nn_backends().find(backend);  // nullptr: a peer
  if (entry != nullptr && entry->info.has("scan")) return n <= 1000;
  return n <= 10000 || (entry != nullptr && entry->info.has("self_join"));
}

// The size at which the issue sets SO(3) its goal (nearest under 3 us).
const std::vector<int>& sizes_for(const std::string& spec) {
  static const std::vector<int> so3 = {1000, 10000, 100000, 300000};
  return spec == "SO3" ? so3 : kSizes;
}

const bool registered = [] {
  for (const std::string& spec : kSpaces)
    for (int n : sizes_for(spec))
      for (const std::string& backend : bench_backends())
        for (const auto& [op, op_name] : kOps) {
          const bool needs_nearest = op == Op::kNearest || op == Op::kKNearest;
          // n R-NN queries cost minutes at n = 1e5 in 9+ dimensions.
          const bool is_baseline = !rnn_baseline_of(backend).empty();
          const bool rnn_baseline = is_baseline && op == Op::kAllPairs && (n <= 10000 || spec == "R6");
          if (is_baseline && !rnn_baseline) continue;
          if (!rnn_baseline && (!backend_applies(backend, spec, needs_nearest) || !worth_running(backend, op, n)))
            continue;
          const std::string name = "NN_" + op_name + "/" + backend + "/" + spec + "/n:" + std::to_string(n);
          const Op o = op;
          const int size = n;
          const std::string b = backend, s = spec;
          auto* registered_benchmark = benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
            try {
              if (o == Op::kBuild || o == Op::kInsert)
                run_construction(state, b, s, size, o);
              else
                run_query(state, b, s, size, o);
            } catch (const std::exception& e) {  // one bad family must not end the run
              state.SkipWithError(e.what());
            }
          });
          registered_benchmark->Unit(benchmark::kMicrosecond);
          if (o == Op::kAllPairs || o == Op::kBuild || o == Op::kInsert)
            registered_benchmark->Unit(benchmark::kMillisecond);
        }
  return true;
}();

}  // namespace
}  // namespace nncd::bench
