#pragma once
// What the scenario-driven families (CD/LP in bench_cd.cpp, Chi in
// bench_chi.cpp) share: naming a problem by spec (the user's own OMPL.app
// problem files too, from NNCD_BENCH_PROBLEMS), and registering a benchmark
// whose failure is reported as a skipped run, not a crash.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "nncd/scenario/omplapp_problem.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd::bench {

/// The user's own OMPL.app problem files, run by the mesh families besides
/// data/problems/*.cfg: every .cfg file named in NNCD_BENCH_PROBLEMS, a
/// ':'-separated list of files and folders (a folder: its .cfg files, e.g.
/// OMPL.app's resources/3D), each as cfg:<its file name without .cfg>.
/// What cannot be run (no such path, a name data/problems has too, two
/// files of one name) is an error naming it, which each family registers as
/// a benchmark failing with it (add_user_problem_errors).
struct UserProblems {
  std::map<std::string, std::string> paths;  // name -> file
  std::vector<std::string> errors;
};

inline const UserProblems& user_problems() {
  static const UserProblems all = [] {
    namespace fs = std::filesystem;
    UserProblems out;
    const char* list = std::getenv("NNCD_BENCH_PROBLEMS");
    if (!list) return out;
    auto add = [&](const fs::path& file) {
      const std::string name = file.stem().string();
      if (fs::exists(fs::path(NNCD_DATA_DIR) / "problems" / (name + ".cfg"))) {
        out.errors.push_back("NNCD_BENCH_PROBLEMS: " + file.string() + " has the name of data/problems/" + name +
                             ".cfg; rename it");
      } else if (auto [it, inserted] = out.paths.emplace(name, file.string()); !inserted) {
        out.errors.push_back("NNCD_BENCH_PROBLEMS: " + file.string() + " and " + it->second +
                             " have one name; rename one");
      }
    };
    std::stringstream entries(list);
    for (std::string entry; std::getline(entries, entry, ':');) {
      if (entry.empty()) continue;
      std::error_code error;
      if (fs::is_directory(entry, error)) {
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(entry, error))
          if (e.path().extension() == ".cfg") files.push_back(e.path());
        std::sort(files.begin(), files.end());
        if (files.empty()) out.errors.push_back("NNCD_BENCH_PROBLEMS: no .cfg file in the folder " + entry);
        for (const fs::path& f : files) add(f);
      } else if (fs::is_regular_file(entry, error) && fs::path(entry).extension() == ".cfg") {
        add(entry);
      } else {
        out.errors.push_back("NNCD_BENCH_PROBLEMS: " + entry + " is neither a .cfg file nor a folder");
      }
    }
    return out;
  }();
  return all;
}

/// `specs`, then the cfg:<name> specs of the user's problems
/// (user_problems()), sorted.
inline std::vector<std::string> with_user_problems(std::vector<std::string> specs) {
  for (const auto& [name, path] : user_problems().paths) specs.push_back("cfg:" + name);
  return specs;
}

/// A scenario spec (scenario.hpp), or cfg:<name> for data/problems/<name>.cfg
/// or the user's problem of that name (user_problems()).
inline Problem load_problem(const std::string& spec) {
  if (spec.rfind("cfg:", 0) == 0) {
    const std::string name = spec.substr(4);
    const auto& user = user_problems().paths;
    if (auto it = user.find(name); it != user.end()) return load_omplapp_problem(it->second);
    return load_omplapp_problem(std::string(NNCD_DATA_DIR).append("/problems/").append(name).append(".cfg"));
  }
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

/// One benchmark per error of the user's problem list, failing with it,
/// named <family>/NNCD_BENCH_PROBLEMS/error:<i>.
inline void add_user_problem_errors(const std::string& family) {
  const std::vector<std::string>& errors = user_problems().errors;
  for (std::size_t i = 0; i < errors.size(); ++i)
    benchmark::RegisterBenchmark((family + "/NNCD_BENCH_PROBLEMS/error:" + std::to_string(i)).c_str(),
                                 [message = errors[i]](benchmark::State& state) {
                                   state.SkipWithError(message.c_str());
                                   for (auto _ : state) {
                                   }
                                 });
}

}  // namespace nncd::bench
