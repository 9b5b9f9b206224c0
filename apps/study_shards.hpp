#pragma once
// The shard files of a study (tools/study.py runs the `nncd plan` jobs, one
// shard per machine or process): reading and checking them, and merging
// them into one study, what `nncd merge` writes (merge_command.cpp) and
// exports (ompl_log_export.hpp, gbench_export.hpp).
//
// A shard file is JSON Lines (UTF-8, one JSON object per line; blank lines
// at the end are ignored, '\r\n' is accepted):
//
//   line 1, the header:
//     {"nncd_study": 1, "mode": "quick", "manifest": "<hex sha256 of the full job list>",
//      "jobs_total": T, "shard": {"index": i, "count": N},
//      "machine": {...}, "build": {...}, "started": "..."}      (the last three free-form)
//   every other line, one job:
//     {"job": {"index": k, "id": "fig4/robots=2/N=10000/seed=3", "experiment": "fig4",
//              "point": {"robots": 2, "N": 10000}, "seed": 3, "argv": ["plan", ...],
//              "log": {"experiment": "<OMPL experiment name>", "planner": "<OMPL planner name>"}},
//      "wall_s": 1.23,
//      "result": {the object `nncd plan` printed}}     or "error": "message" instead of "result"
//
// Checked, each failure an InputError naming the file (and line) and what
// was expected: every line is a JSON object; the header has nncd_study = 1,
// mode (string), manifest (hex string), jobs_total (integer >= 0) and shard
// {index, count} with 0 <= index < count; every header agrees on
// nncd_study, mode, manifest, jobs_total and shard.count, and no shard
// index repeats; every job has job.index (0 <= k < T), job.id (string),
// wall_s (number) and exactly one of result (object) / error (string); a
// job index seen twice must have the same content (its repeats are
// dropped), and one id belongs to one index. For OMPL logs (need_log)
// every job also needs job.log {experiment, planner} (strings) and, where
// given, job.seed and job.point scalars. The other job keys are carried
// through unread. Jobs missing from [0, T) are an error (how many, the
// first few indices, the missing shards) unless partial merges are allowed.
//
// The merged study is a file of the same format: the header
//   {"nncd_study", "mode", "manifest", "jobs_total", "shard": {"index": 0, "count": 1},
//    "jobs_missing": M, "merged_from": [every input header, in shard order]}
// (a merged input contributes its own merged_from, so merging a merged file
// gives it back unchanged), then the jobs by index, each line as read.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace nncd::cli {

/// Study files keep their keys in the order written.
using Json = nlohmann::ordered_json;

/// Where a line was read: "file:line" in error messages.
struct InputLine {
  std::string file;
  std::size_t line = 0;
  std::string str() const { return file + ":" + std::to_string(line); }
};

/// A shard's header: as read, and its checked fields.
struct StudyShard {
  std::string file;
  Json header;
  std::uint64_t version = 0, jobs_total = 0, index = 0, count = 0;
  std::string mode, manifest;
};

/// One job line: as read, where, and its checked index and id.
struct StudyJob {
  Json line;
  InputLine where;
  std::uint64_t index = 0;
  std::string id;
};

/// Every job of a study, by index.
using StudyJobs = std::map<std::uint64_t, StudyJob>;

/// The shards merged: the merged header (above) and the jobs.
struct MergedStudy {
  Json header;
  StudyJobs jobs;
  std::size_t shards = 0;
};

/// Checks one job line read at `where` of a study of jobs_total jobs (with
/// the keys OMPL logs need when need_log).
StudyJob parse_job(Json line, const InputLine& where, std::uint64_t jobs_total, bool need_log);

/// Reads one shard file: its header and its jobs, in file order.
std::pair<StudyShard, std::vector<StudyJob>> read_shard(const std::string& path, bool need_log);

/// Reads, checks and merges the shard files (in any order).
MergedStudy merge_shards(const std::vector<std::string>& paths, bool need_log, bool allow_partial);

/// The merged file: the header line, then the jobs by index.
std::string merged_text(const MergedStudy& study);

}  // namespace nncd::cli
