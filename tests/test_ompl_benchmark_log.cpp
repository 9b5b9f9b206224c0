// The OMPL benchmark-log writer, read back by an independent reader that
// follows OMPL's scripts/ompl_benchmark_statistics.py readBenchmarkLog step
// by step (token positions, optional lines, "; " run values), so that a log
// this test accepts is one OMPL's script loads.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "nncd/io/ompl_benchmark_log.hpp"

namespace nncd {
namespace {

std::vector<std::string> split_ws(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tokens;
  for (std::string t; in >> t;) tokens.push_back(t);
  return tokens;
}

std::vector<std::string> split_on(const std::string& text, const std::string& sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t at; (at = text.find(sep, start)) != std::string::npos; start = at + sep.size())
    parts.push_back(text.substr(start, at - start));
  parts.push_back(text.substr(start));
  return parts;
}

struct ParsedPlanner {
  std::string name;
  std::vector<std::string> common;                            // "name = value" lines
  std::vector<std::pair<std::string, std::string>> columns;   // SQL column name, type
  std::vector<std::vector<std::optional<std::string>>> runs;  // NULL for "", nan, inf
  std::vector<std::pair<std::string, std::string>> progress_columns;
  std::vector<std::vector<std::vector<std::optional<std::string>>>> progress;
};

struct ParsedLog {
  std::string version, name, host, date, setup, cpu, seed;
  std::map<std::string, std::pair<std::string, std::string>> properties;  // name -> value, type
  double time_limit = 0, memory_limit = 0, total = 0;
  long run_count = -1;
  std::vector<std::vector<std::string>> enums;
  std::vector<ParsedPlanner> planners;
};

// The reader: lines with positions; every expectation of the script a check.
class Reader {
 public:
  explicit Reader(const std::string& text) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
    if (!text.empty() && text.back() != '\n') throw std::runtime_error("the log does not end with a newline");
  }

  ParsedLog read() {
    ParsedLog log;
    // Optional "<lib> version <v>": tokens[1] == "version".
    if (auto t = tokens(peek()); t.size() >= 2 && t[1] == "version") {
      log.version = t[0] + " " + t.back();
      next();
    }
    log.name = required({{0, "Experiment"}}, -1, "experiment name");
    if (auto t = tokens(peek()); t.size() >= 2 && t[t.size() - 2] == "experiment" && t.back() == "properties") {
      const long n = to_long(t[0]);
      next();
      for (long i = 0; i < n; ++i) {
        const std::vector<std::string> entry = split_on(next(), " = ");
        if (entry.size() != 2) fail("experiment property 'name TYPE = value'");
        const std::vector<std::string> words = split_on(entry[0], " ");
        std::string name;
        for (std::size_t w = 0; w + 1 < words.size(); ++w) name += words[w];
        log.properties[name] = {entry[1], words.back()};
      }
    }
    log.host = required({{0, "Running"}}, -1, "hostname");
    const std::string start = next();
    if (start.rfind("Starting", 0) != 0) fail("prefix Starting");
    const auto date = tokens(start);
    for (std::size_t i = 2; i < date.size(); ++i) log.date += (i > 2 ? " " : "") + date[i];
    log.setup = multiline(true).value();
    log.cpu = multiline(false).value_or("");
    log.seed = required({{-2, "random"}, {-1, "seed"}}, 0, "random seed");
    log.time_limit = std::stod(required({{-3, "seconds"}, {-2, "per"}, {-1, "run"}}, 0, "time limit"));
    log.memory_limit = std::stod(required({{-3, "MB"}, {-2, "per"}, {-1, "run"}}, 0, "memory limit"));
    if (auto t = tokens(peek());
        t.size() >= 3 && t[t.size() - 3] == "runs" && t[t.size() - 2] == "per" && t.back() == "planner") {
      log.run_count = to_long(t[0]);
      next();
    }
    log.total = std::stod(required({{-3, "collect"}, {-2, "the"}, {-1, "data"}}, 0, "total time"));
    if (auto t = tokens(peek()); t.size() >= 2 && t[t.size() - 2] == "enum") {
      const long n = to_long(t[0]);
      next();
      for (long i = 0; i < n; ++i) log.enums.push_back(split_on(next(), "|"));
    }
    const long planners = to_long(required({{-1, "planners"}}, 0, "planner count"));
    for (long p = 0; p < planners; ++p) log.planners.push_back(planner());
    if (at_ < lines_.size()) fail("the end of the log");
    return log;
  }

