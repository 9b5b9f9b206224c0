// nncd merge: joins the shard files of a study (tools/study.py runs the
// `nncd plan` jobs, one shard per machine or process) into one file, and
// optionally writes them as OMPL benchmark logs.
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
// Checked, each failure an error naming the file (and line) and what was
// expected: every line is a JSON object; the header has nncd_study = 1, mode
// (string), manifest (hex string), jobs_total (integer >= 0) and shard
// {index, count} with 0 <= index < count; every header agrees on nncd_study,
// mode, manifest, jobs_total and shard.count, and no shard index repeats;
// every job has job.index (0 <= k < T), job.id (string), wall_s (number) and
// exactly one of result (object) / error (string); a job index seen twice
// must have the same content (its repeats are dropped), and one id belongs
// to one index. With --ompl-log every job also needs job.log {experiment,
// planner} (strings) and, where given, job.seed and job.point scalars. The
// other job keys are carried through unread. Jobs missing from [0, T) are
// an error (how many, the first few indices, the missing shards) unless
// --allow-partial.
//
// The output is a file of the same format: the header
//   {"nncd_study", "mode", "manifest", "jobs_total", "shard": {"index": 0, "count": 1},
//    "jobs_missing": M, "merged_from": [every input header, in shard order]}
// (a merged input contributes its own merged_from, so merging a merged file
// gives it back unchanged), then the jobs by index, each line as read. On
// `out`: one JSON line {"out", "jobs", "jobs_total", "jobs_missing",
// "shards", "ompl_logs"}.
//
// --gbench FILE writes the jobs as Google Benchmark JSON, one run per job
// (write_gbench below says how a result maps to a run).
//
// --ompl-log DIR writes one OMPL benchmark log (io/ompl_benchmark_log.hpp)
// per distinct job.log.experiment, DIR/<experiment as a token>.log: one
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

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "cli.hpp"
#include "nncd/core/error.hpp"
#include "nncd/io/ompl_benchmark_log.hpp"
#include "nncd/profile/record.hpp"

