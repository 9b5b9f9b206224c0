#pragma once
// What a planner returns: whether it solved the problem, the path (states,
// start first, goal last) and its cost (the sum of the space's distances
// between consecutive states), and the size of what it built. Timing and
// counts are the profiler's business (profile/), not the result's.

#include <cstddef>
#include <limits>
#include <vector>

namespace nncd {

struct PlannerResult {
  bool solved = false;
  double cost = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> path;
  std::size_t vertices = 0;  // roadmap / tree vertices, start and goal included
  std::size_t edges = 0;     // edges kept (the planner documents which)
  double radius = 0;         // the R-NN radius used; 0 for K-NN
  std::size_t k = 0;         // the K-NN k used; 0 for R-NN
};

}  // namespace nncd