 private:
  ParsedPlanner planner() {
    ParsedPlanner p;
    p.name = next();
    const long common = to_long(tokens(next()).at(0));
    for (long i = 0; i < common; ++i) p.common.push_back(next());
    p.columns = columns(to_long(tokens(next()).at(0)));
    const long runs = to_long(tokens(next()).at(0));
    for (long r = 0; r < runs; ++r) {
      std::vector<std::string> values = split_on(next(), "; ");
      if (values.back() != "") fail("a run line ending in \"; \"");
      values.pop_back();
      if (values.size() != p.columns.size()) fail(std::to_string(p.columns.size()) + " values in the run");
      std::vector<std::optional<std::string>> row;
      for (const std::string& v : values) row.push_back(null_or(v));
      p.runs.push_back(row);
    }
    const std::string after = next();
    if (after != ".") {
      p.progress_columns = columns(to_long(tokens(after).at(0)));
      const long series = to_long(tokens(next()).at(0));
      for (long r = 0; r < series; ++r) {
        std::vector<std::string> points = split_on(next(), ";");
        if (points.back() != "") fail("a progress line ending in ';'");
        points.pop_back();
        std::vector<std::vector<std::optional<std::string>>> run;
        for (const std::string& point : points) {
          std::vector<std::string> values = split_on(point, ",");
          if (values.back() != "") fail("progress values each ending in ','");
          values.pop_back();
          if (values.size() != p.progress_columns.size()) fail("a value per progress column");
          std::vector<std::optional<std::string>> row;
          for (const std::string& v : values) row.push_back(null_or(v));
          run.push_back(row);
        }
        p.progress.push_back(run);
      }
      if (next() != ".") fail("'.' after the progress data");
    }
    return p;
  }

  // "name words TYPE" lines -> (name_words, TYPE), as the script makes columns.
  std::vector<std::pair<std::string, std::string>> columns(long n) {
    std::vector<std::pair<std::string, std::string>> out;
    for (long i = 0; i < n; ++i) {
      const std::vector<std::string> field = tokens(next());
      if (field.size() < 2) fail("'name TYPE'");
      std::string name;
      for (std::size_t w = 0; w + 1 < field.size(); ++w) name += (w ? "_" : "") + field[w];
      const std::string& type = field.back();
      if (type != "BOOLEAN" && type != "INTEGER" && type != "REAL" && type != "ENUM") fail("a known TYPE");
      out.emplace_back(name, type);
    }
    return out;
  }

  static std::optional<std::string> null_or(const std::string& v) {
    if (v.empty() || v == "nan" || v == "inf") return std::nullopt;
    return v;
  }

  std::optional<std::string> multiline(bool required) {
    if (at_ >= lines_.size() || peek().rfind("<<<|", 0) != 0) {
      if (required) fail("<<<|");
      return std::nullopt;
    }
    next();
    std::string value;
    for (;;) {
      const std::string line = next();
      if (line.rfind("|>>>", 0) == 0) return value;
      value += line + "\n";
    }
  }

  std::string required(const std::vector<std::pair<int, std::string>>& expected, int index, const std::string& what) {
    const std::vector<std::string> t = tokens(next());
    const auto at = [&](int i) -> const std::string& {
      const long k = i < 0 ? static_cast<long>(t.size()) + i : i;
      if (k < 0 || k >= static_cast<long>(t.size())) fail(what);
      return t[static_cast<std::size_t>(k)];
    };
    for (const auto& [i, token] : expected)
      if (at(i) != token) fail(what);
    return at(index);
  }

