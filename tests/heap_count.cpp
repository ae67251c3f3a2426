// The test binary's count of heap allocations (test::heap_allocations): its
// global operator new counts each one, so that a test can say a loop
// allocates nothing. A counter of this executable's own, as the benchmark's.
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "helpers.hpp"

namespace {
std::atomic<std::uint64_t> g_heap_allocations{0};
}  // namespace

std::uint64_t granstudy::test::heap_allocations() { return g_heap_allocations.load(std::memory_order_relaxed); }

// (GCC cannot see that this operator new takes its memory from malloc.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_heap_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n > 0 ? n : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow form too (std::stable_sort's buffer takes it, and gives it back
// through the plain delete above): one allocator for every form, or a
// sanitizer sees memory from its own new given back to this free.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_heap_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n > 0 ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop
