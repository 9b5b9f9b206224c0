#include "nncd/nn/scan_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <stdexcept>

namespace nncd {

namespace scan_kernels {

using Columns = const std::vector<double>*;  // an atom's first column; the others follow

// Each kernel adds one atom's bound for states [start, start + n) to out[0,
// n) (first: stores it), reading the atom's columns from `cols`. Written as
// plain loops over contiguous columns, which GCC vectorises; each is
// compiled twice, for baseline x86-64 (SSE2) and for AVX2, and the loader
// picks.
#define NNCD_SCAN_KERNEL __attribute__((target_clones("avx2", "default")))

// A Euclidean block's distance (L2 or L1), or its squared L2 distance (a
// lone L2 atom's key, weight^2 times the sum: no square root): inlined into
// each kernel below, and so compiled for its target.
enum class Reduce { kL2, kL1, kSquaredL2 };

template <Reduce kReduce>
[[gnu::always_inline]] inline void euclidean(Columns cols, int dim, std::size_t start, const double* q, double weight,
                                             std::size_t n, bool first, double* __restrict out) {
  constexpr bool kL1 = kReduce == Reduce::kL1;
  const auto store = [&](std::size_t j, double sum) {
    if constexpr (kReduce == Reduce::kSquaredL2)
      out[j] = weight * weight * sum;
    else
      out[j] = (first ? 0.0 : out[j]) + weight * (kL1 ? sum : std::sqrt(sum));
  };
  // A block of states at a time, its sums in vectors of four
  // held in registers across the coordinates (left to itself, GCC
  // vectorises across the coordinates instead, with a gather per state);
  // each sum in coordinate order, as the space's distance takes it.
  // (Vector values stay local: passing one to a function, a lambda
  // included, would change the baseline build's ABI.)
  using Vec = double __attribute__((vector_size(32)));
  constexpr std::size_t kBlock = 16;  // four vectors: four sums in flight, not one add's latency at a time
  std::size_t j = 0;
  for (; j + kBlock <= n; j += kBlock) {
    Vec sum[4] = {};
    for (int c = 0; c < dim; ++c) {
      const double* col = cols[c].data() + start + j;
      for (int v = 0; v < 4; ++v) {
        Vec x;
        std::memcpy(&x, col + 4 * v, sizeof x);
        x -= q[c];
        if constexpr (kL1)
          sum[v] += x < 0.0 ? -x : x;
        else
          sum[v] += x * x;
      }
    }
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 4; ++k) store(j + 4 * v + k, sum[v][k]);
  }
  for (; j < n; ++j) {
    double sum = 0.0;
    for (int c = 0; c < dim; ++c) {
      const double diff = cols[c][start + j] - q[c];
      sum += kL1 ? std::abs(diff) : diff * diff;
    }
    store(j, sum);
  }
}

NNCD_SCAN_KERNEL void euclidean_l2(Columns cols, int dim, std::size_t start, const double* q, double weight,
                                   std::size_t n, bool first, double* __restrict out) {
  euclidean<Reduce::kL2>(cols, dim, start, q, weight, n, first, out);
}

NNCD_SCAN_KERNEL void euclidean_l2_squared(Columns cols, int dim, std::size_t start, const double* q, double weight,
                                           std::size_t n, double* __restrict out) {
  euclidean<Reduce::kSquaredL2>(cols, dim, start, q, weight, n, true, out);
}

NNCD_SCAN_KERNEL void euclidean_l1(Columns cols, int dim, std::size_t start, const double* q, double weight,
                                   std::size_t n, bool first, double* __restrict out) {
  euclidean<Reduce::kL1>(cols, dim, start, q, weight, n, first, out);
}

NNCD_SCAN_KERNEL void so2(Columns cols, std::size_t start, const double* q, double weight, std::size_t n, bool first,
                          double* __restrict out) {
  const double* __restrict col = cols[0].data() + start;
  const double qc = q[0];
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  for (std::size_t j = 0; j < n; ++j) {
    const double diff = std::abs(col[j] - qc);
    const double d = diff > std::numbers::pi ? kTwoPi - diff : diff;
    out[j] = (first ? 0.0 : out[j]) + weight * d;
  }
}

// The chord 2 sin(theta / 2) = sqrt(2 (1 - cos theta)) <= theta, with
// cos theta = |q1.q2| as SO3::distance() takes it (clamped to 1).
NNCD_SCAN_KERNEL void so3_chord(Columns cols, std::size_t start, const double* q, double weight, std::size_t n,
                                bool first, double* __restrict out) {
  const double* __restrict x = cols[0].data() + start;
  const double* __restrict y = cols[1].data() + start;
  const double* __restrict z = cols[2].data() + start;
  const double* __restrict w = cols[3].data() + start;
  const double qx = q[0], qy = q[1], qz = q[2], qw = q[3];
  for (std::size_t j = 0; j < n; ++j) {
    const double cosine = std::min(1.0, std::abs(x[j] * qx + y[j] * qy + z[j] * qz + w[j] * qw));
    out[j] = (first ? 0.0 : out[j]) + weight * std::sqrt(2.0 * (1.0 - cosine));
  }
}

// Bit j set where keys[j] <= limit: a full chunk is compared four keys a
// compare, with no branch per key (a branch per key was half of auto's
// k-NN scan in R^8, the kept keys being few and anywhere).
NNCD_SCAN_KERNEL std::uint64_t chunk_at_most(const double* __restrict keys, double limit) {
  std::uint64_t mask = 0;
  for (std::size_t j = 0; j < ScanBounds::kChunk; ++j) mask |= std::uint64_t(keys[j] <= limit) << j;
  return mask;
}

#undef NNCD_SCAN_KERNEL

}  // namespace scan_kernels