namespace nncd::cli {
namespace {

using Json = nlohmann::ordered_json;

struct MergeArgs {
  std::vector<std::string> shards;
  std::string out, ompl_log, gbench;
  bool allow_partial = false;
};

// Where a value was read: "file:line".
struct Where {
  std::string file;
  std::size_t line = 0;
  std::string str() const { return file + ":" + std::to_string(line); }
};

[[noreturn]] void fail(const Where& where, const std::string& message) {
  throw InputError(where.str() + ": " + message);
}

// A value as a short quote for an error message.
std::string quote(const Json& value) {
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

const Json& member(const Json& object, const std::string& key, const Where& where, const std::string& what) {
  const auto it = object.find(key);
  if (it == object.end()) fail(where, what + ": missing key \"" + key + "\"");
  return *it;
}

std::uint64_t need_count(const Json& object, const std::string& key, const Where& where, const std::string& what) {
  const Json& v = member(object, key, where, what);
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(v.get<std::int64_t>());
  fail(where, what + ": \"" + key + "\": expected a non-negative integer, got " + quote(v));
}

const std::string& need_string(const Json& object, const std::string& key, const Where& where,
                               const std::string& what) {
  const Json& v = member(object, key, where, what);
  if (!v.is_string()) fail(where, what + ": \"" + key + "\": expected a string, got " + quote(v));
  return v.get_ref<const std::string&>();
}

const Json& need_object(const Json& object, const std::string& key, const Where& where, const std::string& what) {
  const Json& v = member(object, key, where, what);
  if (!v.is_object()) fail(where, what + ": \"" + key + "\": expected an object, got " + quote(v));
  return v;
}

struct Shard {
  std::string file;
  Json header;
  std::uint64_t version = 0, jobs_total = 0, index = 0, count = 0;
  std::string mode, manifest;
};

struct Job {
  Json line;
  Where where;
  std::uint64_t index = 0;
  std::string id;
};

Shard parse_header(const Json& header, const Where& where) {
  const std::string what = "header";
  Shard s;
  s.file = where.file;
  s.header = header;
  s.version = need_count(header, "nncd_study", where, what);
  if (s.version != 1)
    fail(where, "header: study format version " + std::to_string(s.version) + " is not supported (expected 1)");
  s.mode = need_string(header, "mode", where, what);
  s.manifest = need_string(header, "manifest", where, what);
  if (s.manifest.empty() || s.manifest.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    fail(where, "header: \"manifest\": expected a hex digest, got " + quote(header["manifest"]));
  s.jobs_total = need_count(header, "jobs_total", where, what);
  const Json& shard = need_object(header, "shard", where, what);
  s.index = need_count(shard, "index", where, "header shard");
  s.count = need_count(shard, "count", where, "header shard");
  if (s.index >= s.count)
    fail(where,
         "header: shard index " + std::to_string(s.index) + " is not below shard count " + std::to_string(s.count));
  if (const auto it = header.find("merged_from"); it != header.end() && !it->is_array())
    fail(where, "header: \"merged_from\": expected an array, got " + quote(*it));
  return s;
}

Job parse_job(Json line, const Where& where, std::uint64_t jobs_total, bool need_log) {
  Job job;
  job.where = where;
  const Json& j = need_object(line, "job", where, "job line");
  job.index = need_count(j, "index", where, "job");
  if (job.index >= jobs_total)
    fail(where, "job: \"index\" " + std::to_string(job.index) +
                    " is out of range: expected 0 <= index < jobs_total = " + std::to_string(jobs_total));
  job.id = need_string(j, "id", where, "job");
  if (!member(line, "wall_s", where, "job line").is_number())
    fail(where, "job line: \"wall_s\": expected a number, got " + quote(line["wall_s"]));
  const bool has_result = line.contains("result"), has_error = line.contains("error");
  if (has_result == has_error) fail(where, "job line: expected exactly one of \"result\", \"error\"");
  if (has_result && !line["result"].is_object())
    fail(where, "job line: \"result\": expected an object, got " + quote(line["result"]));
  if (has_error && !line["error"].is_string())
    fail(where, "job line: \"error\": expected a string, got " + quote(line["error"]));
  if (need_log) {
    const Json& log = need_object(j, "log", where, "job (for --ompl-log)");
    need_string(log, "experiment", where, "job log");
    need_string(log, "planner", where, "job log");
    if (j.contains("seed") && !j["seed"].is_number_integer())
      fail(where, "job: \"seed\": expected an integer, got " + quote(j["seed"]));
    if (j.contains("point") && !j["point"].is_object())
      fail(where, "job: \"point\": expected an object, got " + quote(j["point"]));
  }
  job.line = std::move(line);
  return job;
}

// Reads one shard: its header and its jobs (in file order).
std::pair<Shard, std::vector<Job>> read_shard(const std::string& path, bool need_log) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the shard file");
  std::optional<Shard> shard;
  std::vector<Job> jobs;
  std::string text;
  std::size_t number = 0, blank_since = 0;  // blank_since: the first of the current run of blank lines
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const Where where{path, number};
    if (text.find_first_not_of(" \t") == std::string::npos) {
      if (blank_since == 0) blank_since = number;
      continue;
    }
    if (blank_since != 0)
      fail({path, blank_since}, "blank line inside the file (only trailing blank lines are allowed)");
    Json line;
    try {
      line = Json::parse(text);
    } catch (const Json::parse_error& e) {
      fail(where, std::string("malformed JSON: ") + e.what());
    }
    if (!line.is_object()) fail(where, "expected a JSON object, got " + quote(line));
    if (!shard) {
      if (!line.contains("nncd_study")) fail(where, "expected the study header (an object with \"nncd_study\")");
      shard = parse_header(line, where);
    } else {
      if (line.contains("nncd_study")) fail(where, "a second header; expected a job line");
      jobs.push_back(parse_job(std::move(line), where, shard->jobs_total, need_log));
    }
  }
  if (in.bad()) throw InputError(path + ": read error");
  if (!shard) throw InputError(path + ": empty; expected a study header on line 1");
  return {std::move(*shard), std::move(jobs)};
}

void check_agree(const Shard& first, const Shard& other, const std::string& key, const std::string& a,
                 const std::string& b) {
  if (a != b)
    throw InputError(other.file + ": header \"" + key + "\" is " + b + " but " + first.file + " has " + a +
                     ": shards of different studies cannot be merged");
}

// --- OMPL benchmark logs -------------------------------------------------

// A JSON number as a typed value; counts beyond int64 become REAL.
std::optional<OmplValue> number_value(const std::string& name, const Json& v) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      return OmplValue::integer(name, static_cast<std::int64_t>(u));
    return OmplValue::real(name, static_cast<double>(u));
  }
  if (v.is_number_integer()) return OmplValue::integer(name, v.get<std::int64_t>());
  if (v.is_number_float()) return OmplValue::real(name, v.get<double>());
  if (v.is_boolean()) return OmplValue::boolean(name, v.get<bool>());
  return std::nullopt;
}

