// Allocation counting for the tests and walker-bench: the global operator new/delete
// (every variant) are replaced, and on glibc malloc, calloc, realloc, memalign,
// aligned_alloc and posix_memalign are interposed too (Eigen's dynamic storage comes from
// malloc, not from operator new).  Under a sanitizer with its own allocator (address,
// thread, memory) nothing is replaced: the sanitizer's allocation hook counts instead.
// Counting is off unless a Scope is alive; off, the cost is one relaxed atomic load per
// allocation.  Single-threaded use.  Link the object library walker_alloc_count
// (tests/CMakeLists.txt) into the executable.
#pragma once

namespace walker::testing::alloc_count {

/// Allocations counted so far (only while counting is on).
long count();
/// True when malloc itself is counted (interposed on glibc, or the sanitizer's hook), so
/// that a count of 0 means something.
bool mallocInterposed();

/// Counts while alive.
class Scope {
 public:
  Scope();
  ~Scope();
  /// Allocations since this scope began.
  long allocations() const;

 private:
  long start_;
};

}  // namespace walker::testing::alloc_count