  static std::vector<std::string> tokens(const std::string& line) { return split_ws(line); }
  long to_long(const std::string& s) {
    std::size_t used = 0;
    const long v = std::stol(s, &used);
    if (used != s.size() || v < 0) fail("a count");
    return v;
  }
  const std::string& peek() {
    static const std::string kEnd;
    return at_ < lines_.size() ? lines_[at_] : kEnd;
  }
  std::string next() {
    if (at_ >= lines_.size()) fail("more lines");
    return lines_[at_++];
  }
  [[noreturn]] void fail(const std::string& expected) {
    throw std::runtime_error("line " + std::to_string(at_) + ": expected " + expected);
  }

  std::vector<std::string> lines_;
  std::size_t at_ = 0;
};

OmplExperiment sample_experiment() {
  OmplExperiment e;
  e.name = "fig4_cubicles";
  e.host = "ci-runner";
  e.date = "2026-12-13T21:50:54";
  e.setup = "nncd study, mode quick\nshard {\"index\":0}";  // no final newline: the writer ends the line
  e.cpu_info = "x86_64, 2 cores\n";
  e.seed = 7;
  e.time_limit_s = 30;
  e.run_count = 2;
  e.total_s = 3.5;
  e.properties.push_back(OmplValue::integer("jobs", 3));
  OmplPlanner a;
  a.name = "geometric_sPRMstar";
  a.common = {{"nn backend", "kd_tree"}, {"connect", "rnn"}};
  a.runs.push_back({OmplValue::real("time", 1.25), OmplValue::boolean("solved", true),
                    OmplValue::real("best cost", 3.0), OmplValue::integer("nn count", 1000),
                    OmplValue::enumeration("status", kOmplStatusExactSolution)});
  // Unsolved: no cost; chi NaN loads as NULL.
  a.runs.push_back({OmplValue::real("time", 2.0), OmplValue::boolean("solved", false),
                    OmplValue::integer("nn count", 1500), OmplValue::real("chi", std::nan("")),
                    OmplValue::enumeration("status", kOmplStatusTimeout)});
  OmplPlanner b;
  b.name = "geometric_RRTstar";
  b.runs.push_back({OmplValue::real("time", 0.5), OmplValue::boolean("solved", true)});
  b.progress_columns = {{"time", OmplType::kReal}, {"best cost", OmplType::kReal}};
  b.progress = {{{0.1, 5.0}, {0.2, std::nan("")}}};
  e.planners = {a, b};
  return e;
}

TEST(OmplBenchmarkLog, ReadsBackAsOmplsScriptReadsIt) {
  std::ostringstream out;
  write_ompl_benchmark_log(out, sample_experiment());
  const std::string text = out.str();
  ParsedLog log;
  ASSERT_NO_THROW(log = Reader(text).read()) << text;
  EXPECT_EQ(log.version, "OMPL 1.5.2");
  EXPECT_EQ(log.name, "fig4_cubicles");
  EXPECT_EQ(log.properties.at("jobs"), (std::pair<std::string, std::string>{"3", "INTEGER"}));
  EXPECT_EQ(log.host, "ci-runner");
  EXPECT_EQ(log.date, "2026-12-13T21:50:54");
  EXPECT_EQ(log.setup, "nncd study, mode quick\nshard {\"index\":0}\n");
  EXPECT_EQ(log.cpu, "x86_64, 2 cores\n");
  EXPECT_EQ(log.seed, "7");
  EXPECT_EQ(log.time_limit, 30);
  EXPECT_EQ(log.memory_limit, 0);
  EXPECT_EQ(log.run_count, 2);
  EXPECT_EQ(log.total, 3.5);
  ASSERT_EQ(log.enums.size(), 1u);
  EXPECT_EQ(log.enums[0].front(), "status");
  EXPECT_EQ(log.enums[0].size(), 10u);  // the name and OMPL's nine PlannerStatus strings
  EXPECT_EQ(log.enums[0][1 + kOmplStatusExactSolution], "Exact solution");
  ASSERT_EQ(log.planners.size(), 2u);

  const ParsedPlanner& a = log.planners[0];
  EXPECT_EQ(a.name, "geometric_sPRMstar");
  EXPECT_EQ(a.common, (std::vector<std::string>{"connect = rnn", "nn backend = kd_tree"}));  // sorted
  const std::vector<std::pair<std::string, std::string>> columns = {{"best_cost", "REAL"},   {"chi", "REAL"},
                                                                    {"nn_count", "INTEGER"}, {"solved", "BOOLEAN"},
                                                                    {"status", "ENUM"},      {"time", "REAL"}};
  EXPECT_EQ(a.columns, columns);
  ASSERT_EQ(a.runs.size(), 2u);
  using Row = std::vector<std::optional<std::string>>;
  EXPECT_EQ(a.runs[0], (Row{"3", std::nullopt, "1000", "1", "6", "1.25"}));
  EXPECT_EQ(a.runs[1], (Row{std::nullopt, std::nullopt, "1500", "0", "4", "2"}));
  EXPECT_TRUE(a.progress.empty());

  const ParsedPlanner& b = log.planners[1];
  EXPECT_TRUE(b.common.empty());
  EXPECT_EQ(b.progress_columns,
            (std::vector<std::pair<std::string, std::string>>{{"time", "REAL"}, {"best_cost", "REAL"}}));
  ASSERT_EQ(b.progress.size(), 1u);
  EXPECT_EQ(b.progress[0], (std::vector<Row>{{"0.1", "5"}, {"0.2", std::nullopt}}));
  EXPECT_EQ(text.substr(text.size() - 2), ".\n");
}

