// A merged study as OMPL benchmark logs (ompl_log_export.hpp).
#include "ompl_log_export.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "nncd/core/error.hpp"

namespace nncd::cli {
namespace {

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

}  // namespace

std::vector<OmplStudyLog> ompl_study_logs(const Json& merged_header, const StudyJobs& jobs) {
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

  std::vector<OmplStudyLog> logs;
  for (LogExperiment& le : experiments) {
    OmplExperiment e;
    e.version = "1.5.2";
    e.name = ompl_log_token(le.name);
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
    logs.push_back({le.name, std::move(e)});
  }
  return logs;
}

std::vector<std::string> write_ompl_study_logs(const std::string& dir, const std::vector<OmplStudyLog>& logs) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--ompl-log " + dir + ": cannot create the directory: " + ec.message());
  std::map<std::string, std::string> files;  // file name -> the experiment that took it
  std::vector<std::string> written;
  for (const OmplStudyLog& study_log : logs) {
    const OmplExperiment& e = study_log.log;
    const auto [fit, free] = files.emplace(e.name, study_log.experiment);
    if (!free)
      throw InputError("--ompl-log: experiments '" + fit->second + "' and '" + study_log.experiment + "' both map to " +
                       e.name + ".log; give them names that differ in [A-Za-z0-9_.-]");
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

}  // namespace nncd::cli