// A property name from an untrusted key: its words in lower case.
std::string property_name(const std::string& key) {
  std::string name = ompl_property_words(key);
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name;
}

// The first of two properties whose names end up the same wins. A reader's
// column joins the words with '_' ("a b" and "a_b" are one column), so
// that is the name compared.
struct RunBuilder {
  OmplRun run;
  std::set<std::string> names;
  void add(std::optional<OmplValue> v) {
    if (!v) return;
    v->name = property_name(v->name);
    std::string column = v->name;
    std::replace(column.begin(), column.end(), ' ', '_');
    if (v->name.empty() || (v->name[0] >= '0' && v->name[0] <= '9')) return;
    if (names.insert(column).second) run.push_back(std::move(*v));
  }
};

struct LogPlanner {
  OmplPlanner planner;
  // Candidate common properties: value, and whether every run that has the
  // key agrees on it.
  std::map<std::string, std::pair<std::string, bool>> common;
  void offer(const std::string& key, const std::string& value) {
    const auto [it, inserted] = common.emplace(key, std::pair{value, true});
    if (!inserted && it->second.first != value) it->second.second = false;
  }
};

struct LogExperiment {
  std::string name;
  std::vector<LogPlanner> planners;
  std::map<std::string, std::size_t> planner_index;
  double total_s = 0.0, time_limit_s = 0.0;
};

OmplRun run_of(const Json& line, LogPlanner& planner) {
  const Json& job = line["job"];
  const double wall = line["wall_s"].get<double>();
  RunBuilder b;
  b.add(OmplValue::integer("job index", static_cast<std::int64_t>(job["index"].get<std::uint64_t>())));
  b.add(OmplValue::real("wall time", wall));
  if (job.contains("seed")) b.add(number_value("seed", job["seed"]));
  if (job.contains("experiment") && job["experiment"].is_string())
    planner.offer("study experiment", job["experiment"].get<std::string>());
  if (job.contains("point"))
    for (const auto& [key, v] : job["point"].items()) {
      b.add(number_value("point " + key, v));
      if (v.is_primitive()) planner.offer("point " + key, v.is_string() ? v.get<std::string>() : v.dump());
    }
  if (!line.contains("result")) {
    b.add(OmplValue::boolean("solved", false));
    b.add(OmplValue::enumeration("status", kOmplStatusCrash));
    return b.run;
  }
  const Json& r = line["result"];
  const bool solved = r.contains("solved") && r["solved"].is_boolean() && r["solved"].get<bool>();
  b.add(OmplValue::boolean("solved", solved));
  b.add(OmplValue::enumeration("status", solved ? kOmplStatusExactSolution : kOmplStatusTimeout));
  if (solved && r.contains("cost") && r["cost"].is_number()) {
    b.add(OmplValue::real("best cost", r["cost"].get<double>()));
    b.add(OmplValue::real("solution length", r["cost"].get<double>()));
  }
  if (r.contains("time_s") && r["time_s"].is_object())
    for (const auto& [key, v] : r["time_s"].items())
      if (v.is_number()) b.add(OmplValue::real(key == "total" ? "time" : key + " time", v.get<double>()));
  if (r.contains("counts") && r["counts"].is_object())
    for (const auto& [key, v] : r["counts"].items()) b.add(number_value(key + " count", v));
  for (const auto& [key, v] : r.items()) {
    if (key == "solved" || key == "cost") continue;
    if (v.is_string())
      planner.offer(key, v.get<std::string>());
    else if (v.is_number())
      b.add(number_value(key, v));
  }
  return b.run;
}

// A property typed INTEGER in one run and REAL (or BOOLEAN) in another is
// REAL in all: every such text reads as a real.
void unify_types(OmplPlanner& planner) {
  std::map<std::string, std::set<OmplType>> types;
  for (const OmplRun& run : planner.runs)
    for (const OmplValue& v : run) types[v.name].insert(v.type);
  for (OmplRun& run : planner.runs)
    for (OmplValue& v : run)
      if (types[v.name].size() > 1) v.type = OmplType::kReal;
}

// "--time-limit S" of a job's argv, or 0.
double time_limit_of(const Json& job) {
  if (!job.contains("argv") || !job["argv"].is_array()) return 0.0;
  const Json& argv = job["argv"];
  for (std::size_t i = 0; i + 1 < argv.size(); ++i)
    if (argv[i] == "--time-limit" && argv[i + 1].is_string()) {
      try {
        return std::max(0.0, std::stod(argv[i + 1].get<std::string>()));
      } catch (const std::exception&) {
        return 0.0;
      }
    }
  return 0.0;
}

std::string host_of(const Json& header) {
  if (!header.contains("machine") || !header["machine"].is_object()) return "UNKNOWN";
  for (const char* key : {"host", "hostname", "node"})
    if (header["machine"].contains(key) && header["machine"][key].is_string())
      return ompl_log_token(header["machine"][key].get<std::string>());
  return "UNKNOWN";
}

std::vector<std::string> write_ompl_logs(const std::string& dir, const Json& merged_header,
                                         const std::map<std::uint64_t, Job>& jobs) {
  std::vector<LogExperiment> experiments;
  std::map<std::string, std::size_t> by_name;
  for (const auto& [index, job] : jobs) {
    const Json& log = job.line["job"]["log"];
    const std::string name = log["experiment"].get<std::string>();
    const auto [it, inserted] = by_name.emplace(name, experiments.size());
    if (inserted) experiments.push_back({name, {}, {}, 0.0, 0.0});
    LogExperiment& e = experiments[it->second];
    const std::string planner = log["planner"].get<std::string>();
    const auto [pit, pinserted] = e.planner_index.emplace(planner, e.planners.size());
    if (pinserted) {
      e.planners.emplace_back();
      e.planners.back().planner.name = planner;
    }
    LogPlanner& p = e.planners[pit->second];
    p.planner.runs.push_back(run_of(job.line, p));
    e.total_s += job.line["wall_s"].get<double>();
    e.time_limit_s = std::max(e.time_limit_s, time_limit_of(job.line["job"]));
  }

  // What every log shares: hosts, the earliest start, the study's identity.
  std::set<std::string> hosts, machines;
  std::string started;
  std::string setup = "nncd study, mode " + merged_header["mode"].get<std::string>() + ", manifest " +
                      merged_header["manifest"].get<std::string>() + ", " +
                      std::to_string(merged_header["jobs_total"].get<std::uint64_t>()) + " jobs, " +
                      std::to_string(merged_header["jobs_missing"].get<std::uint64_t>()) + " missing\n";
  for (const Json& h : merged_header["merged_from"]) {
    hosts.insert(host_of(h));
    if (h.contains("machine")) machines.insert(h["machine"].dump(-1, ' ', false, Json::error_handler_t::replace));
    if (h.contains("started") && h["started"].is_string()) {
      const std::string s = h["started"].get<std::string>();
      if (started.empty() || s < started) started = s;
    }
    setup += "shard " + h.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
  }
  std::string cpu;
  for (const std::string& m : machines) cpu += m + "\n";
  for (char& c : started)
    if (c == '\n' || c == '\r') c = ' ';

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--ompl-log " + dir + ": cannot create the directory: " + ec.message());
  std::map<std::string, std::string> files;  // file name -> the experiment that took it
  std::vector<std::string> written;
  for (LogExperiment& le : experiments) {
    OmplExperiment e;
    e.version = "1.5.2";
    e.name = ompl_log_token(le.name);
    const auto [fit, free] = files.emplace(e.name, le.name);
    if (!free)
      throw InputError("--ompl-log: experiments '" + fit->second + "' and '" + le.name + "' both map to " + e.name +
                       ".log; give them names that differ in [A-Za-z0-9_.-]");
    e.host = hosts.size() == 1 ? *hosts.begin() : "MULTIPLE";
    e.date = started;
    e.setup = setup;
    e.cpu_info = cpu;
    e.time_limit_s = le.time_limit_s;
    e.total_s = le.total_s;
    for (LogPlanner& lp : le.planners) {
      for (const auto& [key, value] : lp.common)
        if (value.second) {
          std::string clean = value.first;
          for (char& c : clean)
            if (c == '\n' || c == '\r') c = ' ';
          lp.planner.common[property_name(key)] = clean;
        }
      for (char& c : lp.planner.name)
        if (c == '\n' || c == '\r') c = ' ';
      if (lp.planner.name.empty()) lp.planner.name = "NO_NAME";
      unify_types(lp.planner);
      e.run_count = std::max<std::uint64_t>(e.run_count, lp.planner.runs.size());
      e.planners.push_back(std::move(lp.planner));
    }
    const std::string path = (std::filesystem::path(dir) / (e.name + ".log")).string();
    std::ofstream out(path, std::ios::binary);
    if (!out) throw InputError("--ompl-log: cannot write " + path);
    write_ompl_benchmark_log(out, e);
    out.close();
    if (!out) throw InputError("--ompl-log: cannot write " + path);
    written.push_back(path);
  }
  return written;
}

