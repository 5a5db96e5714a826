#!/usr/bin/env bash
# bbplan sweep (docs/sweeps.md): a small sweep runs every point, records a bad point as failed and
# goes on; a rerun runs nothing; a sweep killed mid-way and resumed ends with the same results as an
# uninterrupted one; under mpirun -np 3 the results equal the --jobs 1 run's; --status counts; a bad
# sweep file is one line naming the key, exit 2.
# usage: sweep_test.sh BBPLAN SOURCE_DIR
set -u
bbplan=$(realpath "$1")
src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }

# the comparable columns of results.csv (timings differ): id, status, method, task, axes, best cost
columns() {
  python3 - "$1" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:
    print(r["id"], r["status"], r["method"], r["task"], r.get("deform.tolerance", ""), r["best_cost"])
EOF
}

cat >"$work/small.yaml" <<EOF
base: $src/experiments/ch3_task1.yaml
axes:
  deform.tolerance: [1e-9, -1]    # -1: a bad point, recorded as failed
methods:
  - instantaneous
  - {multistart: {seeds: 2}}
  - {solve: {time_budget: 600, threads: 1}}   # never reached, so the runs compare equal (60 s ended one ASan run early, its cost 3e-7 off)
EOF

# 1. every point runs; the bad point is failed with its error line; the others ok
"$bbplan" sweep "$work/small.yaml" --out "$work/a" --jobs 2 2>"$work/a.err"
rc=$?
[ $rc -eq 0 ] && ok || bad "the sweep exited $rc: $(tail -2 "$work/a.err")"
columns "$work/a/results.csv" >"$work/a.txt"
[ "$(wc -l <"$work/a.txt")" -eq 6 ] && ok || bad "results.csv has $(wc -l <"$work/a.txt") rows, expected 6"
[ "$(grep -c ' ok ' "$work/a.txt")" -eq 3 ] && ok || bad "expected 3 ok runs: $(cat "$work/a.txt")"
[ "$(grep -c ' failed ' "$work/a.txt")" -eq 3 ] && ok || bad "expected 3 failed runs (deform.tolerance -1): $(cat "$work/a.txt")"
grep -q 'deform.tolerance: expected a number in (0, 1)' "$work/a/results.csv" && ok || bad "the failed runs' error column lacks the config error"
head -1 "$work/a/results.csv" | grep -q '^id,status,error,method,task,crossings,repeat,deform.tolerance,best_cost,seconds,summary\.' && ok ||
  bad "results.csv header: $(head -1 "$work/a/results.csv" | cut -c1-200)"
for id in $(awk '$2 == "ok" {print $1}' "$work/a.txt"); do
  [ -f "$work/a/runs/$id/out/summary.json" ] && [ -f "$work/a/runs/$id/config.yaml" ] && ok || bad "run $id has no outputs"
done
[ "$("$bbplan" sweep --status "$work/a")" = "6 done (3 ok, 3 failed, 0 timeout), 0 pending, of 6 runs" ] && ok || bad "--status: $("$bbplan" sweep --status "$work/a")"

# 2. a rerun runs nothing and leaves results.csv as it was
before=$(md5sum <"$work/a/results.csv")
"$bbplan" sweep "$work/small.yaml" --out "$work/a" 2>"$work/a2.err"
grep -q "6 runs, 6 done before, 0 to run" "$work/a2.err" && ok || bad "a rerun: $(head -1 "$work/a2.err")"
[ "$(md5sum <"$work/a/results.csv")" = "$before" ] && ok || bad "a rerun changed results.csv"

