// Counts every global operator new in the process (the test binary that includes
// allocation_counter.cpp replaces them). Used to prove a code path allocation-free.
#pragma once

#include <atomic>
#include <cstddef>

namespace fsw::test {

std::size_t allocation_count();

// Counts allocations made while alive (the counter is process-wide: keep other threads idle).
class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()) {}
  std::size_t allocations() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace fsw::test
