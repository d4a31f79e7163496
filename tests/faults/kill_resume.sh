#!/usr/bin/env bash
# Fault test (issue 6): a Monte Carlo campaign killed with SIGKILL at random moments and resumed
# with --resume each time must end with the outputs of an uninterrupted run, byte for byte:
# samples.csv, footprint.csv, trajectories/*, and summary.json without its timing fields
# (wall_time_s, samples_per_second).
#
#   kill_resume.sh ICETRAJ_BATCH CASE.yaml WORK_DIR [SAMPLES] [KILLS] [SEED]
#
# SAMPLES overrides monte_carlo.samples (0: the case's own count), KILLS is the number of kills
# (default 5), SEED seeds the kill moments (default: random; the script prints it, rerun with it to
# repeat a failure). Each run is killed after 15-40% of the time the uninterrupted run spent on the
# samples still to do, until KILLS runs have been killed (at most 3 x KILLS runs), so
# that the kills land inside the runs (at startup, mid-chunk, between the samples.csv append and
# the checkpoint, ...) while the campaign still progresses from one resume to the next.
# The runs use the same output folder name as the uninterrupted one (summary.json echoes it).
# ctest runs it with a scaled-down campaign (tests/faults/CMakeLists.txt); the full 60,000-sample
# thesis campaign: tests/faults/kill_resume_full.sh.
set -u
EXE=$1
CASE=$2
WORK=$3
N=${4:-0}
KILLS=${5:-5}
SEED=${6:-$(( $(date +%s) % 32768 ))}
RANDOM=$SEED
echo "kill_resume: case $CASE, samples $N (0: the case file's count), $KILLS kills, seed $SEED"
fail() { echo "kill_resume: FAILED: $*" >&2; exit 1; }

rm -rf "$WORK"
mkdir -p "$WORK"
args=("$CASE" --quiet --no-plots --threads 2)
[ "$N" != 0 ] && args+=(--samples "$N")
now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

t0=$(now_ms)
"$EXE" "${args[@]}" --out "$WORK/out" > "$WORK/ref.log" 2>&1 || fail "the uninterrupted run failed: $(cat "$WORK/ref.log")"
ref_ms=$(( $(now_ms) - t0 ))
mv "$WORK/out" "$WORK/ref"
echo "kill_resume: uninterrupted run: $ref_ms ms"

total=$(( $(wc -l < "$WORK/ref/samples.csv") - 1 ))
killed=0
k=0
# Until KILLS runs have been killed (at most 3 x KILLS runs): each run is killed after 15-40% of
# the time the samples still to do took in the uninterrupted run, so that every kill lands inside.
while [ "$killed" -lt "$KILLS" ] && [ "$k" -lt $(( 3 * KILLS )) ]; do
  k=$((k + 1))
  done_rows=$( [ -f "$WORK/out/samples.csv" ] && echo $(( $(wc -l < "$WORK/out/samples.csv") - 1 )) || echo 0)
  [ "$done_rows" -lt 0 ] && done_rows=0
  delay_ms=$(( ref_ms * (total - done_rows) / total * (15 + RANDOM % 26) / 100 ))
  resume=()
  [ "$k" -gt 1 ] && resume=(--resume)
  "$EXE" "${args[@]}" --out "$WORK/out" "${resume[@]}" >> "$WORK/run.log" 2>&1 &
  pid=$!
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  if kill -KILL "$pid" 2>/dev/null; then
    wait "$pid" 2>/dev/null
    rc=$?
    killed=$((killed + 1))
    rows=$( [ -f "$WORK/out/samples.csv" ] && echo $(( $(wc -l < "$WORK/out/samples.csv") - 1 )) || echo none)
    echo "kill_resume: run $k killed after $delay_ms ms (exit $rc), samples.csv rows: $rows"
  else
    wait "$pid"
    rc=$?
    [ "$rc" -eq 0 ] || fail "run $k exited with $rc before the kill: $(tail -5 "$WORK/run.log")"
    echo "kill_resume: run $k finished before its kill at $delay_ms ms"
  fi
done
"$EXE" "${args[@]}" --out "$WORK/out" --resume >> "$WORK/run.log" 2>&1 || fail "the final --resume failed: $(tail -5 "$WORK/run.log")"
echo "kill_resume: $killed runs killed in $k runs; final --resume done"

for f in samples.csv footprint.csv; do
  cmp "$WORK/ref/$f" "$WORK/out/$f" || fail "$f differs from the uninterrupted run's"
done
if [ -d "$WORK/ref/trajectories" ]; then
  diff -r "$WORK/ref/trajectories" "$WORK/out/trajectories" > /dev/null || fail "trajectories/ differ from the uninterrupted run's"
fi
strip() { grep -v -E '"(wall_time_s|samples_per_second)":' "$1"; }
diff <(strip "$WORK/ref/summary.json") <(strip "$WORK/out/summary.json") || fail "summary.json differs (beyond wall time)"
leftover=$(find "$WORK/out" -name '*.tmp.*' | head -3)
[ -z "$leftover" ] || fail "temporary files left behind: $leftover"
[ "$killed" -ge "$KILLS" ] || fail "only $killed of $KILLS runs were killed (the campaign is too short for the kill moments)"
echo "kill_resume: PASSED (outputs equal the uninterrupted run's)"
