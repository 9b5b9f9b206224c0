#pragma once
// Private to nncd_collision: whether a robot's clearance test is worth its
// cost, decided from what it has cost and saved so far (docs/DESIGN.md,
// "Collision").
//
// The clearance test (the sphere tree against the world's distance grid)
// is exact but not free: each lookup transforms a point and reads a grid of
// up to 2 MB, and near obstacles it looks up many spheres and then gives
// up, and the traversal runs anyway. Where it decides, it saves a traversal
// that is usually a cheap one (a robot far from everything), so the
// traversals that do run are no estimate of what it saved. The gate keeps,
// per robot and over windows of kWindow tests, what the test cost (lookups)
// and, on every kSample-th decided test, what the traversal it replaced
// would have cost (run for the gate alone). Both are in fixed weights of
// counted operations, not measured time: the choice, and so every counter,
// is a pure function of the checks made, the same on every machine and run.
//
// After a window that cost more than it saved the test is skipped for
// kPause checks, then tried again for a window (the robot may have moved to
// open space).

#include <cstdint>

namespace nncd::detail {

class FieldGate {
 public:
  // Weights of one counted operation, about its cost in ns on x86-64 (a
  // lookup often misses the cache; a box test usually stops at one of the
  // first separating axes).
  static constexpr double kLookup = 25.0;
  static constexpr double kSphereReject = 8.0;
  static constexpr double kBoxTest = 40.0;
  static constexpr double kTriangleTest = 60.0;
  static constexpr double kTraversal = 100.0;  // set-up of one traversal (transforms, witness)

  static constexpr int kWindow = 128;  // tests per decision
  static constexpr int kSample = 8;    // every kSample-th decided test is also traversed
  static constexpr int kPause = 2048;  // checks skipped after a losing window

  /// Whether to run the clearance test on this check.
  bool open() {
    if (paused_ > 0) {
      --paused_;
      return false;
    }
    return true;
  }

  /// A clearance test ran: its lookups, and whether it decided. True when
  /// the caller should also run the traversal and report it to measured().
  bool tested(std::uint64_t lookups, bool decided) {
    spent_ += kLookup * static_cast<double>(lookups);
    bool sample = false;
    if (decided) sample = decided_++ % kSample == 0;
    if (++tests_ >= kWindow && !sample) close_window();
    return sample;
  }

  /// The traversal a decided test replaced, run for the gate.
  void measured(std::uint64_t sphere_rejects, std::uint64_t box_tests, std::uint64_t triangle_tests) {
    saved_sample_ += cost(sphere_rejects, box_tests, triangle_tests);
    ++samples_;
    if (tests_ >= kWindow) close_window();
  }

  static double cost(std::uint64_t sphere_rejects, std::uint64_t box_tests, std::uint64_t triangle_tests) {
    return kTraversal + kSphereReject * static_cast<double>(sphere_rejects) +
           kBoxTest * static_cast<double>(box_tests) + kTriangleTest * static_cast<double>(triangle_tests);
  }

 private:
  void close_window() {
    const double saved = samples_ > 0 ? static_cast<double>(decided_) * saved_sample_ / samples_ : 0.0;
    if (spent_ > saved) paused_ = kPause;
    tests_ = 0;
    decided_ = 0;
    samples_ = 0;
    spent_ = 0.0;
    saved_sample_ = 0.0;
  }

  int paused_ = 0;
  int tests_ = 0;
  int decided_ = 0;
  int samples_ = 0;
  double spent_ = 0.0;
  double saved_sample_ = 0.0;
};

}  // namespace nncd::detail
