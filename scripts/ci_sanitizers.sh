#!/usr/bin/env bash
# The whole ctest suite under AddressSanitizer and UndefinedBehaviorSanitizer (GCC;
# -fsanitize=float-cast-overflow added, since GCC's "undefined" leaves it out; every report
# fatal; the vptr check is left out: it needs the RTTI that the flight software, built as for the
# board, has not), built in its own directory at -O1 without the benchmarks. The plotting scripts' test is
# left out (Python over the tool's outputs, which the other tests already produce under the
# sanitizers).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TVC_SANITIZER_BUILD_DIR:-build-sanitizers}
san="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DTVC_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS="-O1 -g $san" -DCMAKE_C_FLAGS="-O1 -g $san" \
  -DCMAKE_EXE_LINKER_FLAGS="$san" -DCMAKE_SHARED_LINKER_FLAGS="$san" >/dev/null
mkdir -p "$build"
cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1 || { tail -40 "$build/build.log"; exit 1; }
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build"
ctest --output-on-failure -j "$(nproc)" -E '^(plot_scripts|mpi_end_to_end)$'
# Open MPI's own components (dlopen'ed, unloaded at MPI_Finalize, so their frames cannot be
# named in a suppression) leave some 20 kB unfreed at exit: the MPI test runs with the leak
# check off; every other ASan and UBSan report stays fatal.
ASAN_OPTIONS=${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0} ctest --output-on-failure -R '^mpi_end_to_end$'
