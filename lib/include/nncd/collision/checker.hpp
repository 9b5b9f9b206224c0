#pragma once
// The CD primitive: valid(state) says whether a state is collision free.
// Every checker counts its calls; checkers are built once per scene (models,
// requests, solvers, scratch) so that valid() allocates nothing.
//
// Checkers are final classes; templated code (the local planner, planners)
// takes the concrete type and calls valid() without a virtual call, while
// run-time code (the CLI) holds a Checker&.

#include <cstdint>
#include <string>
#include <vector>

namespace nncd {

/// Counts of one checker since construction or reset_stats().
struct CheckStats {
  std::uint64_t calls = 0;              // valid() calls
  std::uint64_t invalid = 0;            // ... that answered false
  std::uint64_t out_of_bounds = 0;      // ... rejected by the bounds test alone
  std::uint64_t narrow_phase = 0;       // exact geometric tests run (FCL, GJK, SAT, ...)
  std::uint64_t certified_free = 0;     // bodies cleared without a narrow phase
  std::uint64_t certified_contact = 0;  // contacts proven without a narrow phase
  std::uint64_t field_lookups = 0;      // clearance-field lookups of the clearance tests (FCL)
  std::uint64_t sphere_rejects = 0;     // bounding-volume pairs set apart by their spheres alone (FCL)
  std::uint64_t box_tests = 0;          // bounding-box pair tests inside the narrow phases (FCL)
  std::uint64_t triangle_tests = 0;     // triangle pair tests inside the narrow phases (FCL)
};

/// The bounding volume of FCL's BVH models (FCL's BVHModel<BV>).
enum class BvKind { kOBBRSS, kOBB, kRSS, kAABB, kKIOS };

/// When the FCL checker builds its clearance field (docs/DESIGN.md, "The
/// FCL checker"): never (every check runs FCL's traversal); at set-up; or
/// lazily, once the traversals it could have saved have cost as much as
/// building it (the first answer comes at FCL's own set-up cost, and a run
/// pays at most twice what the better of the other two would have).
enum class ClearanceFieldMode { kOff, kOn, kLazy };

/// "lazy", "on", "off"; InputError otherwise.
ClearanceFieldMode parse_clearance_field_mode(const std::string& text);

/// Every mode's name, the default (lazy) first: the option's choices.
std::vector<std::string> clearance_field_mode_names();

/// Options of the checkers, each field an option of the registry's schema
/// (collision/checker_registry.hpp: margin for every checker, the rest for
/// fcl); checker_options() fills it from `key=value` texts, and make_checker
/// refuses a field set away from its default that the checker does not read.
struct CheckerOptions {
  /// Inflation: a robot closer than `margin` to an obstacle (2 margin to
  /// another robot) is in collision. With the local planner's spacing this
  /// keeps a coarse resolution safe (paper Sec. 4.4; see local/inflation.hpp).
  double margin = 0.0;
  /// FCL: the bounding volume of every model (OMPL.app uses OBBRSS).
  BvKind bv = BvKind::kOBBRSS;
  /// FCL: clear robots far from every obstacle without a narrow phase, by a
  /// sphere tree of each robot against a distance grid of the world. Exact:
  /// the answer is the one FCL alone gives whatever the mode.
  ClearanceFieldMode clearance_field = ClearanceFieldMode::kLazy;
  /// FCL: cells of the distance grid along its longest side; 0 (default):
  /// cells a twelfth of the smallest robot, within 1M vertices (2 MB).
  int field_cells = 0;
};

/// "OBBRSS", "OBB", "RSS", "AABB", "kIOS" (case-insensitive); InputError otherwise.
BvKind parse_bv_kind(const std::string& text);
std::string bv_kind_name(BvKind kind);

/// Every BvKind's name, in the order of the enum (the bv option's choices).
std::vector<std::string> bv_kind_names();

class Checker {
 public:
  virtual ~Checker() = default;

  /// Short name, e.g. "fcl", "ccd_gjk", "box", "hypercube".
  virtual std::string name() const = 0;
  /// Doubles per state.
  virtual int state_size() const = 0;
  /// True when `state` is within bounds and collision free.
  virtual bool valid(const double* state) = 0;

  /// Whether set_robot_margins() works. The local planner sets margins
  /// motion by motion, from what each robot sweeps between the checked
  /// states (local/motion_sweep.hpp, docs/DESIGN.md "Local planner").
  virtual bool takes_robot_margins() const { return false; }
  /// Margins for the valid() calls that follow, one per robot (>= 0):
  /// robot i is in collision closer than margins[i] to an obstacle, and
  /// closer than margins[i] + margins[j] to robot j. Null: every robot back
  /// at the construction margin (CheckerOptions::margin). Throws
  /// std::logic_error where takes_robot_margins() is false.
  virtual void set_robot_margins(const double* margins);

  const CheckStats& stats() const { return stats_; }
  void reset_stats() { stats_ = CheckStats{}; }

 protected:
  CheckStats stats_;
};

}  // namespace nncd
