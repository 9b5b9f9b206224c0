// nncd merge: joins the shard files of a study into one file
// (study_shards.hpp says what is read, checked and written), and optionally
// writes the jobs as OMPL benchmark logs (--ompl-log DIR,
// ompl_log_export.hpp) and as Google Benchmark JSON (--gbench FILE,
// gbench_export.hpp). The exports are written before the merged file. On
// `out`: one JSON line {"out", "jobs", "jobs_total", "jobs_missing",
// "shards", "ompl_logs"}.

#include <CLI/CLI.hpp>
#include <fstream>
#include <memory>

#include "cli.hpp"
#include "gbench_export.hpp"
#include "nncd/core/error.hpp"
#include "ompl_log_export.hpp"
#include "study_shards.hpp"

namespace nncd::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> shards;
  std::string out, ompl_log, gbench;
  bool allow_partial = false;
};

int run_merge(const MergeArgs& args, std::ostream& out) {
  const bool need_log = !args.ompl_log.empty();
  const MergedStudy study = merge_shards(args.shards, need_log, args.allow_partial);
  const std::string text = merged_text(study);
  std::vector<std::string> logs;
  if (need_log) logs = write_ompl_study_logs(args.ompl_log, ompl_study_logs(study.header, study.jobs));
  if (!args.gbench.empty()) write_gbench(args.gbench, study.header, study.jobs);
  {
    std::ofstream file(args.out, std::ios::binary);
    if (!file) throw InputError("--out " + args.out + ": cannot open for writing");
    file << text;
    file.close();
    if (!file) throw InputError("--out " + args.out + ": write failed");
  }
  Json summary;
  summary["out"] = args.out;
  summary["jobs"] = study.jobs.size();
  summary["jobs_total"] = study.header["jobs_total"];
  summary["jobs_missing"] = study.header["jobs_missing"];
  summary["shards"] = study.shards;
  summary["ompl_logs"] = logs;
  out << summary.dump() << '\n';
  return 0;
}

}  // namespace

void add_merge_command(CLI::App& parent, std::ostream& out, int& exit_code) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = parent.add_subcommand("merge", "Join study shard files (JSON Lines) into one; optionally OMPL logs");
  cmd->add_option("shards", args->shards, "the shard files, in any order")->required();
  cmd->add_option("--out", args->out, "the merged file to write")->required();
  cmd->add_option("--ompl-log", args->ompl_log, "also write one OMPL benchmark log per experiment into this directory");
  cmd->add_option("--gbench", args->gbench, "also write the jobs as Google Benchmark JSON (one run per job)");
  cmd->add_flag("--allow-partial", args->allow_partial, "merge even when jobs are missing");
  cmd->callback([args, &out, &exit_code] { exit_code = run_merge(*args, out); });
}

}  // namespace nncd::cli
