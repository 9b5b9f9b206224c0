// The OMPL benchmark-log writer: the layout of saveResultsToStream, with
// every field checked against how ompl_benchmark_statistics.py reads it.

#include "nncd/io/ompl_benchmark_log.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <stdexcept>

#include "nncd/core/format.hpp"

namespace nncd {
namespace {

bool word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

[[noreturn]] void reject(const std::string& what, const std::string& text, const std::string& expected) {
  throw std::invalid_argument("OMPL benchmark log: " + what + " '" + text + "': expected " + expected);
}

// The reader keeps the last white-space token of "Experiment <name>" and
// "Running on <host>".
void check_token(const std::string& what, const std::string& text) {
  if (text.empty() || std::any_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); }))
    reject(what, text, "one token without white space");
}

void check_line(const std::string& what, const std::string& text) {
  if (text.find_first_of("\r\n") != std::string::npos) reject(what, text, "a single line");
}

// Property names become SQL columns: words joined by '_', so no leading digit.
void check_words(const std::string& what, const std::string& text) {
  const bool ok = !text.empty() && ompl_property_words(text) == text && !(text[0] >= '0' && text[0] <= '9');
  if (!ok) reject(what, text, "words of [A-Za-z0-9_] separated by single spaces, not starting with a digit");
}

// Run values are split on "; ", progress values on ',' and ';'.
void check_value(const std::string& what, const std::string& text) {
  if (text.find_first_of(";,\r\n") != std::string::npos) reject(what, text, "a value without ';', ',' or a line break");
}

// The reader collects a multi-line value until a line starting with "|>>>";
// the text must end its last line so that the terminator starts one.
void write_block(std::ostream& out, const std::string& what, const std::string& text) {
  if (text.rfind("|>>>", 0) == 0 || text.find("\n|>>>") != std::string::npos)
    reject(what, text.substr(0, 40), "no line starting with |>>>");
  out << "<<<|\n" << text;
  if (!text.empty() && text.back() != '\n') out << '\n';
  out << "|>>>\n";
}

std::string column(const std::string& name, OmplType type) { return name + " " + ompl_type_name(type); }

void write_planner(std::ostream& out, const OmplPlanner& planner) {
  check_line("planner name", planner.name);
  if (planner.name.empty()) reject("planner name", planner.name, "a name");
  out << planner.name << '\n';
  out << planner.common.size() << " common properties\n";
  for (const auto& [key, value] : planner.common) {  // std::map: sorted, as OMPL sorts them
    check_line("common property", key);
    check_line("common property value", value);
    out << key << " = " << value << '\n';
  }

  // The union of every run's properties, sorted, as OMPL builds it.
  std::map<std::string, OmplType> types;
  for (const OmplRun& run : planner.runs) {
    std::set<std::string> seen;
    for (const OmplValue& v : run) {
      check_words("property name", v.name);
      check_value("value of '" + v.name + "'", v.text);
      if (!seen.insert(v.name).second) reject("property", v.name, "at most once per run");
      const auto [it, inserted] = types.emplace(v.name, v.type);
      if (!inserted && it->second != v.type) reject("property", v.name, "the same type in every run");
    }
  }
  std::vector<std::string> names;
  for (const auto& [name, type] : types) names.push_back(column(name, type));
  std::sort(names.begin(), names.end());
  out << names.size() << " properties for each run\n";
  for (const std::string& name : names) out << name << '\n';

  out << planner.runs.size() << " runs\n";
  for (const OmplRun& run : planner.runs) {
    std::map<std::string, const std::string*> by_column;
    for (const OmplValue& v : run) by_column[column(v.name, v.type)] = &v.text;
    std::string line;
    for (const std::string& name : names) {
      const auto it = by_column.find(name);
      if (it != by_column.end()) line += *it->second;
      line += "; ";
    }
    out << line << '\n';
  }

  if (!planner.progress.empty()) {
    if (planner.progress.size() != planner.runs.size())
      reject("progress of planner", planner.name, "one series per run (" + std::to_string(planner.runs.size()) + ")");
    out << planner.progress_columns.size() << " progress properties for each run\n";
    for (const OmplColumn& c : planner.progress_columns) {
      check_words("progress property name", c.name);
      out << column(c.name, c.type) << '\n';
    }
    out << planner.progress.size() << " runs\n";
    for (const auto& series : planner.progress) {
      std::string line;
      for (const std::vector<double>& point : series) {
        if (point.size() != planner.progress_columns.size())
          reject("progress point of planner", planner.name,
                 std::to_string(planner.progress_columns.size()) + " values per time point");
        for (double x : point) line += (std::isnan(x) ? std::string() : OmplValue::real("x", x).text) + ",";
        line += ";";
      }
      out << line << '\n';
    }
  }
  out << ".\n";
}

}  // namespace

