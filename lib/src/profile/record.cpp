// The run record's field table (profile/record.hpp).
#include "nncd/profile/record.hpp"

namespace nncd {
namespace {

using G = RecordField::Group;

double time_of(const Profile& p, Primitive q) { return p.time(q); }
double count_of(const Profile& p, Primitive q) { return static_cast<double>(p.count(q)); }

}  // namespace

const std::vector<RecordField>& record_fields() {
  static const std::vector<RecordField> fields = {
      {G::kTime, "nn", "s", "nearest queries and index upkeep (build, insert, remove)",
       [](const Profile& p) { return time_of(p, Primitive::kNearest); }},
      {G::kTime, "knn", "s", "k-nearest queries", [](const Profile& p) { return time_of(p, Primitive::kKNearest); }},
      {G::kTime, "rnn", "s", "radius queries", [](const Profile& p) { return time_of(p, Primitive::kRNearest); }},
      {G::kTime, "ap", "s", "all-pairs queries", [](const Profile& p) { return time_of(p, Primitive::kAllPairs); }},
      {G::kTime, "nn_total", "s", "T_NN: nn + knn + rnn + ap", [](const Profile& p) { return p.nn_seconds(); }},
      {G::kTime, "cd", "s", "T_CD: every CD call, inside LP or not",
       [](const Profile& p) { return time_of(p, Primitive::kCd); }},
      {G::kTime, "lp", "s", "every LP call, its CD calls included",
       [](const Profile& p) { return time_of(p, Primitive::kLp); }},
      {G::kTime, "cd_in_lp", "s", "the CD calls inside LP (a part of cd)",
       [](const Profile& p) { return time_of(p, Primitive::kCdInLp); }},
      {G::kTime, "graph", "s", "graph search", [](const Profile& p) { return time_of(p, Primitive::kGraph); }},
      {G::kTime, "other", "s", "what the primitives do not account for",
       [](const Profile& p) { return p.other_seconds(); }},
      {G::kTime, "total", "s", "the whole run", [](const Profile& p) { return p.total_seconds; }},
      {G::kCount, "nn", "calls", "nearest queries (upkeep is counted in nn_upkeep)",
       [](const Profile& p) { return count_of(p, Primitive::kNearest); }},
      {G::kCount, "knn", "calls", "k-nearest queries",
       [](const Profile& p) { return count_of(p, Primitive::kKNearest); }},
      {G::kCount, "rnn", "calls", "radius queries", [](const Profile& p) { return count_of(p, Primitive::kRNearest); }},
      {G::kCount, "ap", "calls", "all-pairs queries",
       [](const Profile& p) { return count_of(p, Primitive::kAllPairs); }},
      {G::kCount, "nn_upkeep", "calls", "index build, insert and remove calls",
       [](const Profile& p) { return static_cast<double>(p.nn_upkeep); }},
      {G::kCount, "cd", "calls", "CD calls, inside LP or not",
       [](const Profile& p) { return count_of(p, Primitive::kCd); }},
      {G::kCount, "lp", "calls", "LP calls", [](const Profile& p) { return count_of(p, Primitive::kLp); }},
      {G::kCount, "lp_a", "calls", "LP calls labelled A (RRT*'s extension)",
       [](const Profile& p) { return static_cast<double>(p.lp_a); }},
      {G::kCount, "lp_b", "calls", "LP calls labelled B (RRT*'s rewiring)",
       [](const Profile& p) { return static_cast<double>(p.lp_b); }},
      {G::kCount, "cd_in_lp", "calls", "CD calls inside LP",
       [](const Profile& p) { return count_of(p, Primitive::kCdInLp); }},
      {G::kCount, "dist_evals", "evaluations", "distance evaluations in NN queries and upkeep",
       [](const Profile& p) { return static_cast<double>(p.dist_evals); }},
      {G::kTop, "chi", "ratio", "T_NN / T_CD (0 when nothing was checked)", [](const Profile& p) { return p.chi(); }},
      {G::kTop, "clock_overhead_ns", "ns", "the calibrated cost of one clock read, taken off every timed call",
       [](const Profile& p) { return p.clock_overhead_ns; }},
  };
  return fields;
}

std::string_view group_key(RecordField::Group group) {
  switch (group) {
    case G::kTime:
      return "time_s";
    case G::kCount:
      return "counts";
    case G::kTop:
      return "";
  }
  return "";
}

std::string bench_counter_name(RecordField::Group group, std::string_view name) {
  switch (group) {
    case G::kTime:
      return std::string(name) + "_s";
    case G::kCount:
      return name == "dist_evals" ? std::string(name) : "n_" + std::string(name);
    case G::kTop:
      return std::string(name);
  }
  return std::string(name);
}

void write_profile(const Profile& p, nlohmann::ordered_json& out) {
  for (const RecordField& f : record_fields()) {
    const double v = f.value(p);
    nlohmann::ordered_json& slot =
        f.group == G::kTop ? out[std::string(f.name)] : out[std::string(group_key(f.group))][std::string(f.name)];
    if (f.group == G::kCount)
      slot = static_cast<std::uint64_t>(v);  // counts are integers in the JSON
    else
      slot = v;
  }
  std::string notes = p.timing_notes;
  while (!notes.empty() && notes.back() == '\n') notes.pop_back();
  if (!notes.empty()) out["timing_notes"] = notes;
}

}  // namespace nncd