# 3. killed mid-way (kill -9 of the sweep and its children), then resumed: the same results as above
"$bbplan" sweep "$work/small.yaml" --out "$work/k" --jobs 1 2>/dev/null &
pid=$!
for _ in $(seq 1 100); do  # until the first run has finished
  [ "$(ls "$work/k/runs" 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.1
done
pkill -9 -P $pid 2>/dev/null
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
done_before=$(python3 -c "import csv; print(sum(1 for _ in csv.DictReader(open('$work/k/results.csv'))))" 2>/dev/null || echo 0)
[ "$done_before" -lt 6 ] && ok || bad "the kill came too late to test a resume ($done_before runs done)"
"$bbplan" sweep "$work/small.yaml" --out "$work/k" --jobs 2 2>"$work/k.err"
columns "$work/k/results.csv" >"$work/k.txt"
diff "$work/a.txt" "$work/k.txt" >/dev/null && ok || bad "the resumed sweep differs: $(diff "$work/a.txt" "$work/k.txt")"
[ "$(cut -d' ' -f1 "$work/k.txt" | sort | uniq -d | wc -l)" -eq 0 ] && ok || bad "results.csv has a run twice"

# 4. mpirun -np 3 (rank 0 coordinates, two ranks run) equals the --jobs 1 run
if command -v mpirun >/dev/null && "$bbplan" --help >/dev/null; then
  # Under the sanitizers (scripts/test with BBPLAN_SANITIZE) the ranks run without LeakSanitizer:
  # Open MPI leaves about 50 allocations of its own (libmpi, libopen-pal, hwloc and its plugins,
  # unloaded by then) at MPI_Finalize, none with a bbplan frame; ASan and UBSan stay on.
  ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
    mpirun --allow-run-as-root --oversubscribe -np 3 "$bbplan" sweep "$work/small.yaml" --out "$work/m" --quiet 2>"$work/m.err"
  rc=$?
  [ $rc -eq 0 ] && ok || bad "mpirun sweep exited $rc: $(tail -3 "$work/m.err")"
  columns "$work/m/results.csv" >"$work/m.txt"
  diff "$work/a.txt" "$work/m.txt" >/dev/null && ok || bad "the MPI sweep differs from the local one: $(diff "$work/a.txt" "$work/m.txt")"
else
  echo "sweep_test: mpirun not found, the MPI case is skipped"
fi

# 5. a task family: generated configs run like any other; each is a plain experiment config
cat >"$work/family.yaml" <<EOF
tasks: {family: ch3_crossings, crossings: [2, 4], count: 1, seed: 3}
methods: [instantaneous]
EOF
"$bbplan" sweep "$work/family.yaml" --out "$work/f" --quiet 2>"$work/f.err"
[ "$(grep -c ',ok,' "$work/f/results.csv")" -eq 2 ] && ok || bad "the task family's runs: $(cut -d, -f1-6 "$work/f/results.csv")"
grep -q "^task,crossings\|,ch3_crossings_K4_s3_0,4," "$work/f/results.csv" && ok || bad "the task family's names and crossings: $(cut -d, -f1-7 "$work/f/results.csv")"
# the generated tasks are pinned: a run's id hashes its config, so a generator that draws other tasks
# for the same `tasks` section would make every earlier sweep of the family run again
[ "$(awk -F, 'NR > 1 {printf "%s %s ", $1, $5}' "$work/f/results.csv")" = "fa142601a916be06 ch3_crossings_K2_s3_0 6f8634cc930adc32 ch3_crossings_K4_s3_0 " ] && ok ||
  bad "the generated tasks changed (ids, tasks): $(awk -F, 'NR > 1 {printf "%s %s ", $1, $5}' "$work/f/results.csv")"
id=$(awk -F, 'NR == 2 {print $1}' "$work/f/results.csv")
"$bbplan" instantaneous "$work/f/runs/$id/config.yaml" --out "$work/alone" 2>/dev/null && ok || bad "a generated config does not run alone"

# 5b. closed tasks (periodic splines), run in the sweep and read by the roadmap as cyclic (it shifts
# them onto a coregular value: 18 closed routes at K = 2), and crank variants of the 3R-VSA
cat >"$work/closed.yaml" <<EOF
tasks: {family: ch3_crossings, crossings: [2], ends: periodic, count: 1, seed: 5}
methods: [instantaneous]
EOF
"$bbplan" sweep "$work/closed.yaml" --out "$work/c" --quiet 2>"$work/c.err"
[ "$(grep -c ',ok,' "$work/c/results.csv")" -eq 1 ] && ok || bad "the closed task's run: $(cut -d, -f1-6 "$work/c/results.csv")"
grep -q ',ch3_crossings_K2_periodic_s5_0,2,' "$work/c/results.csv" && ok || bad "the closed task's name: $(cut -d, -f1-7 "$work/c/results.csv")"
id=$(awk -F, 'NR == 2 {print $1}' "$work/c/results.csv")
"$bbplan" roadmap "$work/c/runs/$id/config.yaml" --out "$work/c_roadmap" 2>/dev/null &&
  grep -q '"boundary": "periodic"' "$work/c_roadmap/summary.json" && grep -q '"homotopy_classes": 18,' "$work/c_roadmap/summary.json" && ok ||
  bad "the closed task's roadmap: not 18 periodic classes: $(head -c 300 "$work/c_roadmap/summary.json" 2>/dev/null)"
cat >"$work/crank.yaml" <<EOF
tasks: {family: ch4_crank, count: 3, seed: 2, aspect_ratio: [2, 10]}
methods: [instantaneous]
EOF
"$bbplan" sweep "$work/crank.yaml" --out "$work/crank" --quiet 2>"$work/crank.err"
[ "$(grep -c ',ok,' "$work/crank/results.csv")" -eq 3 ] && ok || bad "the crank variants: $(cut -d, -f1-6 "$work/crank/results.csv")"
[ "$(cat "$work"/crank/runs/*/config.yaml | grep 'aspect_ratio: ' | sort -u | wc -l)" -eq 3 ] && ok ||
  bad "the crank variants do not differ in their aspect ratios"
# every crank drawn lies inside the dexterous W-sheet, which the Ch. 4 roadmap needs (seed 11 drew
# task 2 at |p| = 0.85 before the family kept 0.02 inside its rims: refused by dp and solve)
cat >"$work/crank11.yaml" <<EOF
tasks: {family: ch4_crank, count: 4, seed: 11, aspect_ratio: [1, 20]}
methods: [dp]
EOF
"$bbplan" sweep "$work/crank11.yaml" --out "$work/crank11" --quiet 2>"$work/crank11.err"
[ "$(grep -c ',ok,' "$work/crank11/results.csv")" -eq 4 ] && ok || bad "the seed-11 cranks on the roadmap-free DP: $(cut -d, -f1-6 "$work/crank11/results.csv")"

# 6. bad sweep files: one line naming the key, exit 2
expect_error() {  # description, regex, sweep text
  printf '%s\n' "$3" >"$work/bad.yaml"
  "$bbplan" sweep "$work/bad.yaml" --out "$work/bad_out" >/dev/null 2>"$work/e.err"
  local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$work/e.err")" -eq 1 ] && grep -qE "$2" "$work/e.err"; then ok; else bad "$1: exit $rc, '$(cat "$work/e.err")'"; fi
}
expect_error "no methods" "methods: expected a list" "base: $src/experiments/ch3_task1.yaml"
expect_error "an unknown method" "methods\[0\]: 'frobnicate' is not a sweep method" "{base: $src/experiments/ch3_task1.yaml, methods: [frobnicate]}"
expect_error "a missing base" "base: 'nowhere.yaml' is not a file" "{base: nowhere.yaml, methods: [solve]}"
expect_error "an axis without values" "axes.bb.bound_window: expected a non-empty list" "{base: $src/experiments/ch3_task1.yaml, axes: {bb.bound_window: 3}, methods: [solve]}"
expect_error "zipped lists of two lengths" "axes.zip\[0\].b.y: zipped lists must have the same length" "{base: $src/experiments/ch3_task1.yaml, axes: {zip: [{a.x: [1, 2], b.y: [1]}]}, methods: [solve]}"
expect_error "an unknown option" "methods\[0\].solve.seeds: unknown option of solve" "{base: $src/experiments/ch3_task1.yaml, methods: [{solve: {seeds: 3}}]}"
expect_error "an unknown key" "^bbplan: error: axis: unknown key" "{base: $src/experiments/ch3_task1.yaml, axis: {}, methods: [solve]}"
expect_error "crossings out of range" "tasks.crossings\[0\]: expected a whole number in \[2, 48\]" "{tasks: {crossings: [60]}, methods: [solve]}"
expect_error "an odd closed task" "tasks.crossings: 3 is odd" "{tasks: {crossings: [2, 3], ends: periodic}, methods: [solve]}"
expect_error "a crank with crossings" "tasks.crossings: the ch4_crank family has no crossing count" "{tasks: {family: ch4_crank, crossings: [2]}, methods: [solve]}"
expect_error "an aspect ratio below 1" "tasks.aspect_ratio: expected .lo, hi. with 1 <= lo" "{tasks: {family: ch4_crank, aspect_ratio: [0.5, 2]}, methods: [solve]}"
expect_error "an aspect ratio for splines" "tasks.aspect_ratio: only the ch4_crank family" "{tasks: {crossings: [2], aspect_ratio: [2, 3]}, methods: [solve]}"
expect_error "a dwell at K = 2" "tasks.dwell: needs crossing counts of 4 or more" "{tasks: {crossings: [2, 4], dwell: true}, methods: [solve]}"
expect_error "an unknown family" "tasks.family: 'ch5' is not a task family" "{tasks: {family: ch5, crossings: [2]}, methods: [solve]}"
mkdir -p "$work/foreign" && touch "$work/foreign/mine.txt"
"$bbplan" sweep "$work/small.yaml" --out "$work/foreign" >/dev/null 2>"$work/e.err"
rc=$?
[ $rc -eq 2 ] && grep -q "holds 'mine.txt' and is not an earlier sweep's folder" "$work/e.err" && ok || bad "a foreign folder: exit $rc, '$(cat "$work/e.err")'"

echo "sweep_test: $passed passed, $failed failed"
[ $failed -eq 0 ]
