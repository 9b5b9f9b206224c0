// sectioned_copies(): l copies of a one-robot problem, each in its own
// section of the world (scenario/sectioned_copies.hpp says how).

#include "nncd/scenario/sectioned_copies.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/core/rng.hpp"

namespace nncd {
namespace {

constexpr int kAttempts = 20000;  // draws per start or goal before giving up

struct Section {
  std::array<double, 3> lower{}, upper{};
  std::array<int, 2> cut{};  // the two axes the grid cuts
};

// The grid over the box's two longest translation axes (`axes` of them: 2 or 3).
std::vector<Section> sections(const Problem& one, int copies, int axes) {
  const auto side = [&](int k) {
    return one.upper[static_cast<std::size_t>(k)] - one.lower[static_cast<std::size_t>(k)];
  };
  // The longest axis, then the longest of the others (the first on ties).
  int a = 0;
  for (int k = 1; k < axes; ++k)
    if (side(k) > side(a)) a = k;
  int b = a == 0 ? 1 : 0;
  for (int k = 0; k < axes; ++k)
    if (k != a && side(k) > side(b)) b = k;
  // rows x columns = copies exactly (the sections tile the box), the
  // factorisation whose sections are closest to square.
  int rows = 1;
  double best = std::numeric_limits<double>::infinity();
  for (int r = 1; r <= copies; ++r) {
    if (copies % r != 0) continue;
    const double skew = std::abs(std::log((side(a) * r) / (side(b) * (copies / r))));
    if (skew < best - 1e-12) best = skew, rows = r;
  }
  const int columns = copies / rows;
  std::vector<Section> out;
  for (int i = 0; i < copies; ++i) {
    Section s;
    for (std::size_t k = 0; k < static_cast<std::size_t>(axes); ++k) {
      s.lower[k] = one.lower[k];
      s.upper[k] = one.upper[k];
    }
    const int column = i % columns, row = i / columns;
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    s.lower[ua] = one.lower[ua] + side(a) * column / columns;
    s.upper[ua] = one.lower[ua] + side(a) * (column + 1) / columns;
    s.lower[ub] = one.lower[ub] + side(b) * row / rows;
    s.upper[ub] = one.lower[ub] + side(b) * (row + 1) / rows;
    s.cut = {a, b};
    out.push_back(s);
  }
  return out;
}

}  // namespace

Problem sectioned_copies(const Problem& one, const SectionedCopies& params) {
  const std::string what = "problem '" + one.name + "' in " + std::to_string(params.copies) + " sections";
  if (params.copies < 1 || params.copies > SectionedCopies::kMaxCopies)
    throw InputError("copies=" + std::to_string(params.copies) + " is out of range; accepted: 1.." +
                     std::to_string(SectionedCopies::kMaxCopies));
  if (!one.scene || one.scene->robot_count() != 1)
    throw InputError(what + ": expected a rigid-body problem with one robot");
  const Scene& scene = *one.scene;
  const int axes = scene.pose == PoseKind::kPlanar ? 2 : 3;
  const int pose = scene.pose_size();
  const double radius = scene.robots[0].mesh.radius_about(Vec3::Zero());
  const auto checker = one.make_checker();
  Rng rng(params.seed);

  Problem out;
  out.name = one.name + "#copies=" + std::to_string(params.copies) + ",seed=" + std::to_string(params.seed);
  out.lower = one.lower;
  out.upper = one.upper;
  Scene copies = scene;
  copies.robots.assign(static_cast<std::size_t>(params.copies), scene.robots[0]);
  const std::vector<Section> grid = sections(one, params.copies, axes);
  for (int i = 0; i < params.copies; ++i) {
    const Section& s = grid[static_cast<std::size_t>(i)];
    Problem::Box box;
    std::array<double, 3> lo = s.lower, hi = s.upper;
    for (int k = 0; k < axes; ++k) {
      box.lower.push_back(s.lower[static_cast<std::size_t>(k)]);
      box.upper.push_back(s.upper[static_cast<std::size_t>(k)]);
    }
    // Along the cut axes the robot stays wholly inside its section at its
    // start and goal, so no two robots touch there.
    for (const int k : s.cut) {
      lo[static_cast<std::size_t>(k)] += radius;
      hi[static_cast<std::size_t>(k)] -= radius;
      if (!(hi[static_cast<std::size_t>(k)] > lo[static_cast<std::size_t>(k)]))
        throw InputError(what + ": section " + std::to_string(i) + " is narrower than the robot (radius " +
                         format_number(radius) + ") along axis " + std::to_string(k));
    }
    out.robot_bounds.push_back(box);
    double diagonal = 0.0;
    for (std::size_t k = 0; k < static_cast<std::size_t>(axes); ++k) diagonal += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    diagonal = std::sqrt(diagonal);
    // A free pose with the file's rotation (its values after the translation).
    const auto draw = [&](const std::vector<double>& like, const double* away, const char* which) {
      std::vector<double> q(like.begin(), like.end());
      for (int attempt = 0; attempt < kAttempts; ++attempt) {
        for (std::size_t k = 0; k < static_cast<std::size_t>(axes); ++k) q[k] = rng.uniform(lo[k], hi[k]);
        if (away != nullptr) {
          double d2 = 0.0;
          for (int k = 0; k < axes; ++k) {
            const double gap = q[static_cast<std::size_t>(k)] - away[k];
            d2 += gap * gap;
          }
          if (std::sqrt(d2) < 0.5 * diagonal) continue;
        }
        if (checker->valid(q.data())) return q;
      }
      throw InputError(what + ": no free " + which + " found in section " + std::to_string(i) + " in " +
                       std::to_string(kAttempts) + " draws");
    };
    // One copy is the file's own problem, its start and goal kept.
    const bool own = params.copies == 1;
    const std::vector<double> start = own ? one.start : draw(one.start, nullptr, "start");
    const std::vector<double> goal = own ? one.goal : draw(one.goal, start.data(), "goal");
    out.start.insert(out.start.end(), start.begin(), start.begin() + pose);
    out.goal.insert(out.goal.end(), goal.begin(), goal.begin() + pose);
  }
  out.scene = std::move(copies);
  return out;
}

}  // namespace nncd
