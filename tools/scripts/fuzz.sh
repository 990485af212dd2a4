#!/usr/bin/env bash
# Fuzzes the parsers with libFuzzer (docs/fuzzing.md): builds tests/fuzz/'s targets with clang,
# AddressSanitizer and UBSan into build-fuzz/, seeds each from the repository's files, and runs
# each for SECONDS (default 600), as many at once as there are cores. Crash inputs land in
# build-fuzz/artifacts/NAME/. With --merge, the inputs that add coverage are merged into the kept
# corpus tests/fuzz/corpus/NAME/, which the normal test run replays.
#   bash tools/scripts/fuzz.sh [--merge] [SECONDS [NAME ...]]
set -euo pipefail
cd "$(dirname "$0")/../.."
merge=0
if [ "${1:-}" = "--merge" ]; then merge=1; shift; fi
seconds=${1:-600}
shift || true
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(graph scene urdf codec elf mbm recording)
bash tools/scripts/install-deps.sh clang libclang-rt-14-dev
out=build-fuzz
if [ ! -f "$out/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$out" -G Ninja -C tests/sanitizers/build.cmake \
    -DAMBIDEX_SANITIZE=address,undefined -DAMBIDEX_FUZZ=ON \
    -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link >&2
fi
cmake --build "$out" --target "${names[@]/#/fuzz_}" >&2
python3 tests/fuzz/make_seeds.py "$out/seeds" "$out/plugins"
source tests/sanitizers/options.sh
run() {
  local name=$1
  mkdir -p "$out/corpus/$name" "$out/artifacts/$name" "tests/fuzz/corpus/$name"
  local dict=()
  [ -f "$out/seeds/$name.dict" ] && dict=(-dict="$out/seeds/$name.dict")
  "$out/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 "${dict[@]}" \
    -artifact_prefix="$out/artifacts/$name/" "$out/corpus/$name" "$out/seeds/$name" \
    "tests/fuzz/corpus/$name" > "$out/fuzz_$name.log" 2>&1 || true
  echo "fuzz $name: $(grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' \
    "$out/fuzz_$name.log" | tr '\n' ' ') $(grep -Eo 'cov: [0-9]+ ft: [0-9]+' \
    "$out/fuzz_$name.log" | tail -1); artifacts: $(find "$out/artifacts/$name" -type f | wc -l)"
  if [ "$merge" = 1 ]; then
    # Only what the fuzzer found: the seeds are replayed from the repository's files already.
    "$out/tests/fuzz/fuzz_$name" -merge=1 -timeout=10 "tests/fuzz/corpus/$name" \
      "$out/corpus/$name" >> "$out/fuzz_$name.log" 2>&1
  fi
}
export -f run
export out seconds merge
printf '%s\n' "${names[@]}" | xargs -P "$(nproc)" -I{} bash -c 'run {}'
