#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a bounded time on a copy of its seed corpus
# (tests/fuzz/corpus/<target>/; the committed corpus is not modified), two at a time.
#   tests/fuzz/run_fuzzers.sh BUILD_DIR [SECONDS_EACH] [TARGET...]
# SECONDS_EACH defaults to $ICETRAJ_FUZZ_SECONDS or 25. $ICETRAJ_FUZZ_SEED fixes libFuzzer's seed
# (default 0: a new random seed each run; CI fixes it, so that a CI finding reproduces with the same
# command and a CI run does not fail on a new path that an earlier one did not try). Prints the executions per target; exits
# non-zero if any target found a crash, a hang (-timeout=10 s per input), a leak or a sanitizer
# report: the input that did it is in BUILD_DIR/fuzz-work/<target>/crash-* (add it, once fixed,
# to tests/fuzz/corpus/<target>/ as regress-<what>).
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=$1
SECONDS_EACH=${2:-${ICETRAJ_FUZZ_SECONDS:-25}}
shift $(( $# >= 2 ? 2 : $# ))
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(case units aero1d aero6 stl obj vtk vtu gmsh su2 cgns tecplot field_arrays)
JOBS=${ICETRAJ_FUZZ_JOBS:-2}
SEED=${ICETRAJ_FUZZ_SEED:-0}
WORK=$BUILD/fuzz-work
mkdir -p "$WORK"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$HERE/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

run_one() {
  local t=$1
  local dir=$WORK/$t
  rm -rf "$dir"
  mkdir -p "$dir/corpus"
  cp "$HERE/corpus/$t/"* "$dir/corpus/"
  local extra=()
  [ -f "$HERE/$t.dict" ] && extra+=(-dict="$HERE/$t.dict")
  "$BUILD/tests/fuzz/fuzz_$t" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -seed="$SEED" -print_final_stats=1 -artifact_prefix="$dir/" "${extra[@]}" "$dir/corpus" > "$dir/log" 2>&1
  local rc=$?
  local execs
  execs=$(grep -m1 'stat::number_of_executed_units' "$dir/log" | awk '{print $2}')
  local cov
  cov=$(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$dir/log" | tail -1 | grep -o 'cov: [0-9]*' || true)
  if [ $rc -eq 0 ]; then
    echo "fuzz_$t: ok, ${execs:-?} executions in ${SECONDS_EACH} s (seed $(grep -m1 -o 'Seed: [0-9]*' "$dir/log" | cut -d' ' -f2)), ${cov:-cov: ?}, corpus $(ls "$dir/corpus" | wc -l) files"
  else
    echo "fuzz_$t: FAILED (exit $rc) after ${execs:-?} executions: $(ls "$dir"/crash-* "$dir"/timeout-* "$dir"/leak-* "$dir"/oom-* 2>/dev/null | head -3)"
    grep -E 'ERROR|runtime error|SUMMARY|terminate|what\(\)' "$dir/log" | head -8
  fi
  return $rc
}
export -f run_one
export HERE BUILD SECONDS_EACH SEED WORK
printf '%s\n' "${TARGETS[@]}" | xargs -P "$JOBS" -I{} bash -c 'run_one {}'
