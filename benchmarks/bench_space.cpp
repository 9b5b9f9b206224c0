// Distance/<variant>/<space>: one distance evaluation, on the typed space the
// dispatcher picks ("typed") and on the runtime CompoundSpace ("compound"),
// over a pool of random states built outside the timed loop.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "nncd/space/dispatch.hpp"

namespace {

constexpr int kPool = 1024;

template <nncd::Space S>
void distance_loop(benchmark::State& state, const S& space) {
  nncd::Rng rng(7);
  const int size = space.state_size();
  std::vector<double> pool(static_cast<std::size_t>(kPool + 1) * size);
  for (int i = 0; i <= kPool; ++i) space.sample(rng, pool.data() + i * size);
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < kPool; ++i) sum += space.distance(pool.data() + i * size, pool.data() + (i + 1) * size);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPool);
  state.counters["dist_evals"] = benchmark::Counter(kPool);
  state.counters["ns_per_dist"] =
      benchmark::Counter(kPool * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["dimension"] = space.dimension();
}

const bool registered = [] {
  const std::vector<std::string> specs = {"R2",  "R3", "R6",  "R12", "R32",   "R6/L1", "SO2",
                                          "SO3", "T3", "SE2", "SE3", "SE2^8", "SE3^2", "R2xSO2:0.5xR3"};
  for (const std::string& text : specs) {
    const nncd::SpaceSpec spec = nncd::parse_space_spec(text);
    benchmark::RegisterBenchmark(("Distance/typed/" + text).c_str(), [spec](benchmark::State& state) {
      nncd::with_space(spec, [&](const auto& space) { distance_loop(state, space); });
    });
    benchmark::RegisterBenchmark(("Distance/compound/" + text).c_str(), [spec](benchmark::State& state) {
      distance_loop(state, nncd::CompoundSpace(spec.atoms()));
    });
  }
  return true;
}();

}  // namespace
