#include "alloc_counting.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_new_count{0};
std::atomic<long> g_malloc_count{0};

void* counted_new(std::size_t n) {
  g_new_count.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

namespace reconfig_test {
long new_count() { return g_new_count.load(std::memory_order_relaxed); }
long malloc_count() { return g_malloc_count.load(std::memory_order_relaxed); }
}  // namespace reconfig_test

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_new_count.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  g_new_count.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

extern "C" {
void* __real_malloc(std::size_t n);  // provided by the linker with -Wl,--wrap=malloc
void* __wrap_malloc(std::size_t n) {
  g_malloc_count.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}
}
