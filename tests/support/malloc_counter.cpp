#include "support/malloc_counter.hpp"

#include <atomic>

namespace {
std::atomic<std::size_t> g_mallocs{0};
}  // namespace

namespace fsw::test {
std::size_t malloc_call_count() { return g_mallocs.load(std::memory_order_relaxed); }
}  // namespace fsw::test

extern "C" {
void* __real_malloc(std::size_t n);  // provided by the linker with -Wl,--wrap=malloc
void* __wrap_malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}
}
