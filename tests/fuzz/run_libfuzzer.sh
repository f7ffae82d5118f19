#!/usr/bin/env bash
# Builds the fuzz targets with clang + libFuzzer (+ ASan/UBSan) and runs each for a bounded time.
#   run_libfuzzer.sh SECONDS LCMGEN_DIR WORK_DIR
# Exit 77 (skip) when clang or libFuzzer is not installed (Debian: clang libclang-rt-14-dev).
set -euo pipefail
secs=$1 lcmgen=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cxx=$(command -v clang++ || true)
cc=$(command -v clang || true)
[ -n "$cxx" ] && [ -n "$cc" ] || { echo "run_libfuzzer: SKIP: clang not installed"; exit 77; }
mkdir -p "$work"
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' > "$work/probe.cpp"
"$cxx" -fsanitize=fuzzer "$work/probe.cpp" -o "$work/probe" 2>/dev/null ||
  { echo "run_libfuzzer: SKIP: clang has no libFuzzer runtime (libclang-rt-*-dev)"; exit 77; }
[ -f "$lcmgen/formation_sensor_t.c" ] || { echo "run_libfuzzer: generated LCM code missing in $lcmgen (build fsw_lcm_types)"; exit 2; }
flags=(-O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -I"$root/fsw" -I"$lcmgen")
for c in "$lcmgen"/formation_*.c; do
  "$cc" -O1 -g -fsanitize=fuzzer-no-link,address,undefined -I"$lcmgen" -c "$c" -o "$work/$(basename "$c" .c).o"
done
"$cxx" -std=c++20 "${flags[@]}" "$here/fuzz_can_decode.cpp" "$root/fsw/io/can_codec.cpp" -o "$work/fuzz_can_decode"
"$cxx" -std=c++20 "${flags[@]}" "$here/fuzz_lcm_decode.cpp" "$root/fsw/io/message_validation.cpp" \
  "$work"/formation_*.o -o "$work/fuzz_lcm_decode"
for t in fuzz_can_decode fuzz_lcm_decode; do
  mkdir -p "$work/corpus_$t"
  echo "run_libfuzzer: $t for ${secs}s"
  "$work/$t" -max_total_time="$secs" -print_final_stats=1 "$work/corpus_$t" 2>&1 | tail -4
done
