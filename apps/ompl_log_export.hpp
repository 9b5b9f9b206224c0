#pragma once
// A merged study (study_shards.hpp) as OMPL benchmark logs
// (io/ompl_benchmark_log.hpp), what `nncd merge --ompl-log DIR` writes: one
// log per distinct job.log.experiment, DIR/<experiment as a token>.log, one
// planner per job.log.planner, one run per job in index order, with the
// properties `time` (result.time_s.total), `<key> time` (every other
// time_s entry), `<key> count` (every counts entry), `solved`, `status`
// (OMPL's enum: Exact solution, Timeout when unsolved, Crash for an error
// job), `best cost` and `solution length` (the cost, where solved), every
// other number of the result by its key (`chi`, `vertices`, `edges`,
// `margin`, ...), `point <key>` for every number of job.point, `seed`,
// `job index` and `wall time`. Common properties: the result's strings and
// job.point's values that every run of the planner that has them agrees on.
// Property names are lower case (`point n` for a point's "N" or "n"), so
// that logs of different experiments loaded into one database (OMPL's
// readBenchmarkLog, Planner Arena) never bring columns whose names differ
// only in case, which SQLite takes for the same column.

#include <string>
#include <vector>

#include "nncd/io/ompl_benchmark_log.hpp"
#include "study_shards.hpp"

namespace nncd::cli {

/// One log: the experiment as the jobs name it, and its log (named by
/// ompl_log_token of that).
struct OmplStudyLog {
  std::string experiment;
  OmplExperiment log;
};

/// The logs of a merged study, in the order the jobs first name their
/// experiments. The jobs must have what parse_job checks with need_log.
std::vector<OmplStudyLog> ompl_study_logs(const Json& merged_header, const StudyJobs& jobs);

/// Writes every log to dir/<log name>.log (creating dir) and returns the
/// paths written. InputError when two experiments map to one file name or
/// a file cannot be written.
std::vector<std::string> write_ompl_study_logs(const std::string& dir, const std::vector<OmplStudyLog>& logs);

}  // namespace nncd::cli
