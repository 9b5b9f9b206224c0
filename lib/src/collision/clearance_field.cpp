#include "nncd/collision/clearance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <list>
#include <mutex>
#include <numbers>
#include <tuple>
#include <utility>

namespace nncd {

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Closest point by Voronoi regions (Ericson, Real-Time Collision
  // Detection, 5.1.5); degenerate triangles fall into the edge cases.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double den = d1 - d3;
    const double v = den > 0.0 ? d1 / den : 0.0;
    return (p - (a + v * ab)).norm();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double den = d2 - d6;
    const double w = den > 0.0 ? d2 / den : 0.0;
    return (p - (a + w * ac)).norm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double den = (d4 - d3) + (d5 - d6);
    const double w = den > 0.0 ? (d4 - d3) / den : 0.0;
    return (p - (b + w * (c - b))).norm();
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // A degenerate triangle whose regions above did not catch p: the
    // nearest of its three edges.
    auto segment = [&](const Vec3& s, const Vec3& e) {
      const Vec3 d = e - s;
      const double len2 = d.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((p - s).dot(d) / len2, 0.0, 1.0) : 0.0;
      return (p - (s + t * d)).norm();
    };
    return std::min({segment(a, b), segment(b, c), segment(c, a)});
  }
  const double v = vb / sum, w = vc / sum;
  return (p - (a + v * ab + w * ac)).norm();
}

int mesh_components(const TriangleMesh& mesh, std::vector<int>& component) {
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::vector<int> label(mesh.vertices.size(), -1);
  int count = 0;
  component.assign(mesh.triangles.size(), 0);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const std::uint32_t root = find(mesh.triangles[i][0]);
    if (label[root] < 0) label[root] = count++;
    component[i] = label[root];
  }
  return count;
}

std::vector<bool> closed_components(const TriangleMesh& mesh, const std::vector<int>& component, int count) {
  // One sort of every edge (keyed by component) instead of one pass over
  // the mesh per component: a CAD world has thousands of components.
  struct Edge {
    int component;
    std::uint32_t a, b;
    auto key() const { return std::tuple(component, a, b); }
  };
  std::vector<Edge> edges;
  edges.reserve(3 * mesh.triangles.size());
  std::vector<bool> closed(static_cast<std::size_t>(count), true);
  std::vector<bool> seen(static_cast<std::size_t>(count), false);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const int c = component[i];
    seen[c] = true;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) closed[c] = false;  // a degenerate triangle
      edges.push_back({c, std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.key() < y.key(); });
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].key() == edges[i].key()) ++j;
    if (j - i != 2) closed[edges[i].component] = false;
    i = j;
  }
  for (int c = 0; c < count; ++c) closed[c] = closed[c] && seen[c];
  return closed;
}

