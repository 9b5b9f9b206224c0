#include "nncd/io/omplapp_cfg.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "nncd/core/error.hpp"

namespace nncd {
namespace {

std::string_view trim(std::string_view s) {
  constexpr std::string_view kSpace = " \t\r\n\f\v";
  const std::size_t first = s.find_first_not_of(kSpace);
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(kSpace) - first + 1);
}

char lower_char(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = lower_char(c);
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower_char(a[i]) != lower_char(b[i])) return false;
  return true;
}

// Untrusted text quoted in a message: short, one line, printable.
std::string quote(std::string_view s) {
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < 60; ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    out += (u < 0x20 || u == 0x7f) ? '?' : s[i];
  }
  if (s.size() > 60) out += "...";
  return out + "'";
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

[[noreturn]] void fail(const std::string& source, long long line, const std::string& what) {
  throw InputError(source + ":" + std::to_string(line) + ": " + what);
}

// Every [problem] key OMPL.app's readers know (BenchmarkOptions' declared
// options, plus ompl_app's control and objective keys).
constexpr std::string_view kKnownKeys[] = {
    "name",         "robot",        "world",           "objective",    "objective.threshold",
    "control",      "threshold",    "solution_length", "start.x",      "start.y",
    "start.z",      "start.theta",  "start.axis.x",    "start.axis.y", "start.axis.z",
    "goal.x",       "goal.y",       "goal.z",          "goal.theta",   "goal.axis.x",
    "goal.axis.y",  "goal.axis.z",  "volume.min.x",    "volume.min.y", "volume.min.z",
    "volume.max.x", "volume.max.y", "volume.max.z",
};

bool is_known(std::string_view key) {
  for (std::string_view k : kKnownKeys)
    if (k == key) return true;
  return false;
}

// Keys whose values must be finite numbers.
bool is_numeric(std::string_view key) {
  return key.starts_with("start.") || key.starts_with("goal.") || key.starts_with("volume.");
}

std::string expected_under(std::string_view prefix) {
  std::string out;
  for (std::string_view k : kKnownKeys)
    if (k.starts_with(prefix)) out += (out.empty() ? "" : ", ") + std::string(k);
  return out;
}

