#pragma once
// OMPL benchmark logs: the text ompl::tools::Benchmark::saveResultsToStream
// writes (OMPL 1.5), which OMPL's ompl_benchmark_statistics.py loads into
// SQLite and Planner Arena plots. Written from plain structs, so anything
// that measured planner runs can write one (`nncd merge --ompl-log` does).
//
//   OMPL version 1.5.2                      <library> version <version>
//   Experiment <name>                       one token: the reader keeps the last
//   <E> experiment properties
//   <name> <TYPE> = <value>                 E lines
//   Running on <host>                       one token, as the name
//   Starting at <date>
//   <<<|
//   <setup: free text, any number of lines>
//   |>>>
//   <<<|
//   <cpu info: free text>
//   |>>>
//   <seed> is the random seed
//   <t> seconds per run
//   <m> MB per run
//   <r> runs per planner
//   <d> seconds spent to collect the data
//   <k> enum type(s)                        OMPL writes "1 enum type" ...
//   <name>|<value 0>|<value 1>|...          ... and its PlannerStatus enum
//   <P> planners
//   then per planner:
//   <planner name>                          OMPL: geometric_<Name>
//   <c> common properties
//   <name> = <value>                        c lines, sorted by name
//   <p> properties for each run
//   <name> <TYPE>                           p lines, sorted; BOOLEAN INTEGER REAL ENUM
//   <r> runs
//   <v1>; <v2>; ...; <vp>;                  r lines, every value followed by "; ",
//                                           empty where the run lacks the property
//   [<q> progress properties for each run   only when some run has progress data
//    <name> <TYPE>                          q lines
//    <r> runs
//    <v>,<v>,...,;<v>,<v>,...,;             r lines: per time point every value
//                                           followed by ',', every point by ';']
//   .
//
// The reader splits property lines on white space and joins the words with
// '_' into an SQL column name, so names here are words of [A-Za-z0-9_]
// separated by single spaces ("best cost", "nn time"); the writer rejects
// anything else (std::invalid_argument naming the field) rather than write a
// log the reader misparses. Values "nan", "inf" and "" load as NULL.

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace nncd {

/// The SQL type of a property column, as the log spells it.
enum class OmplType { kBoolean, kInteger, kReal, kEnum };
std::string ompl_type_name(OmplType type);

/// One named, typed value of a run (or of the experiment).
struct OmplValue {
  std::string name;  // words, e.g. "best cost"
  OmplType type = OmplType::kReal;
  std::string text;  // as written: "1", "42", "0.25"; "" for missing

  static OmplValue real(std::string name, double value);  // shortest round-trip; non-finite -> "nan" / "inf"
  static OmplValue integer(std::string name, std::int64_t value);
  static OmplValue boolean(std::string name, bool value);
  static OmplValue enumeration(std::string name, int value);  // an index into an OmplEnum's values
};

/// A run: its values; a property the planner's other runs have and this one
/// lacks is written empty.
using OmplRun = std::vector<OmplValue>;

/// A named enumeration, value i described by values[i].
struct OmplEnum {
  std::string name;
  std::vector<std::string> values;
};

/// OMPL 1.5's "status" enum, exactly as it writes it (PlannerStatus values
/// 0..8, ABORT printed "Unknown status" as OMPL 1.5.2 does).
const OmplEnum& ompl_planner_status_enum();
/// Indices into it.
inline constexpr int kOmplStatusTimeout = 4, kOmplStatusExactSolution = 6, kOmplStatusCrash = 7;

/// A column of progress data ("time REAL", "best cost REAL", ...).
struct OmplColumn {
  std::string name;
  OmplType type = OmplType::kReal;
};

struct OmplPlanner {
  std::string name;                           // one line, e.g. "geometric_RRTstar"
  std::map<std::string, std::string> common;  // "name = value" lines (the planner's settings)
  std::vector<OmplRun> runs;
  /// Optional progress data: for each run, its time points, each a value
  /// per column (NaN: missing). Empty, or one series per run.
  std::vector<OmplColumn> progress_columns;
  std::vector<std::vector<std::vector<double>>> progress;
};

struct OmplExperiment {
  std::string library = "OMPL", version = "1.5.2";
  std::string name = "NO_NAME";  // one token
  std::vector<OmplValue> properties;
  std::string host = "UNKNOWN";  // one token
  std::string date;              // one line
  std::string setup, cpu_info;   // free text; no line may start with "|>>>"
  std::uint64_t seed = 0;
  double time_limit_s = 0.0, memory_limit_mb = 0.0;
  std::uint64_t run_count = 0;
  double total_s = 0.0;
  std::vector<OmplEnum> enums{ompl_planner_status_enum()};
  std::vector<OmplPlanner> planners;
};

/// Writes `experiment` in OMPL's format; std::invalid_argument when a field
/// cannot be written so that the reader gets it back (see above).
void write_ompl_benchmark_log(std::ostream& out, const OmplExperiment& experiment);

/// `text` as a log name token: every run of characters outside
/// [A-Za-z0-9_.-] becomes '_' ("NO_NAME" when nothing is left).
std::string ompl_log_token(const std::string& text);
/// `text` as property-name words: [A-Za-z0-9_] runs separated by single
/// spaces, everything else a separator ("" when nothing is left).
std::string ompl_property_words(const std::string& text);

}  // namespace nncd
