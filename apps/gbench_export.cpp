// A merged study as Google Benchmark JSON (gbench_export.hpp).
#include "gbench_export.hpp"

#include <fstream>
#include <map>

#include "nncd/core/error.hpp"
#include "nncd/profile/record.hpp"

namespace nncd::cli {
namespace {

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

}  // namespace

Json gbench_json(const Json& merged_header, const StudyJobs& jobs) {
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
  return Json{{"context", context}, {"benchmarks", benchmarks}};
}

void write_gbench(const std::string& path, const Json& merged_header, const StudyJobs& jobs) {
  const Json document = gbench_json(merged_header, jobs);
  std::ofstream file(path, std::ios::binary);
  if (!file) throw InputError("--gbench " + path + ": cannot open for writing");
  file << document.dump(1) << '\n';
  file.close();
  if (!file) throw InputError("--gbench " + path + ": write failed");
}

}  // namespace nncd::cli
