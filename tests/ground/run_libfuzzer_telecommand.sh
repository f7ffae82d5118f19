#!/usr/bin/env bash
# Builds a telecommand fuzz target with clang + libFuzzer (+ ASan/UBSan) and runs it for a
# bounded time.   run_libfuzzer_telecommand.sh SECONDS IDL_GEN_DIR WORK_DIR [TARGET]
# TARGET: fuzz_telecommand (decoder + validator, default) or fuzz_telecommand_auth (decoder,
# authenticator with its MAC path, validator). Exit 77 (skip) when clang or its libFuzzer
# runtime is not installed.
set -euo pipefail
secs=$1 gen=$2 work=$3 target=${4:-fuzz_telecommand}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cxx=$(command -v clang++ || true)
[ -n "$cxx" ] || { echo "SKIP: clang not installed"; exit 77; }
mkdir -p "$work"
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' > "$work/probe.cpp"
"$cxx" -fsanitize=fuzzer "$work/probe.cpp" -o "$work/probe" 2>/dev/null ||
  { echo "SKIP: clang has no libFuzzer runtime (libclang-rt-*-dev)"; exit 77; }
[ -f "$gen/formation_ground.h" ] || { echo "generated DDS header missing in $gen (build fsw_dds_types)"; exit 2; }
# fsw/security/*.cpp: every source of the fsw_security library, so a new file there needs no edit here.
"$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -I"$root/fsw" -isystem "$gen" "$here/$target.cpp" "$root/fsw/io/dds/telecommand.cpp" \
  "$root"/fsw/security/*.cpp -lcrypto \
  -o "$work/$target"
mkdir -p "$work/corpus"
"$work/$target" -max_total_time="$secs" -print_final_stats=1 "$work/corpus" 2>&1 | tail -4