// The reader is strict enough to fail: a dropped "; " or a missing '.' is caught.
TEST(OmplBenchmarkLog, TheReaderRejectsBrokenLogs) {
  std::ostringstream out;
  write_ompl_benchmark_log(out, sample_experiment());
  const std::string text = out.str();
  std::string no_sep = text;
  no_sep.replace(no_sep.find("1.25; "), 6, "1.25");
  EXPECT_THROW(Reader(no_sep).read(), std::runtime_error);
  EXPECT_THROW(Reader(text.substr(0, text.size() - 2)).read(), std::runtime_error);
  std::string no_seed = text;
  no_seed.replace(no_seed.find("is the random seed"), 18, "is the seed");
  EXPECT_THROW(Reader(no_seed).read(), std::runtime_error);
}

// Fields the reader would misparse are refused, naming the field.
TEST(OmplBenchmarkLog, FieldsTheReaderWouldMisparseAreErrors) {
  const auto fails = [](auto change, const std::string& needle) {
    OmplExperiment e = sample_experiment();
    change(e);
    std::ostringstream out;
    try {
      write_ompl_benchmark_log(out, e);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    }
  };
  fails([](OmplExperiment& e) { e.name = "two words"; }, "experiment name");
  fails([](OmplExperiment& e) { e.host = ""; }, "host");
  fails([](OmplExperiment& e) { e.setup = "a\n|>>> b"; }, "setup");
  fails([](OmplExperiment& e) { e.planners[0].runs[0][0].name = "nn-time"; }, "nn-time");
  fails([](OmplExperiment& e) { e.planners[0].runs[0][0].name = "2nd"; }, "2nd");
  fails([](OmplExperiment& e) { e.planners[0].runs[0][0].text = "1; 2"; }, "value of 'time'");
  fails([](OmplExperiment& e) { e.planners[0].runs[1][0].type = OmplType::kInteger; }, "same type");
  fails([](OmplExperiment& e) { e.planners[0].runs[0].push_back(OmplValue::real("time", 1)); }, "once per run");
  fails([](OmplExperiment& e) { e.planners[1].progress.push_back({}); }, "one series per run");
  fails([](OmplExperiment& e) { e.planners[1].name = "a\nb"; }, "planner name");
}

TEST(OmplBenchmarkLog, NamesAreMadeIntoTokensAndWords) {
  EXPECT_EQ(ompl_log_token("fig 4 / cubicles"), "fig_4_cubicles");
  EXPECT_EQ(ompl_log_token("a.b-c"), "a.b-c");
  EXPECT_EQ(ompl_log_token(" \n"), "NO_NAME");
  EXPECT_EQ(ompl_property_words("cd_in_lp  time"), "cd_in_lp time");
  EXPECT_EQ(ompl_property_words("point N/robots"), "point N robots");
  EXPECT_EQ(ompl_property_words("-- "), "");
}

}  // namespace
}  // namespace nncd
