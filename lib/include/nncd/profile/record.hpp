#pragma once
// The run record: one table of the Profile's numbers (name, group, unit,
// meaning), from which every writer takes its keys (docs/DESIGN.md, "The
// run record"): `nncd plan`'s JSON and OmplProfile::to_json() (through
// write_profile), bench's Chi/ counters (bench_counter_name), and `nncd
// merge`'s OMPL logs and Google Benchmark JSON, which map the JSON keys back
// by the same rule. A new number is one row here.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "nncd/profile/profile.hpp"

namespace nncd {

struct RecordField {
  /// Where the number goes: time_s.<name>, counts.<name>, or <name> itself.
  enum class Group { kTime, kCount, kTop };
  Group group;
  std::string_view name;
  std::string_view unit;  // "s", "calls", "evaluations", "ratio", "ns"
  std::string_view summary;
  double (*value)(const Profile&);
};

/// Every number of the record, in the order writers emit them.
const std::vector<RecordField>& record_fields();

/// "time_s", "counts" or "" (top level).
std::string_view group_key(RecordField::Group group);

/// A field's name as a bench counter and `nncd merge --gbench` counter:
/// "<name>_s" for times, "n_<name>" for counts (dist_evals keeps its name),
/// the name itself at the top level.
std::string bench_counter_name(RecordField::Group group, std::string_view name);
inline std::string bench_counter_name(const RecordField& f) { return bench_counter_name(f.group, f.name); }

/// Writes time_s {...}, counts {...}, chi, clock_overhead_ns and (when
/// set) timing_notes of `p` into `out`, in record order.
void write_profile(const Profile& p, nlohmann::ordered_json& out);

/// Every field of `p` as bench counters: counters[bench_counter_name(f)] =
/// value (Counters: benchmark::State::counters or any string-keyed map of
/// something a double converts to).
template <class Counters>
void write_bench_counters(const Profile& p, Counters& counters) {
  for (const RecordField& f : record_fields()) counters[bench_counter_name(f)] = f.value(p);
}

}  // namespace nncd
