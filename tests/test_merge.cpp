// nncd merge's pieces called directly (apps/study_shards.hpp,
// gbench_export.hpp, ompl_log_export.hpp): a job line's checks, and the
// Google Benchmark JSON and OMPL logs of a small in-memory study. The CLI
// around them is tested in test_cli.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "gbench_export.hpp"
#include "nncd/core/error.hpp"
#include "ompl_log_export.hpp"
#include "study_shards.hpp"

namespace nncd::cli {
namespace {

constexpr std::uint64_t kJobsTotal = 4;

// A merged header of one shard, as merge_shards() writes it.
Json merged_header() {
  Json shard = {{"nncd_study", 1},
                {"mode", "quick"},
                {"manifest", "ab12"},
                {"jobs_total", kJobsTotal},
                {"shard", {{"index", 0}, {"count", 1}}},
                {"machine", {{"host", "box"}, {"cores", 8}}},
                {"started", "2026-12-13T10:00:00"}};
  Json header = {{"nncd_study", 1},
                 {"mode", "quick"},
                 {"manifest", "ab12"},
                 {"jobs_total", kJobsTotal},
                 {"shard", {{"index", 0}, {"count", 1}}},
                 {"jobs_missing", 1}};
  header["merged_from"] = Json::array({shard});
  return header;
}

// Job k of experiment `experiment`, point N = n: solved unless `solved` is
// false; an error job when `error` is given.
Json job_line(std::uint64_t k, const std::string& experiment, int n, int seed, bool solved = true,
              const std::string& error = "") {
  Json line;
  line["job"] = {{"index", k},
                 {"id", experiment + "/N=" + std::to_string(n) + "/seed=" + std::to_string(seed)},
                 {"experiment", experiment},
                 {"point", {{"N", n}, {"scenario", "cubicles"}}},
                 {"seed", seed},
                 {"argv", {"plan", "--time-limit", "5"}},
                 {"log", {{"experiment", experiment + " cubicles"}, {"planner", "nncd_sprm"}}}};
  line["wall_s"] = 0.5 + static_cast<double>(k);
  if (!error.empty()) {
    line["error"] = error;
    return line;
  }
  line["result"] = {{"planner", "sprm_star"},
                    {"solved", solved},
                    {"cost", solved ? Json(2.5) : Json(nullptr)},
                    {"vertices", 12},
                    {"chi", 0.25},
                    {"time_s", {{"nn", 0.01}, {"cd", 0.04}, {"total", 0.125}}},
                    {"counts", {{"nn", 5}, {"cd", 50}}}};
  return line;
}

// Three jobs: two seeds of fig4 N=10 (one unsolved), an error job of fig5.
StudyJobs study_jobs() {
  StudyJobs jobs;
  const Json lines[] = {job_line(0, "fig4", 10, 1), job_line(1, "fig4", 10, 2, false),
                        job_line(3, "fig5", 20, 1, true, "nncd plan: exit 1")};
  std::size_t number = 2;
  for (const Json& line : lines) {
    StudyJob job = parse_job(line, {"study.jsonl", number++}, kJobsTotal, true);
    jobs.emplace(job.index, std::move(job));
  }
  return jobs;
}

const OmplValue* value_of(const OmplRun& run, const std::string& name) {
  const auto it = std::find_if(run.begin(), run.end(), [&](const OmplValue& v) { return v.name == name; });
  return it == run.end() ? nullptr : &*it;
}

TEST(MergeJobs, ParseJobNamesTheLineOfWhatIsMissing) {
  Json no_log = job_line(0, "fig4", 10, 1);
  no_log["job"].erase("log");
  EXPECT_NO_THROW(parse_job(no_log, {"s.jsonl", 7}, kJobsTotal, false));
  try {
    parse_job(no_log, {"s.jsonl", 7}, kJobsTotal, true);
    FAIL() << "a job without job.log passed for OMPL logs";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.jsonl:7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"log\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_job(job_line(kJobsTotal, "fig4", 10, 1), {"s.jsonl", 8}, kJobsTotal, false), InputError);
}

TEST(MergeGbench, OneRunPerJobSeedsAreRepetitionsCountersByTheRecordRule) {
  const Json document = gbench_json(merged_header(), study_jobs());
  const Json& context = document["context"];
  EXPECT_EQ(context["host_name"], "box");
  EXPECT_EQ(context["num_cpus"], 8);
  EXPECT_EQ(context["date"], "2026-12-13T10:00:00");
  EXPECT_EQ(context["nncd_study"], (Json{{"mode", "quick"}, {"manifest", "ab12"}, {"jobs_total", kJobsTotal}}));

  const Json& runs = document["benchmarks"];
  ASSERT_EQ(runs.size(), 3u);
  // The two seeds of one point: one run name, repetitions 0 and 1.
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(runs[r]["name"], "fig4/N=10");
    EXPECT_EQ(runs[r]["run_name"], "fig4/N=10");
    EXPECT_EQ(runs[r]["family_index"], 0);
    EXPECT_EQ(runs[r]["per_family_instance_index"], 0);
    EXPECT_EQ(runs[r]["repetitions"], 2);
    EXPECT_EQ(runs[r]["repetition_index"], r);
    EXPECT_EQ(runs[r]["real_time"], 0.125);
    EXPECT_EQ(runs[r]["cpu_time"], 0.125);
    EXPECT_EQ(runs[r]["time_unit"], "s");
    EXPECT_EQ(runs[r]["nn_s"], 0.01);
    EXPECT_EQ(runs[r]["cd_s"], 0.04);
    EXPECT_FALSE(runs[r].contains("total_s"));
    EXPECT_EQ(runs[r]["n_nn"], 5);
    EXPECT_EQ(runs[r]["n_cd"], 50);
    EXPECT_EQ(runs[r]["vertices"], 12);
    EXPECT_EQ(runs[r]["chi"], 0.25);
    EXPECT_FALSE(runs[r].contains("planner"));  // strings are no counters
  }
  EXPECT_EQ(runs[0]["solved"], 1);
  EXPECT_EQ(runs[0]["cost"], 2.5);
  EXPECT_EQ(runs[1]["solved"], 0);
  EXPECT_FALSE(runs[1].contains("cost"));
  // The error job: its own family, no times.
  EXPECT_EQ(runs[2]["name"], "fig5/N=20");
  EXPECT_EQ(runs[2]["family_index"], 1);
  EXPECT_EQ(runs[2]["error_occurred"], true);
  EXPECT_EQ(runs[2]["error_message"], "nncd plan: exit 1");
  EXPECT_FALSE(runs[2].contains("real_time"));
}

TEST(MergeOmplLog, OneLogPerExperimentOneRunPerJob) {
  const std::vector<OmplStudyLog> logs = ompl_study_logs(merged_header(), study_jobs());
  ASSERT_EQ(logs.size(), 2u);
  EXPECT_EQ(logs[0].experiment, "fig4 cubicles");
  EXPECT_EQ(logs[1].experiment, "fig5 cubicles");
  const OmplExperiment& fig4 = logs[0].log;
  EXPECT_EQ(fig4.name, "fig4_cubicles");
  EXPECT_EQ(fig4.host, "box");
  EXPECT_EQ(fig4.date, "2026-12-13T10:00:00");
  EXPECT_EQ(fig4.time_limit_s, 5.0);
  EXPECT_EQ(fig4.total_s, 0.5 + 1.5);
  EXPECT_EQ(fig4.run_count, 2u);
  ASSERT_EQ(fig4.planners.size(), 1u);
  const OmplPlanner& planner = fig4.planners[0];
  EXPECT_EQ(planner.name, "nncd_sprm");
  // Common: the strings and point values every run agrees on.
  EXPECT_EQ(planner.common.at("point scenario"), "cubicles");
  EXPECT_EQ(planner.common.at("point n"), "10");
  EXPECT_EQ(planner.common.at("planner"), "sprm_star");
  EXPECT_EQ(planner.common.at("study experiment"), "fig4");
  ASSERT_EQ(planner.runs.size(), 2u);

  const OmplRun& solved = planner.runs[0];
  ASSERT_NE(value_of(solved, "time"), nullptr);
  EXPECT_EQ(value_of(solved, "time")->text, OmplValue::real("time", 0.125).text);
  EXPECT_EQ(value_of(solved, "nn time")->type, OmplType::kReal);
  EXPECT_EQ(value_of(solved, "cd count")->text, "50");
  EXPECT_EQ(value_of(solved, "cd count")->type, OmplType::kInteger);
  EXPECT_EQ(value_of(solved, "point n")->text, "10");  // lower case
  EXPECT_EQ(value_of(solved, "point N"), nullptr);
  EXPECT_EQ(value_of(solved, "status")->text, std::to_string(kOmplStatusExactSolution));
  EXPECT_EQ(value_of(solved, "best cost")->text, OmplValue::real("best cost", 2.5).text);
  const OmplRun& unsolved = planner.runs[1];
  EXPECT_EQ(value_of(unsolved, "status")->text, std::to_string(kOmplStatusTimeout));
  EXPECT_EQ(value_of(unsolved, "best cost"), nullptr);
  const OmplRun& crashed = logs[1].log.planners.at(0).runs.at(0);
  EXPECT_EQ(value_of(crashed, "status")->text, std::to_string(kOmplStatusCrash));
  EXPECT_EQ(value_of(crashed, "time"), nullptr);

  std::ostringstream text;
  write_ompl_benchmark_log(text, fig4);
  EXPECT_EQ(text.str().rfind("OMPL version 1.5.2\nExperiment fig4_cubicles\n", 0), 0u) << text.str();
  EXPECT_NE(text.str().find("\n2 runs\n"), std::string::npos) << text.str();
}

}  // namespace
}  // namespace nncd::cli
