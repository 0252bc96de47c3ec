#include "alloc_guard.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define TRAJMICRO_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TRAJMICRO_ASAN 1
#endif
#endif

namespace {
std::atomic<int> g_guard_depth{0};
std::atomic<std::size_t> g_guarded_allocations{0};
// Live heap bytes (usable sizes) and their high-water mark, outside ASan builds.
std::atomic<long long> g_live_bytes{0};
std::atomic<long long> g_peak_bytes{0};

void record_allocation() {
  if (g_guard_depth.load(std::memory_order_relaxed) > 0) {
    g_guarded_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

#if !defined(TRAJMICRO_ASAN)
// glibc's own entry points, so the replacements below can forward without recursion.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);
std::size_t malloc_usable_size(void*);
}
namespace {
void* note_alloc(void* p) {
  if (p != nullptr) {
    const long long now = g_live_bytes.fetch_add(static_cast<long long>(malloc_usable_size(p))) +
                          static_cast<long long>(malloc_usable_size(p));
    long long peak = g_peak_bytes.load();
    while (now > peak && !g_peak_bytes.compare_exchange_weak(peak, now)) {
    }
  }
  return p;
}
void note_free(void* p) {
  if (p != nullptr) g_live_bytes.fetch_sub(static_cast<long long>(malloc_usable_size(p)));
}
}  // namespace
extern "C" {
void* malloc(std::size_t size) {
  record_allocation();
  return note_alloc(__libc_malloc(size));
}
void* calloc(std::size_t count, std::size_t size) {
  record_allocation();
  return note_alloc(__libc_calloc(count, size));
}
void* realloc(void* ptr, std::size_t size) {
  record_allocation();
  note_free(ptr);
  return note_alloc(__libc_realloc(ptr, size));
}
void free(void* ptr) {
  note_free(ptr);
  __libc_free(ptr);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  record_allocation();
  return note_alloc(__libc_memalign(alignment, size));
}
void* memalign(std::size_t alignment, std::size_t size) {
  record_allocation();
  return note_alloc(__libc_memalign(alignment, size));
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  record_allocation();
  void* p = note_alloc(__libc_memalign(alignment, size));
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
namespace {
void* raw_alloc(std::size_t size) { return note_alloc(__libc_malloc(size == 0 ? 1 : size)); }
void* raw_aligned_alloc(std::size_t size, std::size_t alignment) {
  return note_alloc(__libc_memalign(alignment, size == 0 ? 1 : size));
}
void raw_free(void* p) {
  note_free(p);
  __libc_free(p);
}
}  // namespace
#else
namespace {
void* raw_alloc(std::size_t size) { return std::malloc(size == 0 ? 1 : size); }
void* raw_aligned_alloc(std::size_t size, std::size_t alignment) {
  void* p = nullptr;
  return posix_memalign(&p, alignment, size == 0 ? 1 : size) == 0 ? p : nullptr;
}
void raw_free(void* p) { std::free(p); }
}  // namespace
#endif

void* operator new(std::size_t size) {
  record_allocation();
  void* p = raw_alloc(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  record_allocation();
  return raw_alloc(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  record_allocation();
  return raw_alloc(size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  record_allocation();
  void* p = raw_aligned_alloc(size, static_cast<std::size_t>(alignment));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size, std::align_val_t alignment) { return operator new(size, alignment); }
void operator delete(void* p) noexcept { raw_free(p); }
void operator delete[](void* p) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t) noexcept { raw_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }

namespace trajmicro::test {

bool malloc_family_trapped() {
#if defined(TRAJMICRO_ASAN)
  return false;
#else
  return true;
#endif
}

NoAllocationScope::NoAllocationScope() : start_count_(g_guarded_allocations.load()) { g_guard_depth.fetch_add(1); }
NoAllocationScope::~NoAllocationScope() { g_guard_depth.fetch_sub(1); }
std::size_t NoAllocationScope::allocations() const { return g_guarded_allocations.load() - start_count_; }

HeapPeakScope::HeapPeakScope() : start_bytes_(g_live_bytes.load()) { g_peak_bytes.store(start_bytes_); }
std::size_t HeapPeakScope::peak_bytes() const {
  const long long grown = g_peak_bytes.load() - start_bytes_;
  return grown > 0 ? static_cast<std::size_t>(grown) : 0;
}

}  // namespace trajmicro::test
