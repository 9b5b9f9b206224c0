#pragma once
// Private to nncd_collision: the order in which every rigid-body checker
// answers valid(state), and its counting, written once:
//   bounds (and finite numbers) -> each robot against the world -> each
//   pair of robots (when the scene checks them),
// stopping at the first failure.

#include "nncd/collision/checker.hpp"
#include "nncd/collision/scene.hpp"

namespace nncd::detail {

/// place(r) puts robot r at its pose in `state`; hits_world(r) and
/// robots_hit(a, b) are the checker's tests, counting their own work.
template <class Place, class HitsWorld, class RobotsHit>
bool check_in_order(const Scene& frame, const double* state, CheckStats& stats, Place&& place, HitsWorld&& hits_world,
                    RobotsHit&& robots_hit) {
  ++stats.calls;
  if (!frame.within_bounds(state)) {
    ++stats.out_of_bounds;
    ++stats.invalid;
    return false;
  }
  const int n = frame.robot_count();
  for (int r = 0; r < n; ++r) {
    place(r);  // lazily: a robot in collision spares placing the rest
    if (hits_world(r)) {
      ++stats.invalid;
      return false;
    }
  }
  if (frame.robot_robot)
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (robots_hit(a, b)) {
          ++stats.invalid;
          return false;
        }
  return true;
}

}  // namespace nncd::detail