// --- Google Benchmark JSON --------------------------------------------------
// The jobs as Google Benchmark's --benchmark_out JSON, so that what reads
// bench's output (its compare.py, tools/bench_ratios.py) reads the study too.
// One run per job: run_name is the job id without its seed (the point), and
// the seeds of a point are its repetitions; family_index numbers the
// experiments, per_family_instance_index the points of one; real_time and
// cpu_time are the planner's total seconds (time_unit "s"); every time_s
// entry is a counter "<key>_s", every count "n_<key>", and the result's
// other numbers (chi, cost where solved, vertices, edges, margin, ...) keep
// their keys, solved as 0/1. An error job is a run with error_occurred.

std::string point_of(const std::string& id) {
  const std::size_t slash = id.rfind("/seed=");
  return slash == std::string::npos ? id : id.substr(0, slash);
}

Json gbench_run(const Json& line, std::size_t family, std::size_t instance, std::size_t repetitions,
                std::size_t repetition) {
  const std::string id = line["job"]["id"].get<std::string>();
  Json run;
  run["name"] = point_of(id);
  run["family_index"] = family;
  run["per_family_instance_index"] = instance;
  run["run_name"] = point_of(id);
  run["run_type"] = "iteration";
  run["repetitions"] = repetitions;
  run["repetition_index"] = repetition;
  run["threads"] = 1;
  run["iterations"] = 1;
  if (line.contains("error")) {
    run["error_occurred"] = true;
    run["error_message"] = line["error"];
    return run;
  }
  const Json& result = line["result"];
  const double total = result.contains("time_s") && result["time_s"].contains("total")
                           ? result["time_s"]["total"].get<double>()
                           : line["wall_s"].get<double>();
  run["real_time"] = total;
  run["cpu_time"] = total;
  run["time_unit"] = "s";
  for (const auto& [key, value] : result.items()) {
    if (key == "time_s" && value.is_object()) {
      for (const auto& [k, t] : value.items())
        if (t.is_number() && k != "total") run[bench_counter_name(RecordField::Group::kTime, k)] = t;
    } else if (key == "counts" && value.is_object()) {
      for (const auto& [k, c] : value.items())
        if (c.is_number()) run[bench_counter_name(RecordField::Group::kCount, k)] = c;
    } else if (value.is_boolean()) {
      run[key] = value.get<bool>() ? 1 : 0;
    } else if (value.is_number()) {
      run[key] = value;
    }
  }
  return run;
}

void write_gbench(const std::string& path, const Json& merged_header, const std::map<std::uint64_t, Job>& jobs) {
  std::map<std::string, std::size_t> family, instance, repetitions, seen;
  std::map<std::string, std::size_t> instances_of;  // points per experiment, so far
  for (const auto& [index, job] : jobs) {
    const std::string experiment = job.line["job"].value("experiment", std::string());
    const std::string point = point_of(job.id);
    family.emplace(experiment, family.size());
    if (instance.emplace(point, instances_of[experiment]).second) ++instances_of[experiment];
    ++repetitions[point];
  }
  Json benchmarks = Json::array();
  for (const auto& [index, job] : jobs) {
    const std::string point = point_of(job.id);
    benchmarks.push_back(gbench_run(job.line, family[job.line["job"].value("experiment", std::string())],
                                    instance[point], repetitions[point], seen[point]++));
  }
  const Json& first = merged_header["merged_from"].front();
  Json context;
  context["date"] = first.value("started", std::string());
  context["host_name"] = first.contains("machine") ? first["machine"].value("host", std::string()) : std::string();
  context["executable"] = "nncd plan (the study's jobs)";
  context["num_cpus"] = first.contains("machine") ? first["machine"].value("cores", 0) : 0;
  context["library_build_type"] = "release";
  context["nncd_study"] = Json{{"mode", merged_header["mode"]},
                               {"manifest", merged_header["manifest"]},
                               {"jobs_total", merged_header["jobs_total"]}};
  std::ofstream file(path, std::ios::binary);
  if (!file) throw InputError("--gbench " + path + ": cannot open for writing");
  file << Json{{"context", context}, {"benchmarks", benchmarks}}.dump(1) << '\n';
  file.close();
  if (!file) throw InputError("--gbench " + path + ": write failed");
}

