#!/usr/bin/env bash
# Fuzzes semex's readers with libFuzzer (fuzz/targets.hpp), one harness at a time on one
# core at the lowest priority, so that it can run beside other work.
#
#   scripts/fuzz.sh [--seconds N] [--total N] [--out DIR] [--build DIR] [TARGET...]
#   scripts/fuzz.sh --status [--out DIR]
#
#   --seconds N  one run of each harness lasts N seconds (default 600)
#   --total N    repeat runs until every harness has N seconds in all (default: one round)
#   --out DIR    where the runs go (default /work/fuzz-runs): DIR/<target>/corpus (the corpus
#                grown so far), DIR/<target>/crashes (inputs that crashed, hung or ran out of
#                memory), DIR/<target>/run-*.log, and DIR/summary.tsv: one line per
#                run (UTC end time, target, seconds, executions, crash files, exit code)
#   --build DIR  the clang build (default build-fuzz): configured with SEMEX_FUZZ=ON and
#                built (-j1) if its harnesses are missing
#   --status     prints seconds fuzzed and crash files per harness from DIR/summary.tsv
#   TARGET...    some of: world_yaml ros_map_yaml map_image houseexpo carmen g2o map_json
#                model_file config_yaml (default: all)
#
# A crash file found becomes a regression input: copy it to tests/fuzz/corpus/<target>/,
# fix the reader, and the normal build's ctest (fuzz_corpus_tests) replays it for ever.
set -euo pipefail
cd "$(dirname "$0")/.."
src="$(pwd)"

seconds=600
total=0
out=/work/fuzz-runs
build=build-fuzz
status=0
targets=()
all_targets=(world_yaml ros_map_yaml map_image houseexpo carmen g2o map_json model_file config_yaml)
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --total) total="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --status) status=1; shift ;;
    -h|--help) sed -n '2,26p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")

# Seconds fuzzed so far by target (summed over summary.tsv).
fuzzed_seconds() {
  [ -f "$out/summary.tsv" ] || { echo 0; return; }
  awk -F'\t' -v t="$1" '$2 == t { s += $3 } END { print s + 0 }' "$out/summary.tsv"
}

if [ "$status" -eq 1 ]; then
  printf '%-14s %10s %8s %12s %8s\n' target seconds hours executions crashes
  for t in "${all_targets[@]}"; do
    s=$(fuzzed_seconds "$t")
    e=$([ -f "$out/summary.tsv" ] && awk -F'\t' -v t="$t" '$2 == t { e += $4 } END { print e + 0 }' "$out/summary.tsv" || echo 0)
    c=$(find "$out/$t/crashes" -type f 2>/dev/null | wc -l)
    printf '%-14s %10d %8.2f %12d %8d\n' "$t" "$s" "$(awk -v s="$s" 'BEGIN { print s / 3600 }')" "$e" "$c"
  done
  exit 0
fi

if [ ! -x "$build/fuzz/${targets[0]}_fuzzer" ]; then
  echo "fuzz.sh: building the harnesses in $build (clang, SEMEX_FUZZ=ON)"
  CC=clang CXX=clang++ nice -n 19 cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSEMEX_FUZZ=ON -DSEMEX_BUILD_TESTS=OFF -DSEMEX_BUILD_BENCHMARKS=OFF >/dev/null
fi
harnesses=()
for t in "${targets[@]}"; do harnesses+=("${t}_fuzzer"); done
nice -n 19 cmake --build "$build" -j1 --target "${harnesses[@]}"

# The last core, so that a build or a test on core 0 is not slowed.
core=$(( $(nproc) - 1 ))
mkdir -p "$out"
round=0
while true; do
  ran=0
  for t in "${targets[@]}"; do
    if [ "$total" -gt 0 ] && [ "$(fuzzed_seconds "$t")" -ge "$total" ]; then continue; fi
    if [ "$total" -eq 0 ] && [ "$round" -gt 0 ]; then continue; fi
    ran=1
    mkdir -p "$out/$t/corpus" "$out/$t/crashes"
    log="$out/$t/run-$(date -u +%Y%m%dT%H%M%S).log"
    start=$(date +%s)
    set +e
    # Each input gets 10 s and 2.5 GB (the readers' limits keep any input under 2 GB); the
    # corpus seeds come from tests/fuzz/corpus and findings grow $out/$t/corpus.
    nice -n 19 taskset -c "$core" "$build/fuzz/${t}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 \
      -malloc_limit_mb=2560 -print_final_stats=1 -artifact_prefix="$out/$t/crashes/" \
      "$out/$t/corpus" "$src/tests/fuzz/corpus/$t" >"$log" 2>&1
    code=$?
    set -e
    elapsed=$(( $(date +%s) - start ))
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
    crashes=$(find "$out/$t/crashes" -type f | wc -l)
    printf '%s\t%s\t%d\t%s\t%d\t%d\n' "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$t" "$elapsed" "${execs:-0}" "$crashes" "$code" >>"$out/summary.tsv"
    echo "fuzz.sh: $t: ${elapsed} s, ${execs:-0} executions, exit $code, $crashes crash files in all"
  done
  round=$((round + 1))
  [ "$ran" -eq 0 ] && break
  [ "$total" -eq 0 ] && break
done
