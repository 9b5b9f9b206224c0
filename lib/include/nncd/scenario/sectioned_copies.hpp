#pragma once
// The paper's multi-robot set-up from any one-robot problem (an OMPL.app
// .cfg): "robots are placed in different sections of the workspace and can
// reach their target with little robot-robot interaction". The world's box
// is cut into a grid of l sections over its two longest axes (rows x
// columns = l, the factorisation whose sections are closest to square), so
// the sections tile the box; robot i takes section i row by row, its
// translation bounded by it
// (Problem::robot_bounds). Its start and goal are drawn, seeded, in the
// section shrunk by the robot's radius (so no two robots can touch at them),
// with the file's start and goal rotations, free of the world under the
// problem's default checker, the goal at least half the shrunk section's
// diagonal from the start (one copy keeps the file's start and goal). The
// world, the robot and the box are the file's. "Free" is the checker's word:
// under FCL's surface semantics a robot wholly inside a closed solid counts
// as free, which a world of walls and slabs thinner than the robot (an
// office floor) cannot hold.

#include <cstdint>

#include "nncd/scenario/problem.hpp"

namespace nncd {

struct SectionedCopies {
  static constexpr int kMaxCopies = 16;
  int copies = 2;          // 1..kMaxCopies
  std::uint64_t seed = 1;  // of the start and goal draws
};

/// `one` (one robot) as `params.copies` robots in sections of its box.
/// InputError when `one` has another robot count, its box cannot hold the
/// robot in a section, or no free start or goal is found in a section.
Problem sectioned_copies(const Problem& one, const SectionedCopies& params);

}  // namespace nncd