ScanBounds::ScanBounds(std::vector<Atom> atoms)
    : atoms_(std::move(atoms)), squared_(atoms_.size() == 1 && atoms_[0].kind == AtomKind::kEuclideanL2) {
  columns_.resize(static_cast<std::size_t>(state_size_of(atoms_)));
  for (const Atom& atom : atoms_)
    // acos and the chord agree to ~1e-8 only: near theta = 0 a rounding of
    // 1e-16 in the cosine moves the chord by up to sqrt(2e-16) rad.
    if (atom.kind == AtomKind::kSO3) absolute_slack_ += atom.weight * 1e-7;
}

void ScanBounds::push_back(const double* state) {
  for (std::size_t c = 0; c < columns_.size(); ++c) columns_[c].push_back(state[c]);
  ++size_;
}

void ScanBounds::swap_remove(std::size_t slot) {
  if (slot >= size_) throw std::out_of_range("ScanBounds::swap_remove: no such slot");
  for (std::vector<double>& column : columns_) {
    column[slot] = column.back();
    column.pop_back();
  }
  --size_;
}

void ScanBounds::clear() {
  for (std::vector<double>& column : columns_) column.clear();
  size_ = 0;
}

void ScanBounds::chunk_bounds(const double* q, std::size_t start, std::size_t n, double* out) const {
  if (squared_) {
    const Atom& atom = atoms_[0];
    return scan_kernels::euclidean_l2_squared(columns_.data() + atom.offset, atom.dim, start, q + atom.offset,
                                              atom.weight, n, out);
  }
  bool first = true;
  for (const Atom& atom : atoms_) {
    const scan_kernels::Columns cols = columns_.data() + atom.offset;
    const double* qa = q + atom.offset;
    switch (atom.kind) {
      case AtomKind::kEuclideanL2:
        scan_kernels::euclidean_l2(cols, atom.dim, start, qa, atom.weight, n, first, out);
        break;
      case AtomKind::kEuclideanL1:
        scan_kernels::euclidean_l1(cols, atom.dim, start, qa, atom.weight, n, first, out);
        break;
      case AtomKind::kSO2:
        scan_kernels::so2(cols, start, qa, atom.weight, n, first, out);
        break;
      case AtomKind::kSO3:
        scan_kernels::so3_chord(cols, start, qa, atom.weight, n, first, out);
        break;
    }
    first = false;
  }
  if (first) std::fill(out, out + n, 0.0);  // no atoms: no bound
}

std::uint64_t ScanBounds::at_most(const double* keys, std::size_t n, double limit) {
  if (n == kChunk) return scan_kernels::chunk_at_most(keys, limit);
  std::uint64_t mask = 0;
  for (std::size_t j = 0; j < n; ++j) mask |= std::uint64_t(keys[j] <= limit) << j;
  return mask;
}

void ScanBounds::lower_bounds(const double* q, double* out) const {
  for (std::size_t start = 0; start < size_; start += kChunk)
    chunk_bounds(q, start, std::min(kChunk, size_ - start), out + start);
}

}  // namespace nncd
