# Warnings are errors in every target of this project (not in third-party headers,
# which are included as SYSTEM).
set(FSW_WARNING_FLAGS
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Werror)
add_library(project_warnings INTERFACE)
target_compile_options(project_warnings INTERFACE ${FSW_WARNING_FLAGS})

# Tests use Boost.Odeint and dynamic-size Eigen as independent references; GCC 12 reports
# false positives from their inlined code, so tests turn those three diagnostics off.
# The flight code keeps them.
add_library(test_warnings INTERFACE)
target_compile_options(test_warnings INTERFACE ${FSW_WARNING_FLAGS}
  -Wno-uninitialized -Wno-maybe-uninitialized -Wno-null-dereference)
