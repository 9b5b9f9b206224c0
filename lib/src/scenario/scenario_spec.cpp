// Scenario specs: "name[:key=value(,key=value)*]" -> Problem. The parser
// checks names, keys and the syntax of values; the builders check ranges, so
// that make_hypercube() and friends reject bad parameters the same way.

#include <charconv>
#include <climits>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd {
namespace {

enum class Kind { kInt, kReal, kSeed };

struct Key {
  std::string_view name;
  Kind kind;
  std::string accepted;  // the range, for messages and help
  std::string fallback;  // the default, for help
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The values given for one spec, by key, already checked to parse as their kind.
class Values {
 public:
  explicit Values(std::map<std::string, std::string, std::less<>> raw) : raw_(std::move(raw)) {}

  int get_int(std::string_view key, int fallback) const {
    const auto it = raw_.find(key);
    if (it == raw_.end()) return fallback;
    long long v = 0;
    parse_int(it->second, v);
    return static_cast<int>(v);
  }
  double get_real(std::string_view key, double fallback) const {
    const auto it = raw_.find(key);
    if (it == raw_.end()) return fallback;
    double v = 0;
    parse_real(it->second, v);
    return v;
  }
  std::uint64_t get_seed(std::string_view key, std::uint64_t fallback) const {
    const auto it = raw_.find(key);
    if (it == raw_.end()) return fallback;
    std::uint64_t v = 0;
    parse_seed(it->second, v);
    return v;
  }

  static std::errc parse_int(std::string_view text, long long& out) {
    const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
    if (r.ec == std::errc() && r.ptr != text.data() + text.size()) return std::errc::invalid_argument;
    if (r.ec == std::errc() && (out < INT_MIN || out > INT_MAX)) return std::errc::result_out_of_range;
    return r.ec;
  }
  static std::errc parse_real(std::string_view text, double& out) {
    const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
    if (r.ec == std::errc() && r.ptr != text.data() + text.size()) return std::errc::invalid_argument;
    return r.ec;
  }
  static std::errc parse_seed(std::string_view text, std::uint64_t& out) {
    const auto r = std::from_chars(text.data(), text.data() + text.size(), out);
    if (r.ec == std::errc() && r.ptr != text.data() + text.size()) return std::errc::invalid_argument;
    return r.ec;
  }

