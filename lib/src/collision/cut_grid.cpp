#include "cut_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace nncd::detail {

namespace {

// A start cut of fewer nodes saves a walk of a few levels, on a world whose
// traversal is short anyway: not worth a grid.
constexpr std::size_t kMinCut = 64;

// Cells start at half the robot's root radius (a query then lists little
// beyond what its sphere reaches) and grow while the grid is over budget.
constexpr double kCellPerRadius = 0.5;
constexpr double kCellGrowth = 1.5;
constexpr int kMaxGrowths = 8;

// Budget: a listed node costs 15-50 ns to build (x86-64, measured on the
// problems of data/ and the scenarios), so up to 64 a world triangle keeps
// the grid within about a fifth of FCL's own model building (about 5 us a
// triangle); a small world may still list 64K (1-3 ms); at most 2M listed
// nodes. Cells, 4 bytes each like a listed node, are at most as many as
// listed nodes.
constexpr double kEntriesPerTriangle = 64.0;
constexpr double kMinEntries = 6.4e4;
constexpr double kMaxEntries = 2e6;

// The start cut: the topmost nodes of b at which FCL's rule splits a's root
// rather than b's node (b's node a leaf, or smaller than a's root), in the
// order of a left-first walk.
std::vector<int> start_cut(const ObbHierarchy& a, const ObbHierarchy& b) {
  const double robot = a.boxes[0].size;
  std::vector<int> cut, stack{0};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const ObbHierarchy::Box& box = b.boxes[n];
    if (box.leaf() || robot > box.size) {
      cut.push_back(n);
      continue;
    }
    stack.push_back(box.first_child + 1);  // the left child is walked first
    stack.push_back(box.first_child);
  }
  return cut;
}

}  // namespace

