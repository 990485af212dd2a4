#!/usr/bin/env bash
# Builds everything and runs every unit and system test with ctest, in parallel. Arguments go to
# ctest. A first argument --asan builds into build-asan/ with AddressSanitizer and UBSan, --tsan
# into build-tsan/ with ThreadSanitizer, and runs the tests there (tests/sanitizers/: options and
# suppressions). --skip-slow (right after --asan/--tsan) leaves out the tests marked SLOW in their
# CMakeLists (whole runs, many times slower under a sanitizer, whose code other tests run: the
# CI's sanitizer job); without it they are built and run too. --targets "T ..." (after
# --asan/--tsan and --skip-slow) builds only those targets. The npm packages of the
# interoperability tests are installed first (install-js.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
sanitize=""
case "${1:-}" in
  --asan) sanitize=address,undefined; dir=build-asan; shift ;;
  --tsan) sanitize=thread; dir=build-tsan; shift ;;
esac
targets=()
if [ -n "$sanitize" ]; then
  skip_slow=OFF
  if [ "${1:-}" = "--skip-slow" ]; then skip_slow=ON; shift; fi
  export AMBIDEX_BUILD_DIR=$dir
  export AMBIDEX_CONFIGURE_ARGS="-DAMBIDEX_SANITIZE=$sanitize -C tests/sanitizers/build.cmake \
-DAMBIDEX_SKIP_SLOW_TESTS=$skip_slow"
  # An existing build folder keeps its first configure: set the choice of this run.
  if [ -f "$dir/build.ninja" ]; then
    cmake -S . -B "$dir" "-DAMBIDEX_SKIP_SLOW_TESTS=$skip_slow" >/dev/null
  fi
  source tests/sanitizers/options.sh
  if [ "${1:-}" = "--targets" ]; then
    read -r -a names <<<"$2"
    targets=(--target "${names[@]}")
    shift 2
  fi
fi
bash tools/scripts/build.sh "${targets[@]}"
bash tools/scripts/install-js.sh
cd "${AMBIDEX_BUILD_DIR:-build}"
ctest --output-on-failure -j "$(nproc)" --timeout 300 "$@"