// --- the command ---------------------------------------------------------

int run_merge(const MergeArgs& args, std::ostream& out) {
  const bool need_log = !args.ompl_log.empty();
  std::vector<Shard> shards;
  std::map<std::uint64_t, Job> jobs;
  std::map<std::string, const Job*> by_id;
  for (const std::string& path : args.shards) {
    auto [shard, shard_jobs] = read_shard(path, need_log);
    if (!shards.empty()) {
      const Shard& first = shards.front();
      check_agree(first, shard, "nncd_study", std::to_string(first.version), std::to_string(shard.version));
      check_agree(first, shard, "mode", quote(first.mode), quote(shard.mode));
      check_agree(first, shard, "manifest", quote(first.manifest), quote(shard.manifest));
      check_agree(first, shard, "jobs_total", std::to_string(first.jobs_total), std::to_string(shard.jobs_total));
      check_agree(first, shard, "shard.count", std::to_string(first.count), std::to_string(shard.count));
      for (const Shard& s : shards)
        if (s.index == shard.index)
          throw InputError(path + ": shard index " + std::to_string(shard.index) + " is also the index of " + s.file +
                           " (each shard once)");
    }
    for (Job& job : shard_jobs) {
      const auto it = jobs.find(job.index);
      if (it != jobs.end()) {
        if (nlohmann::json(it->second.line) != nlohmann::json(job.line))
          fail(job.where, "job " + std::to_string(job.index) + " (" + job.id + ") differs from the same job at " +
                              it->second.where.str() + "; expected identical repeats");
        continue;
      }
      const auto [id_it, fresh] = by_id.emplace(job.id, nullptr);
      if (!fresh)
        fail(job.where, "job id '" + job.id + "' has index " + std::to_string(job.index) + " but index " +
                            std::to_string(id_it->second->index) + " at " + id_it->second->where.str());
      const std::uint64_t index = job.index;
      id_it->second = &jobs.emplace(index, std::move(job)).first->second;
    }
    shards.push_back(std::move(shard));
  }
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.index < b.index; });

  const std::uint64_t total = shards.front().jobs_total;
  const std::uint64_t missing = total - jobs.size();
  if (missing > 0 && !args.allow_partial) {
    std::string first;
    std::uint64_t listed = 0;
    for (std::uint64_t k = 0; k < total && listed < 5; ++k)
      if (!jobs.count(k)) first += (listed++ ? ", " : "") + std::to_string(k);
    std::string absent;
    for (std::uint64_t i = 0, s = 0; i < shards.front().count; ++i) {
      while (s < shards.size() && shards[s].index < i) ++s;
      if (s == shards.size() || shards[s].index != i) absent += (absent.empty() ? "" : ", ") + std::to_string(i);
      if (absent.size() > 40) {
        absent += ", ...";
        break;
      }
    }
    throw InputError(
        std::to_string(missing) + " of " + std::to_string(total) + " jobs missing (indices " + first +
        (missing > listed ? ", ..." : "") + ")" +
        (absent.empty() ? "" : "; shards not given: " + absent + " of " + std::to_string(shards.front().count)) +
        "; pass --allow-partial to merge what there is");
  }

  Json header;
  header["nncd_study"] = shards.front().version;
  header["mode"] = shards.front().mode;
  header["manifest"] = shards.front().manifest;
  header["jobs_total"] = total;
  header["shard"] = Json{{"index", 0}, {"count", 1}};
  header["jobs_missing"] = missing;
  Json from = Json::array();
  for (const Shard& s : shards) {
    if (s.header.contains("merged_from"))
      for (const Json& h : s.header["merged_from"]) from.push_back(h);
    else
      from.push_back(s.header);
  }
  header["merged_from"] = std::move(from);

  std::string text = header.dump() + "\n";
  for (const auto& [index, job] : jobs) text += job.line.dump() + "\n";
  std::vector<std::string> logs;
  if (need_log) logs = write_ompl_logs(args.ompl_log, header, jobs);
  if (!args.gbench.empty()) write_gbench(args.gbench, header, jobs);
  {
    std::ofstream file(args.out, std::ios::binary);
    if (!file) throw InputError("--out " + args.out + ": cannot open for writing");
    file << text;
    file.close();
    if (!file) throw InputError("--out " + args.out + ": write failed");
  }
  Json summary;
  summary["out"] = args.out;
  summary["jobs"] = jobs.size();
  summary["jobs_total"] = total;
  summary["jobs_missing"] = missing;
  summary["shards"] = shards.size();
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
