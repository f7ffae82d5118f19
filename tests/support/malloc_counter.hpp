// Counts the malloc calls made from this program's own object files, Eigen code inlined into
// the flight libraries included. Link with -Wl,--wrap=malloc (fsw_count_allocations() in
// tests/CMakeLists.txt does both), so that a call that bypasses operator new is seen too.
#pragma once

#include <cstddef>

namespace fsw::test {

std::size_t malloc_call_count();

}  // namespace fsw::test
