#pragma once
// Replaces the global operator new of the test binary that includes this
// (once, in one file) with one that counts allocations while armed, so a
// test can prove that a hot call allocates nothing.

#include <atomic>
#include <cstdlib>
#include <new>

namespace nncd::test {

inline std::atomic<bool> g_count_allocations{false};
inline std::atomic<long> g_allocations{0};

/// Counts the heap allocations `body` makes.
template <class F>
long allocations_during(F&& body) {
  g_allocations = 0;
  g_count_allocations = true;
  body();
  g_count_allocations = false;
  return g_allocations.load();
}

}  // namespace nncd::test

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (nncd::test::g_count_allocations.load(std::memory_order_relaxed))
    nncd::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
