#!/usr/bin/env bash
# The whole test suite from a fresh checkout: installs what is missing, builds (scripts/build.sh)
# and runs every ctest case; then rebuilds the suites that feed hostile archives to the reader and
# the validator (format, bake, validate) and hostile meshes to the mesh readers (mesh: VTK, VTU,
# PVD, VTKHDF, CGNS) with AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/ and runs
# them again there. (Warnings are not errors there: with sanitizer
# instrumentation GCC 12 reports false "maybe uninitialized" in CGAL and OpenMesh headers. The
# readers of the spec, label spec-readers, drive the tools and run in build/ only.)
#   scripts/test.sh [extra ctest arguments]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" "$@"

echo "== the hostile-input suites again under ASan and UBSan"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCYLACC_SANITIZE=ON \
  -DCYLACC_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j "$(nproc)" --target format_tests bake_tests validate_tests mesh_tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$here/scripts/lsan-suppressions.txt" \
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -R '^(format|bake|validate|mesh):' -LE spec-readers "$@"
