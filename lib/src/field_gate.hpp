#pragma once
// Private to nncd_collision: whether a robot's clearance test is worth its
// cost, decided from what it has cost and saved so far (docs/DESIGN.md,
// "Collision").
//
// The clearance test (the sphere tree against the world's distance grid)
// is exact but not free: near obstacles it looks up many spheres and then
// gives up, and the traversal runs anyway. The gate keeps, per robot, what
// the test cost (grid lookups) and what it saved (traversals it made
// unnecessary, each costed by the mean traversal of the checks it did not
// decide), in fixed nanosecond-like weights of counted operations, not in
// measured time: the choice, and so every counter, is a pure function of
// the checks made, the same on every machine and run.
//
// After a window of tests that cost more than they saved, the test is
// skipped for a while, then tried again for one window (the scene near the
// robot may have changed: planners move from cluttered to open regions).

#include <cstdint>

namespace nncd::detail {

class FieldGate {
 public:
  // Weights of one counted operation (about its cost in ns on x86-64).
  // A lookup transforms a point and reads the grid; a box test is a
  // separating-axis test that usually stops at one of the first axes.
  static constexpr double kLookup = 12.0;
  static constexpr double kSphereReject = 6.0;
  static constexpr double kBoxTest = 30.0;
  static constexpr double kTriangleTest = 60.0;
  static constexpr double kTraversal = 100.0;  // set-up of one traversal (transforms, witness)

  static constexpr int kWindow = 128;  // tests per decision
  static constexpr int kPause = 2048;  // checks skipped after a losing window

  /// Whether to run the clearance test on this check.
  bool open() {
    if (paused_ > 0) {
      --paused_;
      return false;
    }
    return true;
  }

  /// A clearance test ran: its lookups, and whether it decided.
  void tested(std::uint64_t lookups, bool decided) {
    spent_ += kLookup * static_cast<double>(lookups);
    decided_ += decided ? 1 : 0;
    if (++tests_ < kWindow) return;
    const double saved = static_cast<double>(decided_) * mean_traversal();
    if (spent_ > saved) paused_ = kPause;
    tests_ = 0;
    decided_ = 0;
    spent_ = 0.0;
  }

  /// A traversal ran (the test was skipped or did not decide).
  void traversed(std::uint64_t sphere_rejects, std::uint64_t box_tests, std::uint64_t triangle_tests) {
    const double cost = kTraversal + kSphereReject * static_cast<double>(sphere_rejects) +
                        kBoxTest * static_cast<double>(box_tests) + kTriangleTest * static_cast<double>(triangle_tests);
    // A running mean over about the last 256 traversals.
    traversals_ = traversals_ < 256 ? traversals_ + 1 : 256;
    mean_ += (cost - mean_) / traversals_;
  }

  double mean_traversal() const { return traversals_ > 0 ? mean_ : kTraversal; }

 private:
  int paused_ = 0;
  int tests_ = 0;
  int decided_ = 0;
  double spent_ = 0.0;
  double mean_ = 0.0;
  int traversals_ = 0;
};

}  // namespace nncd::detail
