#pragma once
// OMPL.app problem files (.cfg): the INI text that ompl_benchmark (OMPL's
// BenchmarkOptions, boost::program_options) and the ompl_app GUI (Python's
// ConfigParser) read, e.g.
//
//   [problem]
//   name = cubicles
//   robot = cubicles_robot.dae
//   world = cubicles_env.dae
//   start.x = -4.96          # 3D: x, y, z and a rotation of theta radians
//   start.y = -40.62         #     about axis (axis.x, axis.y, axis.z)
//   start.z = 70.57
//   start.theta = 0
//   start.axis.x = 1
//   start.axis.y = 0
//   start.axis.z = 0
//   goal.x = ...             # goal.* likewise
//   volume.min.x = -508.88   # optional box of the robot's reference point
//   ...
//   [benchmark]
//   time_limit = 60.0
//   [planner]
//   rrtstar =
//
// Syntax, as lenient as those readers: "key = value" lines under "[section]"
// headers; blank lines; lines starting with '#' or ';' are comments, and '#'
// ends a line anywhere (boost's rule, so "x = 1 # m" is "1"); whitespace
// around keys, values and headers, CRLF line ends and a UTF-8 byte-order mark
// are ignored; keys are case-insensitive (stored lower-cased) and so are
// section names; a repeated header continues its section; a value may be
// empty. Every section and entry is kept in file order, duplicates included
// ([planner] repeats "aps =" once per configuration), so nothing a real file
// holds is lost.
//
// The [problem] section is interpreted:
//  - robot, world: mesh file names (required, non-empty);
//  - the dimension, by ompl_benchmark's rule (isSE2Problem/isSE3Problem):
//    3 when any of start.z, start.axis.*, goal.z, goal.axis.* is given, and
//    then all of start/goal .x .y .z .theta .axis.x .axis.y .axis.z are
//    required; 2 otherwise, requiring start/goal .x .y .theta;
//  - volume.min.x/y and volume.max.x/y (and .z in 3D): all or none; each min
//    strictly below its max. In 2D the .z keys are allowed and ignored, as
//    OMPL.app ignores them;
//  - every number must parse whole as a finite decimal ("1", "-2.5e3", "+.5");
//  - a rotation axis of norm below 1e-9 with a nonzero theta is rejected
//    (OMPL's setAxisAngle would silently use the identity);
//  - a recognised key given twice is rejected (which one counts differs
//    between OMPL's readers), as is an unknown key under start., goal. or
//    volume. (a misspelt coordinate would otherwise be silently ignored).
//    Other keys (objective, control, threshold, planner context settings,
//    ...) are kept as entries.
// Every error is an InputError "source:line: what was expected".

#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace nncd {

/// One "key = value" line.
struct CfgEntry {
  std::string key;    // lower-cased
  std::string value;  // trimmed, comment removed; may be empty
  long long line = 0;
};

/// A [section] and its entries in file order. Entries before the first
/// header belong to a section named "" (line 0).
struct CfgSection {
  std::string name;  // as written in its first header
  long long line = 0;
  std::vector<CfgEntry> entries;

  /// The last entry with `key` (lower-case), or null.
  const CfgEntry* find(std::string_view key) const;
};

/// A start or goal pose as written: a position and a rotation of `theta`
/// radians about `axis`. In 2D, z = 0 and the axis is +z.
struct OmplAppPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double theta = 0.0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // as written, not normalised
  long long line = 0;                               // of the x key

  /// The rotation as OMPL's SO3 setAxisAngle builds it: about the normalised
  /// axis; the identity when the axis norm is below 1e-9.
  Eigen::Quaterniond rotation() const;
};

/// The box a robot's reference point may occupy (z is [0, 0] in 2D).
struct OmplAppVolume {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  long long line = 0;  // of the first volume key
};

struct OmplAppConfig {
  std::string source;  // as passed to the parser
  int dimension = 3;   // 2 (SE(2)) or 3 (SE(3))
  std::string name;    // problem.name, empty when absent
  std::string robot;   // mesh file names, as written
  std::string world;
  long long robot_line = 0, world_line = 0, problem_line = 0;
  OmplAppPose start, goal;
  std::optional<OmplAppVolume> volume;  // absent: infer the bounds (see omplapp_problem.hpp)
  /// Every section, [problem] included, with every entry.
  std::vector<CfgSection> sections;

  /// The section named `name` (case-insensitive), or null.
  const CfgSection* section(std::string_view name) const;
};

/// Parses the text of `in`; `source` names it in errors.
OmplAppConfig parse_omplapp_cfg(std::istream& in, const std::string& source);

/// Opens and parses `path` (InputError when it cannot be opened).
OmplAppConfig parse_omplapp_cfg_file(const std::string& path);

/// Axis norms below this mean "no axis" (OMPL's MAX_QUATERNION_NORM_ERROR).
inline constexpr double kOmplAppAxisEpsilon = 1e-9;

}  // namespace nncd
