// Counts heap allocations in this test executable, to check that a block's
// output(), derivatives() and update() allocate nothing. It replaces malloc,
// calloc, realloc and the aligned allocators with glibc's own ones plus a
// counter (operator new and Eigen both go through malloc). Unavailable under
// sanitizers, which replace the allocator themselves.
#pragma once

namespace aidrive::test {

bool allocation_counting_available();

/// Counts the allocations made while it is alive (in any thread).
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long count() const;
};

}  // namespace aidrive::test