namespace {

// Marks the grid vertices inside each closed component by the parity of the
// crossings of lines along x (each line nudged off the grid by an
// irrational fraction of a cell, so that it meets no edge or vertex of the
// mesh exactly; the nudge matters only within that distance of the surface,
// where the field never answers a side).
std::vector<bool> inside_closed_parts(const TriangleMesh& world, const Vec3& origin, double spacing, const int dims[3],
                                      bool& any_closed) {
  std::vector<int> component;
  const int components = mesh_components(world, component);
  const std::vector<bool> closed = closed_components(world, component, components);
  any_closed = std::find(closed.begin(), closed.end(), true) != closed.end();
  const std::size_t total = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  std::vector<bool> inside(total, false);
  if (!any_closed) return inside;

  const double dy = spacing * 1.2345678e-6 * std::numbers::sqrt2, dz = spacing * 0.8765432e-6 * std::numbers::pi;
  // Crossings per line: (x, component).
  std::vector<std::vector<std::pair<double, int>>> crossings(static_cast<std::size_t>(dims[1]) * dims[2]);
  for (std::size_t i = 0; i < world.triangles.size(); ++i) {
    if (!closed[component[i]]) continue;
    const auto& t = world.triangles[i];
    const Vec3 &a = world.vertices[t[0]], &b = world.vertices[t[1]], &c = world.vertices[t[2]];
    const double det = (b.y() - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (b.z() - a.z());
    if (det == 0.0) continue;  // parallel to x: a line along x never crosses it
    const double ylo = std::min({a.y(), b.y(), c.y()}), yhi = std::max({a.y(), b.y(), c.y()});
    const double zlo = std::min({a.z(), b.z(), c.z()}), zhi = std::max({a.z(), b.z(), c.z()});
    const int j0 = std::max(0, static_cast<int>(std::floor((ylo - origin.y() - dy) / spacing)));
    const int j1 = std::min(dims[1] - 1, static_cast<int>(std::ceil((yhi - origin.y() - dy) / spacing)));
    const int k0 = std::max(0, static_cast<int>(std::floor((zlo - origin.z() - dz) / spacing)));
    const int k1 = std::min(dims[2] - 1, static_cast<int>(std::ceil((zhi - origin.z() - dz) / spacing)));
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j) {
        const double y = origin.y() + j * spacing + dy, z = origin.z() + k * spacing + dz;
        // Barycentric coordinates of (y, z) in the projected triangle.
        const double u = ((y - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (z - a.z())) / det;
        const double v = ((b.y() - a.y()) * (z - a.z()) - (y - a.y()) * (b.z() - a.z())) / det;
        if (u < 0.0 || v < 0.0 || u + v > 1.0) continue;
        const double x = a.x() + u * (b.x() - a.x()) + v * (c.x() - a.x());
        crossings[static_cast<std::size_t>(k) * dims[1] + j].emplace_back(x, component[i]);
      }
  }
  std::vector<int> parity(static_cast<std::size_t>(components));
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j) {
      auto& line = crossings[static_cast<std::size_t>(k) * dims[1] + j];
      if (line.empty()) continue;
      std::sort(line.begin(), line.end());
      std::fill(parity.begin(), parity.end(), 0);
      int odd = 0;  // components the line is inside of
      std::size_t next = 0;
      for (int i = 0; i < dims[0]; ++i) {
        const double x = origin.x() + i * spacing;
        for (; next < line.size() && line[next].first < x; ++next) {
          int& p = parity[line[next].second];
          odd += p ? -1 : 1;
          p ^= 1;
        }
        inside[(static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i] = odd > 0;
      }
    }
  return inside;
}

// Squared distances, in cells, from every vertex to the nearest vertex
// whose value is 0 (others kUnreached), in place: Felzenszwalb and
// Huttenlocher's lower envelope of parabolas, one pass per axis.
constexpr float kUnreached = 1e30f;

void distance_transform_1d(const float* f, float* out, int n, std::vector<int>& v, std::vector<double>& z) {
  // Only reached vertices enter the envelope: every value it compares is
  // then a sum of squared integers, exact in double, so the envelope, and
  // with it the lower bound built on it, is exact.
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  constexpr double inf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(f[q] < kUnreached)) continue;
    double s = -inf;
    while (k >= 0) {
      const int p = v[k];
      s = ((double(f[q]) + double(q) * q) - (double(f[p]) + double(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    if (k < 0) s = -inf;
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  if (k < 0) {
    std::fill(out, out + n, kUnreached);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = q - v[k];
    out[q] = static_cast<float>(d * d + f[v[k]]);
  }
}

void squared_distance_transform(std::vector<float>& grid, const int dims[3]) {
  const int longest = std::max({dims[0], dims[1], dims[2]});
  std::vector<float> line(static_cast<std::size_t>(longest)), out(static_cast<std::size_t>(longest));
  std::vector<int> v;
  std::vector<double> z;
  const std::size_t stride[3] = {1, static_cast<std::size_t>(dims[0]),
                                 static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1])};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (int j = 0; j < dims[a2]; ++j)
      for (int i = 0; i < dims[a1]; ++i) {
        const std::size_t base = static_cast<std::size_t>(i) * stride[a1] + static_cast<std::size_t>(j) * stride[a2];
        const int n = dims[axis];
        for (int q = 0; q < n; ++q) line[q] = grid[base + static_cast<std::size_t>(q) * stride[axis]];
        distance_transform_1d(line.data(), out.data(), n, v, z);
        for (int q = 0; q < n; ++q) grid[base + static_cast<std::size_t>(q) * stride[axis]] = out[q];
      }
  }
}

}  // namespace

ClearanceField::ClearanceField(const TriangleMesh& world, const Eigen::AlignedBox3d& region, int cells, double cap) {
  if (world.empty()) {
    empty_world_ = true;
    return;
  }
  const Vec3 size = region.sizes();
  const double longest = size.maxCoeff();
  if (!(longest > 0.0) || cells < 1 || !(cap > 0.0)) return;  // degenerate: clears nothing
  spacing_ = longest / cells;
  inv_spacing_ = 1.0 / spacing_;
  cap_ = cap;
  origin_ = region.min();
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::ceil(size[a] * inv_spacing_)) + 1;
  const std::size_t total = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  // Exact distances within a band about the surface: each triangle updates
  // the vertices within `band` of its box, so every distance below `band` is
  // found, by the triangle that attains it. Two cells where that costs at
  // most kBandWork vertex visits, else one (the band must only hold the
  // seeds below, which lie within half a diagonal): large triangles on a
  // fine grid would otherwise cost seconds.
  constexpr double kBandWork = 4e6;
  const auto band_work = [&](double band) {
    double work = 0.0;
    for (const auto& t : world.triangles) {
      const Vec3 &a = world.vertices[t[0]], &b = world.vertices[t[1]], &c = world.vertices[t[2]];
      const Vec3 size = a.cwiseMax(b).cwiseMax(c) - a.cwiseMin(b).cwiseMin(c);
      work += ((size.array() + 2.0 * band) * inv_spacing_ + 1.0).prod();
    }
    return work;
  };
  const double band = band_work(2.0 * spacing_) <= kBandWork ? 2.0 * spacing_ : spacing_;
  std::vector<double> exact(total, band);
  for (const auto& t : world.triangles) {
    const Vec3 &a = world.vertices[t[0]], &b = world.vertices[t[1]], &c = world.vertices[t[2]];
    const Vec3 tlo = a.cwiseMin(b).cwiseMin(c), thi = a.cwiseMax(b).cwiseMax(c);
    const Vec3 lo = tlo.array() - band;
    const Vec3 hi = thi.array() + band;
    int from[3], to[3];
    for (int k = 0; k < 3; ++k) {
      from[k] = std::max(0, static_cast<int>(std::floor((lo[k] - origin_[k]) * inv_spacing_)));
      to[k] = std::min(dims_[k] - 1, static_cast<int>(std::ceil((hi[k] - origin_[k]) * inv_spacing_)));
    }
    for (int z = from[2]; z <= to[2]; ++z)
      for (int y = from[1]; y <= to[1]; ++y)
        for (int x = from[0]; x <= to[0]; ++x) {
          const Vec3 g = origin_ + spacing_ * Vec3(x, y, z);
          double& slot = exact[(static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x];
          // The triangle's box is no nearer than the triangle: skip what
          // it cannot improve (most vertices, once a near triangle is in).
          const Vec3 out = (tlo - g).cwiseMax(g - thi).cwiseMax(0.0);
          if (out.squaredNorm() >= slot * slot) continue;
          slot = std::min(slot, point_triangle_distance(g, a, b, c));
        }
  }
  // Beyond the band, a lower bound from the seeds, the vertices within
  // half a cell diagonal h of the surface: every surface point p has a
  // seed b with |p - b| <= h (the nearest vertex of p's cell), so for any
  // vertex v, d(v) = |v - p*| >= |v - b| - h >= (distance to the nearest
  // seed) - h. One exact Euclidean distance transform gives the latter for
  // every vertex in O(vertices), where exact distances up to a cap of many
  // cells would cost O(triangles x cap^3) (seconds on a 40k-triangle world).
  const double h = 0.5 * std::sqrt(3.0) * spacing_;
  // Squared distances in cells are integers below 2^24: exact in float.
  std::vector<float> seeds(total);
  for (std::size_t i = 0; i < total; ++i) seeds[i] = exact[i] <= h ? 0.0f : kUnreached;
  squared_distance_transform(seeds, dims_);
  for (std::size_t i = 0; i < total; ++i)
    if (!(exact[i] < band)) exact[i] = std::max(band, std::sqrt(double(seeds[i])) * spacing_ - h);
  const std::vector<bool> inside = inside_closed_parts(world, origin_, spacing_, dims_, has_solids_);
  values_.resize(total);
  unit_ = cap / 32767.0;
  for (std::size_t i = 0; i < total; ++i) {
    // Rounded down, and one unit less for the rounding of the product back.
    const double units = std::max(0.0, std::floor(std::min(exact[i], cap) / unit_) - 1.0);
    const auto q = static_cast<std::int16_t>(units);
    values_[i] = inside[i] ? static_cast<std::int16_t>(-q) : q;
  }
  // Rounding in the distances, the vertex positions and the caller's
  // transforms is relative to the size of the scene; this absorbs it.
  // The nudge of the parity lines is the other (see inside_closed_parts).
  slack_ = 1e-9 * (region.diagonal().norm() + region.min().norm() + region.max().norm()) + 4e-6 * spacing_;
}

namespace {

struct FieldKey {
  TriangleMesh world;
  Eigen::AlignedBox3d region;
  int cells;
  double cap;