double parse_number(std::string_view text, bool& ok) {
  std::string_view t = text;
  if (t.size() > 1 && t.front() == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  ok = !t.empty() && ec == std::errc() && end == t.data() + t.size() && std::isfinite(value);
  return value;
}

class ProblemReader {
 public:
  ProblemReader(const CfgSection& section, const std::string& source) : section_(section), source_(source) {
    for (const CfgEntry& e : section.entries) {
      const bool known = is_known(e.key);
      if (!known) {
        for (std::string_view prefix : {"start.", "goal.", "volume."})
          if (e.key.starts_with(prefix))
            fail(source_, e.line,
                 "unknown key " + quote(e.key) + " in [problem], expected one of " + expected_under(prefix));
        continue;
      }
      const auto [it, fresh] = first_.emplace(e.key, &e);
      if (!fresh)
        fail(source_, e.line,
             "duplicate key " + quote(e.key) + " in [problem] (first given on line " +
                 std::to_string(it->second->line) + "), expected each problem key once");
      if (is_numeric(e.key)) {
        bool ok = false;
        numbers_[e.key] = parse_number(e.value, ok);
        if (!ok) fail(source_, e.line, "expected a finite number for " + quote(e.key) + ", found " + quote(e.value));
      }
    }
  }

  const CfgEntry* get(std::string_view key) const {
    const auto it = first_.find(std::string(key));
    return it == first_.end() ? nullptr : it->second;
  }
  double number(std::string_view key) const { return numbers_.at(std::string(key)); }
  long long line_of(std::string_view key) const { return get(key)->line; }

  std::string mesh_name(std::string_view key) const {
    const CfgEntry* e = get(key);
    if (e == nullptr)
      fail(source_, section_.line,
           "[problem] has no '" + std::string(key) + "' key, expected '" + std::string(key) + " = <mesh file>'");
    if (e->value.empty()) fail(source_, e->line, "expected a mesh file name after '" + std::string(key) + " ='");
    return e->value;
  }

  void require(const std::vector<std::string>& keys, const std::string& why) const {
    for (const std::string& k : keys)
      if (get(k) == nullptr) fail(source_, section_.line, "[problem] has no '" + k + "' key; " + why);
  }

 private:
  const CfgSection& section_;
  const std::string& source_;
  std::map<std::string, const CfgEntry*> first_;
  std::map<std::string, double> numbers_;
};

std::vector<std::string> pose_keys(int dimension) {
  std::vector<std::string> keys;
  for (const char* who : {"start", "goal"}) {
    const std::string w(who);
    keys.insert(keys.end(), {w + ".x", w + ".y"});
    if (dimension == 3) keys.push_back(w + ".z");
    keys.push_back(w + ".theta");
    if (dimension == 3) keys.insert(keys.end(), {w + ".axis.x", w + ".axis.y", w + ".axis.z"});
  }
  return keys;
}

OmplAppPose read_pose(const ProblemReader& r, const std::string& who, int dimension, const std::string& source) {
  OmplAppPose pose;
  pose.line = r.line_of(who + ".x");
  pose.position.x() = r.number(who + ".x");
  pose.position.y() = r.number(who + ".y");
  pose.theta = r.number(who + ".theta");
  if (dimension == 3) {
    pose.position.z() = r.number(who + ".z");
    pose.axis = Eigen::Vector3d(r.number(who + ".axis.x"), r.number(who + ".axis.y"), r.number(who + ".axis.z"));
    // The norm of finite components can still overflow; hypot-style scaling
    // keeps huge axes (which normalise fine) from looking infinite.
    const double scale = pose.axis.cwiseAbs().maxCoeff();
    const double norm = scale > 0.0 ? scale * (pose.axis / scale).norm() : 0.0;
    if (norm < kOmplAppAxisEpsilon && pose.theta != 0.0)
      fail(source, r.line_of(who + ".axis.x"),
           who + ".axis is (" + format_number(pose.axis.x()) + ", " + format_number(pose.axis.y()) + ", " +
               format_number(pose.axis.z()) + "): a rotation of " + who + ".theta = " + format_number(pose.theta) +
               " needs a nonzero axis");
  }
  return pose;
}

std::optional<OmplAppVolume> read_volume(const ProblemReader& r, int dimension, const std::string& source) {
  const char* axes = dimension == 3 ? "xyz" : "xy";
  std::vector<std::string> keys;
  for (const char* bound : {"volume.min.", "volume.max."})
    for (const char* a = axes; *a != '\0'; ++a) keys.push_back(bound + std::string(1, *a));
  const CfgEntry* first = nullptr;
  std::string missing;
  for (const std::string& k : keys) {
    const CfgEntry* e = r.get(k);
    if (e == nullptr) {
      if (missing.empty()) missing = k;
    } else if (first == nullptr || e->line < first->line) {
      first = e;
    }
  }
  if (first == nullptr) return std::nullopt;
  if (!missing.empty())
    fail(source, first->line,
         "incomplete volume: '" + missing + "' is missing, expected all of volume.min.* and volume.max.* (" +
             (dimension == 3 ? "x, y, z" : "x, y") + ") or none");
  OmplAppVolume volume;
  volume.line = first->line;
  for (int i = 0; axes[i] != '\0'; ++i) {
    const std::string a(1, axes[i]);
    volume.min[i] = r.number("volume.min." + a);
    volume.max[i] = r.number("volume.max." + a);
    if (!(volume.min[i] < volume.max[i]))
      fail(source, r.line_of("volume.min." + a),
           "volume.min." + a + " = " + format_number(volume.min[i]) + " is not below volume.max." + a + " = " +
               format_number(volume.max[i]) + ", expected min < max");
  }
  return volume;
}

}  // namespace

const CfgEntry* CfgSection::find(std::string_view key) const {
  for (auto it = entries.rbegin(); it != entries.rend(); ++it)
    if (it->key == key) return &*it;
  return nullptr;
}

