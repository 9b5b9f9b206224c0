#pragma once
// A merged study (study_shards.hpp) as Google Benchmark's --benchmark_out
// JSON, what `nncd merge --gbench FILE` writes, so that what reads bench's
// output (its compare.py, tools/bench_ratios.py) reads the study too. One
// run per job: run_name is the job id without its seed (the point), and the
// seeds of a point are its repetitions; family_index numbers the
// experiments, per_family_instance_index the points of one; real_time and
// cpu_time are the planner's total seconds (time_unit "s"); every time_s
// entry is a counter "<key>_s", every count "n_<key>" (bench_counter_name,
// profile/record.hpp), and the result's other numbers (chi, cost where
// solved, vertices, edges, margin, ...) keep their keys, solved as 0/1. An
// error job is a run with error_occurred.

#include <string>

#include "study_shards.hpp"

namespace nncd::cli {

/// The document {"context", "benchmarks"}; the context comes from the first
/// shard header in merged_from and the study's identity.
Json gbench_json(const Json& merged_header, const StudyJobs& jobs);

/// Writes gbench_json() to `path`; InputError when it cannot.
void write_gbench(const std::string& path, const Json& merged_header, const StudyJobs& jobs);

}  // namespace nncd::cli
