#!/usr/bin/env bash
# Sets up and runs the whole test suite twice: GCC -O3 with warnings as
# errors, and Clang -O0 with AddressSanitizer + UndefinedBehaviorSanitizer
# (plus short libFuzzer runs of the scene, mesh and render fuzzers); both
# suites check data/golden with 1 thread and with all threads, so the bytes
# cannot depend on compiler, optimiser or thread count. Then builds
# examples/packing_test (packing and golden tests) against a fresh install.
# (Until session 20 the sanitizers had a GCC -O1 suite of their own, beside
# a plain Clang -O0 one: its build alone took 20 minutes of CI's 45.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)

run_suite() {  # name, then cmake arguments
  local name=$1; shift
  echo "== $name"
  cmake -S . -B "build-$name" -DPENUMBRA_WERROR=ON -DPENUMBRA_BUILD_BENCH=OFF "$@" > /dev/null
  cmake --build "build-$name" -j"$jobs"
  (cd "build-$name" && ctest -j"$jobs" --output-on-failure --timeout 600)
}

run_suite gcc-release -DCMAKE_CXX_COMPILER=g++ -DCMAKE_BUILD_TYPE=Release
# The installed package, consumed by a separate project (examples/packing_test).
echo "== installed package"
rm -rf build-install build-packing-test
cmake --install build-gcc-release --prefix "$PWD/build-install" > /dev/null
cmake -S examples/packing_test -B build-packing-test -DCMAKE_PREFIX_PATH="$PWD/build-install" > /dev/null
cmake --build build-packing-test -j"$jobs"
(cd build-packing-test && ctest --output-on-failure)
# A consumer of penumbra::pipeline alone links no Embree (penumbra::reference does).
if ldd build-packing-test/golden_frame_test | grep -q libembree; then
  echo "installed package: a consumer of penumbra::pipeline links Embree"; exit 1
fi
# Mesa's llvmpipe keeps its JIT and screen alive until exit: leak reports
# there are not ours, so leak detection covers penumbra's own suites only.
ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp" \
  run_suite clang-O0-sanitize -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g" -DPENUMBRA_SANITIZE=ON
# The bench must keep building, although it is not run here.
cmake -S . -B build-gcc-release -DPENUMBRA_BUILD_BENCH=ON > /dev/null
cmake --build build-gcc-release -j"$jobs" --target bench_raster
echo "all suites passed"
