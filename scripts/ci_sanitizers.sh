#!/usr/bin/env bash
# The whole ctest suite under AddressSanitizer and UndefinedBehaviorSanitizer (GCC;
# -fsanitize=float-cast-overflow added, since GCC's "undefined" leaves it out; every report
# fatal), built in its own directory at -O1 without the benchmarks. The plotting scripts' test is
# left out (Python over the tool's outputs, which the other tests already produce under the
# sanitizers).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TVC_SANITIZER_BUILD_DIR:-build-sanitizers}
san="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DTVC_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="-O1 -g $san" -DCMAKE_C_FLAGS="-O1 -g $san" \
  -DCMAKE_EXE_LINKER_FLAGS="$san" -DCMAKE_SHARED_LINKER_FLAGS="$san" >/dev/null
mkdir -p "$build"
cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1 || { tail -40 "$build/build.log"; exit 1; }
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build"
ctest --output-on-failure -j "$(nproc)" -E '^plot_scripts$'
