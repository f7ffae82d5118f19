// Counting replacements of the global allocation functions for the zero-heap test (kept in
// their own translation unit so that the compiler cannot pair inlined new/free calls).
#pragma once

namespace reconfig_test {
long new_count();     // calls of any global operator new
long malloc_count();  // calls of malloc from this program's own object files (--wrap=malloc)
}  // namespace reconfig_test
