#pragma once
// Counts heap allocations in a test binary: alloc_counter.cpp replaces the
// global operator new (every form) with a counting version. Link it into a
// test binary to assert that a hot path allocates nothing.

#include <cstdint>

namespace nncd::test {

/// Global operator new calls (all forms) since the program started.
std::uint64_t allocation_count();

}  // namespace nncd::test
