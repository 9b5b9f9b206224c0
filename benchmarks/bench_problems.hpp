#pragma once
// What the scenario-driven families (CD/LP in bench_cd.cpp, Chi in
// bench_chi.cpp) share: naming a problem by spec, and registering a
// benchmark whose failure is reported as a skipped run, not a crash.

#include <benchmark/benchmark.h>

#include <exception>
#include <string>
#include <utility>

#include "nncd/scenario/omplapp_problem.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd::bench {

/// A scenario spec (scenario.hpp), or cfg:<name> for data/problems/<name>.cfg.
inline Problem load_problem(const std::string& spec) {
  if (spec.rfind("cfg:", 0) == 0)
    return load_omplapp_problem(std::string(NNCD_DATA_DIR).append("/problems/").append(spec.substr(4)).append(".cfg"));
  return make_scenario(spec);
}

/// Registers body(state) under `name`; an exception skips that run with its
/// message (one bad family must not end the run). Returns the benchmark to
/// configure (Unit, Iterations, ...).
template <class F>
benchmark::internal::Benchmark* add_guarded(const std::string& name, F body) {
  return benchmark::RegisterBenchmark(name.c_str(), [body = std::move(body)](benchmark::State& state) {
    try {
      body(state);
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
    }
  });
}

}  // namespace nncd::bench