  bool is(const TriangleMesh& w, const Eigen::AlignedBox3d& r, int c, double k) const {
    return cells == c && cap == k && region.min() == r.min() && region.max() == r.max() &&
           world.vertices == w.vertices && world.triangles == w.triangles;
  }
};

// A few entries: a process works on one or two worlds at a time (a test
// binary walks through scenarios one after the other).
struct FieldCache {
  std::mutex mutex;
  std::list<std::pair<FieldKey, std::shared_ptr<const ClearanceField>>> recent;  // most recent first
};

FieldCache& field_cache() {
  static FieldCache cache;
  return cache;
}

}  // namespace

void clear_shared_clearance_fields() {
  FieldCache& cache = field_cache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  cache.recent.clear();
}

std::shared_ptr<const ClearanceField> shared_clearance_field(const TriangleMesh& world,
                                                             const Eigen::AlignedBox3d& region, int cells, double cap) {
  constexpr std::size_t kKept = 4;
  FieldCache& cache = field_cache();
  auto& recent = cache.recent;
  std::lock_guard<std::mutex> lock(cache.mutex);
  for (auto it = recent.begin(); it != recent.end(); ++it)
    if (it->first.is(world, region, cells, cap)) {
      recent.splice(recent.begin(), recent, it);
      return recent.front().second;
    }
  auto field = std::make_shared<const ClearanceField>(world, region, cells, cap);
  recent.emplace_front(FieldKey{world, region, cells, cap}, field);
  if (recent.size() > kKept) recent.pop_back();
  return field;
}

}  // namespace nncd
