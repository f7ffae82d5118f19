#!/usr/bin/env bash
# Configures and builds the fuzz targets with clang in a tree of their own:
#   build_clang.sh fuzz|coverage BUILD_DIR [TARGET...]   (default: every fuzz target)
#   fuzz:     -fsanitize=fuzzer,address,undefined (the libFuzzer runs, run_libfuzzer.sh)
#   coverage: -fprofile-instr-generate -fcoverage-mapping, linked with libFuzzer's main so that a
#             corpus is replayed with -runs=0 (the coverage figures, run_campaign.sh)
# Exit 77 (skip) when clang or its libFuzzer runtime is not installed (Debian: clang libclang-rt-14-dev).
set -euo pipefail
mode=$1 dir=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
command -v clang++ >/dev/null && command -v clang >/dev/null || { echo "build_clang: SKIP: clang not installed"; exit 77; }
mkdir -p "$dir"
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' > "$dir/probe.cpp"
clang++ -fsanitize=fuzzer "$dir/probe.cpp" -o "$dir/probe" 2>/dev/null ||
  { echo "build_clang: SKIP: clang has no libFuzzer runtime (libclang-rt-*-dev)"; exit 77; }
case $mode in
  fuzz) flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
        link="-fsanitize=address,undefined" opt="-O1 -g" ;;
  # -O0: line counts as written, and a quicker build (the replay of a corpus takes seconds)
  coverage) flags="-fprofile-instr-generate -fcoverage-mapping" link="-fprofile-instr-generate" opt="-O0" ;;
  *) echo "build_clang: mode fuzz or coverage"; exit 2 ;;
esac
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
if [ ! -f "$dir/CMakeCache.txt" ]; then
  CCACHE_BASEDIR=$root cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$opt" \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$link" \
    -DFSW_FUZZ_ENGINE=libfuzzer -DFSW_BUILD_BENCHMARKS=OFF "${launcher[@]}" > "$dir/configure.log" 2>&1 ||
    { tail -30 "$dir/configure.log"; exit 2; }
else
  cmake "$dir" > "$dir/configure.log" 2>&1 || { tail -30 "$dir/configure.log"; exit 2; }  # new targets
fi
targets=${*:-$(sed -n 's/^FSW_FUZZ_TARGETS:INTERNAL=//p' "$dir/CMakeCache.txt" | tr ';' ' ')}
# shellcheck disable=SC2086
CCACHE_BASEDIR=$root nice cmake --build "$dir" -j2 --target $targets > "$dir/build.log" 2>&1 ||
  { grep -E "error|FAILED" "$dir/build.log" | head -30; exit 2; }
echo "build_clang: $mode: $targets in $dir/bin"
