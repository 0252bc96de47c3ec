// Heap-allocation trap for tests. The test binary replaces the global operator new/delete family
// and (outside AddressSanitizer builds, whose runtime owns malloc) malloc, calloc, realloc, free,
// aligned_alloc, posix_memalign and memalign at link time. While a NoAllocationScope is alive,
// every allocation through any of them is counted; the scope reports the count.
//
//   trajmicro::test::NoAllocationScope guard;
//   run_forward(...);
//   EXPECT_EQ(guard.allocations(), 0u);
#pragma once

#include <cstddef>

namespace trajmicro::test {

// True when malloc & co. are trapped too (false under ASan, where only operator new is).
bool malloc_family_trapped();

class NoAllocationScope {
 public:
  NoAllocationScope();
  ~NoAllocationScope();
  NoAllocationScope(const NoAllocationScope&) = delete;
  NoAllocationScope& operator=(const NoAllocationScope&) = delete;
  // Allocations counted since this scope began.
  std::size_t allocations() const;

 private:
  std::size_t start_count_;
};

}  // namespace trajmicro::test
