// Reading, checking and merging study shard files (study_shards.hpp).
#include "study_shards.hpp"

#include <algorithm>
#include <fstream>
#include <optional>

#include "nncd/core/error.hpp"

namespace nncd::cli {
namespace {

[[noreturn]] void fail(const InputLine& where, const std::string& message) {
  throw InputError(where.str() + ": " + message);
}

// A value as a short quote for an error message.
std::string quote(const Json& value) {
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

const Json& member(const Json& object, const std::string& key, const InputLine& where, const std::string& what) {
  const auto it = object.find(key);
  if (it == object.end()) fail(where, what + ": missing key \"" + key + "\"");
  return *it;
}

std::uint64_t need_count(const Json& object, const std::string& key, const InputLine& where, const std::string& what) {
  const Json& v = member(object, key, where, what);
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(v.get<std::int64_t>());
  fail(where, what + ": \"" + key + "\": expected a non-negative integer, got " + quote(v));
}

const std::string& need_string(const Json& object, const std::string& key, const InputLine& where,
                               const std::string& what) {
  const Json& v = member(object, key, where, what);
  if (!v.is_string()) fail(where, what + ": \"" + key + "\": expected a string, got " + quote(v));
  return v.get_ref<const std::string&>();
}

const Json& need_object(const Json& object, const std::string& key, const InputLine& where, const std::string& what) {
  const Json& v = member(object, key, where, what);
  if (!v.is_object()) fail(where, what + ": \"" + key + "\": expected an object, got " + quote(v));
  return v;
}

StudyShard parse_header(const Json& header, const InputLine& where) {
  const std::string what = "header";
  StudyShard s;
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

void check_agree(const StudyShard& first, const StudyShard& other, const std::string& key, const std::string& a,
                 const std::string& b) {
  if (a != b)
    throw InputError(other.file + ": header \"" + key + "\" is " + b + " but " + first.file + " has " + a +
                     ": shards of different studies cannot be merged");
}

}  // namespace

StudyJob parse_job(Json line, const InputLine& where, std::uint64_t jobs_total, bool need_log) {
  StudyJob job;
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
std::pair<StudyShard, std::vector<StudyJob>> read_shard(const std::string& path, bool need_log) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the shard file");
  std::optional<StudyShard> shard;
  std::vector<StudyJob> jobs;
  std::string text;
  std::size_t number = 0, blank_since = 0;  // blank_since: the first of the current run of blank lines
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const InputLine where{path, number};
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

MergedStudy merge_shards(const std::vector<std::string>& paths, bool need_log, bool allow_partial) {
  if (paths.empty()) throw InputError("no shard files to merge");
  std::vector<StudyShard> shards;
  MergedStudy study;
  StudyJobs& jobs = study.jobs;
  std::map<std::string, const StudyJob*> by_id;
  for (const std::string& path : paths) {
    auto [shard, shard_jobs] = read_shard(path, need_log);
    if (!shards.empty()) {
      const StudyShard& first = shards.front();
      check_agree(first, shard, "nncd_study", std::to_string(first.version), std::to_string(shard.version));
      check_agree(first, shard, "mode", quote(first.mode), quote(shard.mode));
      check_agree(first, shard, "manifest", quote(first.manifest), quote(shard.manifest));
      check_agree(first, shard, "jobs_total", std::to_string(first.jobs_total), std::to_string(shard.jobs_total));
      check_agree(first, shard, "shard.count", std::to_string(first.count), std::to_string(shard.count));
      for (const StudyShard& s : shards)
        if (s.index == shard.index)
          throw InputError(path + ": shard index " + std::to_string(shard.index) + " is also the index of " + s.file +
                           " (each shard once)");
    }
    for (StudyJob& job : shard_jobs) {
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
  std::sort(shards.begin(), shards.end(), [](const StudyShard& a, const StudyShard& b) { return a.index < b.index; });

  const std::uint64_t total = shards.front().jobs_total;
  const std::uint64_t missing = total - jobs.size();
  if (missing > 0 && !allow_partial) {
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

  Json& header = study.header;
  header["nncd_study"] = shards.front().version;
  header["mode"] = shards.front().mode;
  header["manifest"] = shards.front().manifest;
  header["jobs_total"] = total;
  header["shard"] = Json{{"index", 0}, {"count", 1}};
  header["jobs_missing"] = missing;
  Json from = Json::array();
  for (const StudyShard& s : shards) {
    if (s.header.contains("merged_from"))
      for (const Json& h : s.header["merged_from"]) from.push_back(h);
    else
      from.push_back(s.header);
  }
  header["merged_from"] = std::move(from);
  study.shards = shards.size();
  return study;
}

std::string merged_text(const MergedStudy& study) {
  std::string text = study.header.dump() + "\n";
  for (const auto& [index, job] : study.jobs) text += job.line.dump() + "\n";
  return text;
}

}  // namespace nncd::cli
