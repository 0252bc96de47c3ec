// Heap-allocation trap for tests. The test binary replaces the global operator new/delete family
// and (outside AddressSanitizer builds, whose runtime owns malloc) malloc, calloc, realloc, free,
// aligned_alloc, posix_memalign and memalign at link time. While a NoAllocationScope is alive,
// every allocation through any of them is counted; the scope reports the count. Outside ASan
// builds the live heap bytes are tracked too, and a HeapPeakScope reports their high-water mark.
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

// The most heap bytes in use at once since the scope began, beyond those in use when it began
// (usable sizes, so slightly above what was asked). Meaningful only when malloc_family_trapped().
// One scope at a time.
class HeapPeakScope {
 public:
  HeapPeakScope();
  HeapPeakScope(const HeapPeakScope&) = delete;
  HeapPeakScope& operator=(const HeapPeakScope&) = delete;
  std::size_t peak_bytes() const;

 private:
  long long start_bytes_;
};

}  // namespace trajmicro::test