std::string ompl_type_name(OmplType type) {
  switch (type) {
    case OmplType::kBoolean:
      return "BOOLEAN";
    case OmplType::kInteger:
      return "INTEGER";
    case OmplType::kReal:
      return "REAL";
    case OmplType::kEnum:
      return "ENUM";
  }
  return "REAL";
}

OmplValue OmplValue::real(std::string name, double value) {
  std::string text = std::isnan(value)   ? "nan"
                     : std::isinf(value) ? (value > 0 ? "inf" : "-inf")
                                         : format_number(value);
  return {std::move(name), OmplType::kReal, std::move(text)};
}

OmplValue OmplValue::integer(std::string name, std::int64_t value) {
  return {std::move(name), OmplType::kInteger, std::to_string(value)};
}

OmplValue OmplValue::boolean(std::string name, bool value) {
  return {std::move(name), OmplType::kBoolean, value ? "1" : "0"};
}

OmplValue OmplValue::enumeration(std::string name, int value) {
  return {std::move(name), OmplType::kEnum, std::to_string(value)};
}

const OmplEnum& ompl_planner_status_enum() {
  static const OmplEnum status{"status",
                               {"Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
                                "Approximate solution", "Exact solution", "Crash", "Unknown status"}};
  return status;
}

void write_ompl_benchmark_log(std::ostream& out, const OmplExperiment& e) {
  check_token("library", e.library);
  check_token("version", e.version);
  check_token("experiment name", e.name);
  check_token("host", e.host);
  check_line("date", e.date);
  out << e.library << " version " << e.version << '\n';
  out << "Experiment " << e.name << '\n';
  out << e.properties.size() << " experiment properties\n";
  for (const OmplValue& p : e.properties) {
    // The reader joins the name's words without a separator.
    check_words("experiment property name", p.name);
    check_value("value of experiment property '" + p.name + "'", p.text);
    if (p.text.find(" = ") != std::string::npos) reject("experiment property value", p.text, "no ' = '");
    out << column(p.name, p.type) << " = " << p.text << '\n';
  }
  out << "Running on " << e.host << '\n';
  out << "Starting at " << e.date << '\n';
  write_block(out, "setup", e.setup);
  write_block(out, "cpu info", e.cpu_info);
  out << e.seed << " is the random seed\n";
  out << format_number(e.time_limit_s) << " seconds per run\n";
  out << format_number(e.memory_limit_mb) << " MB per run\n";
  out << e.run_count << " runs per planner\n";
  out << format_number(e.total_s) << " seconds spent to collect the data\n";
  out << e.enums.size() << (e.enums.size() == 1 ? " enum type\n" : " enum types\n");
  for (const OmplEnum& en : e.enums) {
    check_token("enum name", en.name);
    out << en.name;
    for (const std::string& v : en.values) {
      check_line("enum value", v);
      if (v.find('|') != std::string::npos) reject("enum value", v, "no '|'");
      out << '|' << v;
    }
    out << '\n';
  }
  out << e.planners.size() << " planners\n";
  for (const OmplPlanner& planner : e.planners) write_planner(out, planner);
}

std::string ompl_log_token(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (word_char(c) || c == '.' || c == '-')
      out += c;
    else if (out.empty() || out.back() != '_')
      out += '_';
  }
  return out.empty() || out == "_" ? "NO_NAME" : out;
}

std::string ompl_property_words(const std::string& text) {
  std::string out;
  bool gap = false;
  for (char c : text) {
    if (!word_char(c)) {
      gap = true;
      continue;
    }
    if (gap && !out.empty()) out += ' ';
    gap = false;
    out += c;
  }
  return out;
}

}  // namespace nncd