 private:
  std::map<std::string, std::string, std::less<>> raw_;
};

struct Entry {
  std::string_view name;
  std::string_view summary;
  std::vector<Key> keys;
  Problem (*build)(const Values&);
};

std::string int_range(int lo, int hi) { return std::to_string(lo) + ".." + std::to_string(hi); }
// Appended, not "[" + ...: GCC 12's -Wrestrict misfires on the sum.
std::string closed_range(double lo, double hi) {
  return std::string("[").append(format_number(lo)).append(", ").append(format_number(hi)).append("]");
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = [] {
    const HypercubeParams h;
    const Grid3dParams g;
    const RandomPolygonsParams p;
    const CubiclesParams c;
    return std::vector<Entry>{
        {"hypercube",
         "point robot in [0,1]^d from (0,...,0) to (1,...,1) around a centred cube obstacle of measure mu (R<d>); "
         "CD is O(d)",
         {{"d", Kind::kInt, int_range(1, HypercubeParams::kMaxDimension), std::to_string(h.d)},
          {"mu", Kind::kReal, "[0, 1)", format_number(h.mu)}},
         [](const Values& v) {
           HypercubeParams q;
           q.d = v.get_int("d", q.d);
           q.mu = v.get_real("mu", q.mu);
           return make_hypercube(q);
         }},
        {"grid3d",
         "two box robots (SE3^2) exchanging opposite corners of a cells^3 lattice of cubes",
         {{"cells", Kind::kInt, int_range(1, Grid3dParams::kMaxCells), std::to_string(g.cells)},
          {"jitter", Kind::kReal, "[0, " + format_number(Grid3dParams::kMaxJitter) + "]", format_number(g.jitter)},
          {"seed", Kind::kSeed, "0..2^64-1", std::to_string(g.seed)}},
         [](const Values& v) {
           Grid3dParams q;
           q.cells = v.get_int("cells", q.cells);
           q.jitter = v.get_real("jitter", q.jitter);
           q.seed = v.get_seed("seed", q.seed);
           return make_grid3d(q);
         }},
        {"random_polygons",
         "planar robots (SE2^k) swapping places on a ring among random convex polygons added one by one "
         "(polygons=j is a prefix of polygons=j+1)",
         {{"polygons", Kind::kInt, int_range(0, RandomPolygonsParams::kMaxPolygons), std::to_string(p.polygons)},
          {"robots", Kind::kInt, int_range(1, RandomPolygonsParams::kMaxRobots), std::to_string(p.robots)},
          {"seed", Kind::kSeed, "0..2^64-1", std::to_string(p.seed)}},
         [](const Values& v) {
           RandomPolygonsParams q;
           q.polygons = v.get_int("polygons", q.polygons);
           q.robots = v.get_int("robots", q.robots);
           q.seed = v.get_seed("seed", q.seed);
           return make_random_polygons(q);
         }},
        {"cubicles",
         "office floor of walls, partitions and desks (furniture=0: walls and doorways only); L-shaped robots "
         "(SE3^l), each crossing its own section (sections=1: bounded by it, the paper's set-up; sections=0: by "
         "the floor); scale: units per metre (25: OMPL.app's cubicles scale)",
         {{"furniture", Kind::kInt, int_range(0, 1), c.furniture ? "1" : "0"},
          {"robots", Kind::kInt, int_range(1, CubiclesParams::kMaxRobots), std::to_string(c.robots)},
          {"scale", Kind::kReal, closed_range(CubiclesParams::kMinScale, CubiclesParams::kMaxScale),
           format_number(c.scale)},
          {"sections", Kind::kInt, int_range(0, 1), c.sections ? "1" : "0"}},
         [](const Values& v) {
           CubiclesParams q;
           const int furniture = v.get_int("furniture", q.furniture ? 1 : 0);
           if (furniture != 0 && furniture != 1)
             throw InputError("cubicles: furniture=" + std::to_string(furniture) + " is out of range; accepted: 0..1");
           q.furniture = furniture == 1;
           const int sections = v.get_int("sections", q.sections ? 1 : 0);
           if (sections != 0 && sections != 1)
             throw InputError("cubicles: sections=" + std::to_string(sections) + " is out of range; accepted: 0..1");
           q.sections = sections == 1;
           q.robots = v.get_int("robots", q.robots);
           q.scale = v.get_real("scale", q.scale);
           return make_cubicles(q);
         }},
    };
  }();
  return table;
}

std::string joined_names() {
  std::string out;
  for (const Entry& e : entries()) out.append(out.empty() ? "" : ", ").append(e.name);
  return out;
}

std::string joined_keys(const Entry& e) {
  std::string out;
  for (const Key& k : e.keys) out.append(out.empty() ? "" : ", ").append(k.name);
  return out;
}

[[noreturn]] void fail(std::string_view spec, const std::string& what) {
  throw InputError("scenario '" + std::string(spec) + "': " + what);
}

void check_value(std::string_view spec, const Entry& e, const Key& key, std::string_view value) {
  const std::string item = std::string(key.name) + "=" + std::string(value);
  std::errc ec{};
  const char* expected = "";
  switch (key.kind) {
    case Kind::kInt: {
      long long v;
      ec = Values::parse_int(value, v);
      expected = "an integer";
      break;
    }
    case Kind::kReal: {
      double v;
      ec = Values::parse_real(value, v);
      expected = "a number";
      break;
    }
    case Kind::kSeed: {
      std::uint64_t v;
      ec = Values::parse_seed(value, v);
      expected = "a non-negative integer";
      break;
    }
  }
  if (ec == std::errc::result_out_of_range)
    fail(spec, std::string(e.name) + ": " + item + " is out of range; accepted: " + key.accepted);
  if (ec != std::errc())
    fail(spec, std::string(e.name) + ": " + item + " is not " + expected + "; accepted: " + key.accepted);
}

}  // namespace

Problem make_scenario(std::string_view spec) {
  const std::string_view text = trim(spec);
  const std::size_t colon = text.find(':');
  const std::string_view name = trim(text.substr(0, colon));
  const Entry* entry = nullptr;
  for (const Entry& e : entries())
    if (e.name == name) entry = &e;
  if (entry == nullptr)
    fail(spec, (name.empty() ? std::string("no scenario name") : "unknown scenario '" + std::string(name) + "'") +
                   "; accepted: " + joined_names());

  std::map<std::string, std::string, std::less<>> raw;
  if (colon != std::string_view::npos) {
    std::string_view rest = text.substr(colon + 1);
    if (trim(rest).empty())
      fail(spec, std::string(entry->name) + ": expected key=value after ':'; keys: " + joined_keys(*entry));
    while (true) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = trim(rest.substr(0, comma));
      const std::size_t eq = item.find('=');
      const std::string_view key = trim(item.substr(0, eq));
      if (item.empty())
        fail(spec, std::string(entry->name) + ": empty item; expected key=value, keys: " + joined_keys(*entry));
      const Key* k = nullptr;
      for (const Key& candidate : entry->keys)
        if (candidate.name == key) k = &candidate;
      if (k == nullptr)
        fail(spec, std::string(entry->name) + ": unknown key '" + std::string(key) + "'; keys: " + joined_keys(*entry));
      if (eq == std::string_view::npos || trim(item.substr(eq + 1)).empty())
        fail(spec, std::string(entry->name) + ": key '" + std::string(key) + "' has no value; expected " +
                       std::string(key) + "=<" + k->accepted + ">");
      const std::string_view value = trim(item.substr(eq + 1));
      if (raw.count(key) != 0) fail(spec, std::string(entry->name) + ": duplicate key '" + std::string(key) + "'");
      check_value(spec, *entry, *k, value);
      raw.emplace(std::string(key), std::string(value));
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
  }
  try {
    return entry->build(Values(std::move(raw)));
  } catch (const InputError& e) {
    fail(spec, e.what());  // the builder's range message, with the spec in front
  }
}

std::vector<std::string> scenario_names() {
  std::vector<std::string> out;
  for (const Entry& e : entries()) out.emplace_back(e.name);
  return out;
}

std::string scenario_help() {
  std::string out;
  for (const Entry& e : entries()) {
    out.append(e.name).append(": ").append(e.summary);
    if (!e.keys.empty()) {
      out.append("; keys:");
      for (const Key& k : e.keys)
        out.append(" ").append(k.name).append("=").append(k.accepted).append(" (").append(k.fallback).append(")");
    }
    out.append("\n");
  }
  return out;
}

std::vector<ComponentInfo> scenario_infos() {
  std::vector<ComponentInfo> out;
  for (const Entry& e : entries()) {
    ComponentInfo info{std::string(e.name), std::string(e.summary), {"scenario"}, {}};
    for (const Key& k : e.keys) {
      OptionSpec o;
      o.key = k.name;
      o.type = k.kind == Kind::kReal ? OptionSpec::Type::kReal : OptionSpec::Type::kInt;
      o.summary = "accepted: " + k.accepted;
      o.default_value = k.fallback;
      info.options.push_back(std::move(o));
    }
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace nncd