std::optional<CutGrid> CutGrid::build(const ObbHierarchy& a, const ObbHierarchy& b, double slack) {
  if (a.boxes.empty() || b.boxes.empty()) return std::nullopt;
  const std::vector<int> cut = start_cut(a, b);
  if (cut.size() < kMinCut) return std::nullopt;
  const double root = a.spheres[0].radius;
  if (!(root > 0.0)) return std::nullopt;
  // Meshes are read with finite coordinates only (io/mesh_io.hpp); made-up
  // hierarchies are checked too, since the casts below need finite sizes.
  for (int n : cut)
    if (!b.spheres[n].centre.allFinite() || !b.boxes[n].extent.allFinite() || !b.boxes[n].axis.allFinite())
      return std::nullopt;
  // A root centre farther than this from a node's box keeps the robot's
  // root sphere off that box, and so every robot triangle (inside the root
  // box, inside the sphere) off every world triangle below the node (inside
  // its box): no pair below (root, node) can touch. The terms past `root`
  // are room for rounding (of the boxes as FCL fits them, of the mapped
  // centre), not FCL's box-test tolerance: a pair that tolerance lets
  // through holds no touching triangles either. Listed by boxes rather than
  // by spheres: a large flat leaf (a wall's triangle) reaches the cells of
  // a slab, not of a ball.
  auto reach = [&](int n) { return root + 1e-6 * (root + b.boxes[n].extent.sum()) + 2.0 * slack; };
  // Each node's box, as an axis-aligned box about its centre.
  std::vector<Vec3> half(cut.size());
  Eigen::AlignedBox3d region;
  for (std::size_t i = 0; i < cut.size(); ++i) {
    const ObbHierarchy::Box& box = b.boxes[cut[i]];
    half[i] = box.axis.cwiseAbs() * box.extent + Vec3::Constant(reach(cut[i]));
    region.extend(b.spheres[cut[i]].centre - half[i]);
    region.extend(b.spheres[cut[i]].centre + half[i]);
  }
  if (!region.sizes().allFinite()) return std::nullopt;
  const double budget =
      std::clamp(kEntriesPerTriangle * static_cast<double>(b.triangles.size()), kMinEntries, kMaxEntries);

  CutGrid grid;
  grid.cut_size_ = cut.size();
  grid.origin_ = region.min();
  struct Listing {
    std::uint32_t cell;
    float closeness;  // as the collider orders pairs: centre distance^2 over radius sum^2
    int node;
  };
  std::vector<Listing> listed;
  double cell = kCellPerRadius * root;
  for (int growth = 0;; ++growth, cell *= kCellGrowth) {
    if (growth > kMaxGrowths) return std::nullopt;
    const Vec3 dims = (region.sizes() / cell).array().ceil().max(1.0);
    if (dims.prod() > budget) continue;
    for (int k = 0; k < 3; ++k) grid.dims_[k] = static_cast<std::int64_t>(dims[k]);
    grid.inverse_cell_ = 1.0 / cell;
    // A cell lists the node when its centre is within reach plus half the
    // cell's diagonal of the box: then so is every point of the cell.
    const double half_diagonal = 0.5 * std::sqrt(3.0) * cell;
    // The cells the nodes will reach, about (the volume of each box grown
    // by the reach, by Steiner's formula, over a cell's): a grid that is
    // surely over budget is not built to find out.
    double estimate = 0.0;
    for (int n : cut) {
      const Vec3 e = 2.0 * b.boxes[n].extent;
      const double rho = reach(n) + half_diagonal;
      estimate += e.prod() + 2.0 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x()) * rho +
                  std::numbers::pi * e.sum() * rho * rho + 4.0 / 3.0 * std::numbers::pi * rho * rho * rho;
    }
    estimate /= cell * cell * cell;
    if (estimate > 1.5 * budget) continue;
    listed.clear();
    listed.reserve(static_cast<std::size_t>(std::min(1.2 * estimate, budget)) + 1);
    bool within = true;
    for (std::size_t i = 0; i < cut.size() && within; ++i) {
      const int n = cut[i];
      const Vec3& c = b.spheres[n].centre;
      const ObbHierarchy::Box& box = b.boxes[n];
      const double r = reach(n) + half_diagonal;
      const double radii = root + b.spheres[n].radius;
      std::int64_t lo[3], hi[3];
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::clamp<std::int64_t>(std::floor((c[k] - half[i][k] - half_diagonal - grid.origin_[k]) / cell), 0,
                                         grid.dims_[k] - 1);
        hi[k] = std::clamp<std::int64_t>(std::floor((c[k] + half[i][k] + half_diagonal - grid.origin_[k]) / cell), 0,
                                         grid.dims_[k] - 1);
      }
      // Cell centres relative to the node's centre, in the box's frame,
      // stepped one cell at a time along each grid axis.
      const Eigen::Matrix3d step = cell * box.axis.transpose();
      const Vec3 first_world = grid.origin_ + cell * Vec3(lo[0] + 0.5, lo[1] + 0.5, lo[2] + 0.5) - c;
      const Vec3 first = box.axis.transpose() * first_world;
      for (std::int64_t z = lo[2]; z <= hi[2] && within; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1] && within; ++y) {
          Vec3 local = first + double(z - lo[2]) * step.col(2) + double(y - lo[1]) * step.col(1);
          Vec3 offset = first_world + cell * Vec3(0.0, double(y - lo[1]), double(z - lo[2]));
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x, local += step.col(0), offset.x() += cell) {
            if ((local.cwiseAbs() - box.extent).cwiseMax(0.0).squaredNorm() > r * r) continue;
            const auto at = static_cast<std::uint32_t>((z * grid.dims_[1] + y) * grid.dims_[0] + x);
            listed.push_back({at, static_cast<float>(offset.squaredNorm() / (radii * radii)), n});
            if (static_cast<double>(listed.size()) > budget) within = false;
          }
        }
    }
    if (!within) continue;
    // By cell (a counting sort), then each cell's nodes closest first for
    // their size to a robot centred in the cell, as the collider orders two
    // children: a query in contact then meets a touching pair soon.
    const auto cells = static_cast<std::size_t>(dims.prod());
    grid.offsets_.assign(cells + 1, 0);
    for (const Listing& l : listed) ++grid.offsets_[l.cell + 1];
    for (std::size_t i = 0; i < cells; ++i) {
      grid.longest_ = std::max<std::size_t>(grid.longest_, grid.offsets_[i + 1]);
      grid.offsets_[i + 1] += grid.offsets_[i];
    }
    std::vector<std::pair<float, int>> order(listed.size());
    std::vector<std::uint32_t> next(grid.offsets_.begin(), grid.offsets_.end() - 1);
    for (const Listing& l : listed) order[next[l.cell]++] = {l.closeness, l.node};
    grid.nodes_.resize(listed.size());
    for (std::size_t i = 0; i < cells; ++i) {
      const auto begin = order.begin() + grid.offsets_[i], end = order.begin() + grid.offsets_[i + 1];
      std::sort(begin, end);
      for (auto it = begin; it != end; ++it) grid.nodes_[static_cast<std::size_t>(it - order.begin())] = it->second;
    }
    return grid;
  }
}

}  // namespace nncd::detail