const CfgSection* OmplAppConfig::section(std::string_view name) const {
  for (const CfgSection& s : sections)
    if (iequals(s.name, name)) return &s;
  return nullptr;
}

Eigen::Quaterniond OmplAppPose::rotation() const {
  const double scale = axis.cwiseAbs().maxCoeff();
  const double norm = scale > 0.0 ? scale * (axis / scale).norm() : 0.0;
  if (!(norm >= kOmplAppAxisEpsilon)) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(theta, (axis / scale).normalized()));
}

OmplAppConfig parse_omplapp_cfg(std::istream& in, const std::string& source) {
  OmplAppConfig cfg;
  cfg.source = source;
  std::string line;
  long long number = 0;
  std::size_t current = static_cast<std::size_t>(-1);
  while (std::getline(in, line)) {
    ++number;
    std::string_view text(line);
    if (number == 1 && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    if (const std::size_t hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
    text = trim(text);
    if (text.empty() || text.front() == ';') continue;
    if (text.front() == '[') {
      if (text.back() != ']') fail(source, number, "expected ']' closing the section header " + quote(text));
      const std::string_view name = trim(text.substr(1, text.size() - 2));
      if (name.empty()) fail(source, number, "expected a section name between '[' and ']'");
      current = cfg.sections.size();
      for (std::size_t i = 0; i < cfg.sections.size(); ++i)
        if (iequals(cfg.sections[i].name, name)) current = i;
      if (current == cfg.sections.size()) cfg.sections.push_back({std::string(name), number, {}});
      continue;
    }
    const std::size_t eq = text.find('=');
    if (eq == std::string_view::npos)
      fail(source, number, "expected 'key = value' or '[section]', found " + quote(text));
    const std::string_view key = trim(text.substr(0, eq));
    if (key.empty()) fail(source, number, "expected a key before '=', found " + quote(text));
    if (current == static_cast<std::size_t>(-1)) {
      current = cfg.sections.size();
      cfg.sections.push_back({"", 0, {}});
    }
    cfg.sections[current].entries.push_back({lower(key), std::string(trim(text.substr(eq + 1))), number});
  }
  if (in.bad()) fail(source, number, "read error");

  const CfgSection* problem = cfg.section("problem");
  if (problem == nullptr)
    fail(source, number, "expected a [problem] section (with robot, world, start.* and goal.*), found none");
  cfg.problem_line = problem->line;
  const ProblemReader r(*problem, source);

  cfg.robot = r.mesh_name("robot");
  cfg.robot_line = r.line_of("robot");
  cfg.world = r.mesh_name("world");
  cfg.world_line = r.line_of("world");
  if (const CfgEntry* name = r.get("name")) cfg.name = name->value;

  const CfgEntry* spatial = nullptr;  // the first key that makes the problem 3D
  for (const char* k : {"start.z", "start.axis.x", "start.axis.y", "start.axis.z", "goal.z", "goal.axis.x",
                        "goal.axis.y", "goal.axis.z"})
    if (const CfgEntry* e = r.get(k); e != nullptr && (spatial == nullptr || e->line < spatial->line)) spatial = e;
  cfg.dimension = spatial != nullptr ? 3 : 2;
  if (spatial != nullptr)
    r.require(pose_keys(3), "the problem is 3D ('" + spatial->key + "' is given on line " +
                                std::to_string(spatial->line) +
                                "), so start and goal need x, y, z, theta, axis.x, axis.y and axis.z");
  else
    r.require(pose_keys(2), "expected start and goal x, y and theta (2D), or also z and axis.x/y/z (3D)");

  cfg.start = read_pose(r, "start", cfg.dimension, source);
  cfg.goal = read_pose(r, "goal", cfg.dimension, source);
  cfg.volume = read_volume(r, cfg.dimension, source);
  return cfg;
}

OmplAppConfig parse_omplapp_cfg_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the problem file");
  return parse_omplapp_cfg(in, path);
}

}  // namespace nncd
