#!/usr/bin/env bash
# rotorhq study through the real binary (README "Trade studies"):
#  1. the same grid on 1 thread, on 2 threads and (when this rotorhq was built with MPI) under
#     `mpirun --oversubscribe -n 3` gives the same CSV, byte for byte;
#  2. a Latin-hypercube run killed with SIGKILL mid-way, then --resume'd, gives the CSV of an
#     uninterrupted run (no point lost, none computed twice), also when the kill tore the last row;
#     and an MPI run whose rank dies is resumed the same way;
#  3. a Monte Carlo study in a session: its description and summary are saved in the session,
#     `--study NAME` runs it again from the session, points the model cannot use are rows with a
#     status, not holes;
#  4. bad input: one sentence, exit 2, no file touched.
# Usage: study.sh PATH-TO-ROTORHQ REPO-ROOT. ROTORHQ_MPIEXEC (set by CMake when MPI was found) is
# the mpirun to use. Tests and CI run as root, where Open MPI refuses to start unless allowed: this
# harness allows it (OMPI_ALLOW_RUN_AS_ROOT*), the product does not.
set -u
exe=$1
source "$2/tests/e2e/lib/checks.bash"
cd "$TMP" || exit 1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Open MPI's shared-memory transport wants a writable session folder; keep it in the test's folder.
export OMPI_MCA_orte_tmpdir_base="$TMP" TMPDIR="$TMP"
mpi=${ROTORHQ_MPIEXEC:-}

grid=(--kind grid --vary k_beta=50000:110000:3 --vary k_zeta=100000:200000:3)
lhs=(--kind lhs --vary k_beta=50000:110000 --vary k_p=-0.2:-0.05 --points 24 --seed 7)

# 1. The same rows on 1 and 2 threads and under MPI.
ok "grid on 1 thread" "$exe" study "${grid[@]}" -o one.csv --threads 1 --quiet
ok "grid on 2 threads" "$exe" study "${grid[@]}" -o two.csv --threads 2 --quiet
[ "$(grep -c '' one.csv)" = 10 ] || fail "the 3 x 3 grid's CSV has $(grep -c '' one.csv) lines, not a header and 9 rows"
cmp -s one.csv two.csv || fail "the grid on 2 threads differs from the grid on 1 thread"
cut -d, -f1 one.csv | tail -n +2 | tr '\n' ' ' | grep -qx '0 1 2 3 4 5 6 7 8 ' ||
  fail "the grid's rows are not in index order: $(cut -d, -f1 one.csv | tr '\n' ' ')"
python3 - one.csv <<'EOF' || fail "the grid's rows are not what was asked"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
kb = sorted({float(r["k_beta"]) for r in rows}); kz = sorted({float(r["k_zeta"]) for r in rows})
assert kb == [50000, 80000, 110000] and kz == [100000, 150000, 200000], (kb, kz)
assert all(r["status"] == "ok" for r in rows), [r["status"] for r in rows]
for r in rows:  # every constraint has a value and the design's level is the worst constraint level
    g = {k: v for k, v in r.items() if k.startswith("g:")}
    assert len(g) >= 15 and all(v != "" for v in g.values()), r
    # The design's Level is the worst of the optimized criteria's (check-only ones excluded).
    levels = [int(v) for k, v in r.items() if k.startswith("level:") and v]
    assert r["level"] == "" or 1 <= int(r["level"]) <= max(levels), (r["level"], levels)
    assert (r["feasible"] == "1") == (float(r["violation"]) == 0.0), r
EOF
if [ -n "$mpi" ]; then
  ok "grid under mpirun -n 3" "$mpi" --oversubscribe -n 3 "$exe" study "${grid[@]}" -o mpi.csv --quiet
  cmp -s one.csv mpi.csv || fail "the grid under mpirun -n 3 differs from the one-process run"
  ok "grid under mpirun -n 2" "$mpi" --oversubscribe -n 2 "$exe" study "${grid[@]}" -o mpi2.csv --quiet
  cmp -s one.csv mpi2.csv || fail "the grid under mpirun -n 2 differs from the one-process run"
else
  echo "note: this rotorhq was built without MPI; the mpirun checks are skipped"
fi

# 2. Killed and resumed: the rows of an uninterrupted run.
ok "lhs uninterrupted" "$exe" study "${lhs[@]}" -o full.csv --quiet
pid=0
"$exe" study "${lhs[@]}" -o part.csv --threads 2 --quiet & pid=$!
for _ in $(seq 1 300); do
  [ -f part.csv ] && [ "$(grep -c '' part.csv)" -ge 6 ] && break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
have=$(($(grep -c '' part.csv) - 1))
[ "$have" -ge 5 ] && [ "$have" -lt 24 ] || fail "the killed run left $have rows (expected some, not all)"
usage_error "a CSV with rows is not overwritten" "--resume" "$exe" study "${lhs[@]}" -o part.csv
ok "resume" "$exe" study "${lhs[@]}" -o part.csv --resume
grep -q "$have kept from the earlier run" "$TMP/out" || fail "resume does not say it kept $have rows: $(head -1 "$TMP/out")"
cmp -s full.csv part.csv || fail "the killed and resumed run differs from the uninterrupted one"
# A torn last row (a kill in the middle of a write) is dropped and its point computed again.
head -n 8 full.csv >torn.csv
cp full.csv.basis torn.csv.basis  # what the run that tore it had written beside it
sed -n 9p full.csv | head -c 40 >>torn.csv
ok "resume after a torn row" "$exe" study "${lhs[@]}" -o torn.csv --resume
grep -q "torn last row dropped" "$TMP/out" || fail "resume does not say it dropped the torn row"
cmp -s full.csv torn.csv || fail "the run resumed after a torn row differs from the uninterrupted one"
if [ -n "$mpi" ]; then
  # One rank dies: the whole job ends; --resume (on one process) completes it.
  "$mpi" --oversubscribe -n 3 "$exe" study "${lhs[@]}" -o mpikill.csv --quiet >/dev/null 2>&1 & pid=$!
  for _ in $(seq 1 300); do
    [ -f mpikill.csv ] && [ "$(grep -c '' mpikill.csv)" -ge 6 ] && break
    sleep 0.05
  done
  # Kill one rank (not mpirun): Open MPI then ends the whole job. Wait until every rank is gone
  # (mpirun may return before the last rank has exited and let go of the CSV's lock).
  ranks() { pgrep -f -- "^$exe study .*-o mpikill.csv" || true; }
  victim=$(ranks | tail -n 1)
  [ -n "$victim" ] && kill -9 "$victim"
  for _ in $(seq 1 200); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  for _ in $(seq 1 200); do [ -z "$(ranks)" ] && break; sleep 0.1; done
  [ -z "$(ranks)" ] || { fail "ranks of the killed MPI job are still running: $(ranks | tr '\n' ' ')"; pkill -9 -f -- "^$exe study .*-o mpikill.csv"; sleep 1; }
  ok "resume after a rank died" "$exe" study "${lhs[@]}" -o mpikill.csv --resume --quiet
  cmp -s full.csv mpikill.csv || fail "the MPI run resumed after a rank died differs from the uninterrupted one"
fi

# 3. A Monte Carlo study kept in a session, and run again from it.
mc=(--session s.json --name robust --kind montecarlo --param ixx=normal:10% --param lock_number=normal:5%
    --param hinge_offset=uniform:-0.02:0.04 --points 12)
ok "montecarlo in a session" "$exe" study "${mc[@]}" --json
python3 - s.json s.robust.csv "$TMP/out" <<'EOF' || fail "the session's study or its CSV is wrong"
import csv, json, sys
s = json.load(open(sys.argv[1]))
(st,) = s["studies"]
assert st["name"] == "robust" and st["kind"] == "montecarlo" and st["points"] == 12, st
assert [p["name"] for p in st["parameters"]] == ["ixx", "lock_number", "hinge_offset"], st
assert st["csv"] == "s.robust.csv", st["csv"]
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 12
bad = [r for r in rows if float(r["hinge_offset"]) < 0]
assert bad and all(r["status"] == "invalid" and "hinge" in r["message"] for r in bad), bad
good = [r for r in rows if r["status"] == "ok"]
assert good and all(r["g:roll quickness"] != "" for r in good)
summ = st["summary"]
assert summ["done"] == 12 and summ["by_status"]["invalid"] == len(bad), summ
# The probability of leaving Level 1 counts the points that could not be evaluated as not Level 1.
# The probability of leaving Level 1 is over the points whose Level is determined; the others
# (not evaluated, or a graded criterion without a Level there) are counted apart.
assert summ["level_determined"] + summ["level_undetermined"] + summ["not_evaluated"] == 12, summ
assert summ["not_evaluated"] == len(bad), summ
if summ["level_determined"]:
    assert abs(summ["probability_of_leaving_level1"] - (1 - summ["level1"] / summ["level_determined"])) < 1e-12
out = json.load(open(sys.argv[3]))
assert out["complete"] is True and out["computed"] == 12, out
EOF
ok "a grid in the same session" "$exe" study --session s.json --name map "${grid[@]}" --quiet
python3 -c "import json,sys; s=json.load(open('s.json')); assert [x['name'] for x in s['studies']] == ['robust','map'], s['studies']; assert 'points' not in s['studies'][1]" ||
  fail "the session does not keep both studies"
ok "session show lists the studies" "$exe" session show --session s.json
grep -q 'Studies: 2 studies' "$TMP/out" && grep -q '"map": grid k_beta x k_zeta, 9 of 9 points' "$TMP/out" ||
  fail "session show does not list the studies: $(grep -A3 Studies "$TMP/out")"
ok "the session's study again" "$exe" study --session s.json --study robust --overwrite --quiet
usage_error "unknown study" 'no study "nope"' "$exe" study --session s.json --study nope
usage_error "same name, another study" "another description" "$exe" study --session s.json --name robust --kind lhs --vary k_beta=50000:110000 --points 3

# The pictures: a grid's map (Level regions, the g = 0 contour, the design) and a Monte Carlo
# histogram, well-formed SVG.
ok "the map as SVG" "$exe" study --session s.json --study map --resume --svg map.svg --svg-constraint "pitch quickness" --quiet
ok "the histogram as SVG" "$exe" study --session s.json --study robust --resume --svg mc.svg --quiet
python3 - map.svg mc.svg <<'EOF' || fail "the study's SVG pictures are wrong"
import sys, xml.etree.ElementTree as ET
m = open(sys.argv[1]).read(); ET.fromstring(m)
assert "pitch quickness over k_beta and k_zeta" in m and "current design" in m and "Level 1" in m, m[:500]
h = open(sys.argv[2]).read(); ET.fromstring(h)
assert "P(violated)" in h and "g = 0" in h, h[:500]
EOF
usage_error "a constraint the problem has not" "is not a constraint of the problem" "$exe" study --session s.json --study map --resume --svg x.svg --svg-constraint nope

# 4. Bad input: one sentence, exit 2, nothing written.
usage_error "no kind" "--kind" "$exe" study
usage_error "unknown kind" "unknown kind" "$exe" study --kind sweep
usage_error "out of bounds" "leaves k_beta's bounds" "$exe" study --kind grid --vary k_beta=1:1e9:3 -o x.csv
usage_error "bad count" "count" "$exe" study --kind grid --vary k_beta=50000:110000:1 -o x.csv
usage_error "four grid variables" "1 to 3 design variables" "$exe" study --kind grid --vary k_p=-0.2:-0.1:2 --vary k_q=-0.2:-0.1:2 --vary k_beta=50000:60000:2 --vary k_zeta=100000:110000:2 -o x.csv
usage_error "unknown parameter" "unknown parameter" "$exe" study --kind montecarlo --param mass=normal:1:1 -o x.csv
usage_error "bad sd" "standard deviation" "$exe" study --kind montecarlo --param ixx=normal:1000:0 -o x.csv
usage_error "bad --vary" "NAME=LOWER:UPPER" "$exe" study --kind lhs --vary k_beta -o x.csv
usage_error "a grid's seed" "--seed is not an option of a grid" "$exe" study --kind grid --vary k_beta=50000:110000:3 --seed 2 -o x.csv
usage_error "iterations of a grid" "--max-iterations is an option of a multistart" "$exe" study --kind grid --vary k_beta=50000:110000:3 --max-iterations 3 -o x.csv
usage_error "a count that is not whole" "not a whole number" "$exe" study --kind grid --vary k_beta=50000:110000:2.5 -o x.csv
usage_error "two ways to the blade inertia" "both set the blade inertia" "$exe" study --kind montecarlo --param lock_number=normal:5% --param blade_inertia=normal:5% -o x.csv
usage_error "a map of one variable" "varies one" "$exe" study --kind grid --vary k_beta=50000:110000:3 -o x.csv --svg x.svg
[ ! -e x.csv ] || fail "a rejected study wrote x.csv"
ls ./*.lock >/dev/null 2>&1 && fail "refused or finished runs left lock files: $(ls ./*.lock)"
# Rows computed for another design are not resumed into: the session's k_p changes, --resume refuses.
python3 -c "import json; s=json.load(open('s.json')); s['design']['k_p']=-0.12; json.dump(s, open('s.json','w'), indent=2)"
usage_error "resume after the design changed" "computed for another design" "$exe" study --session s.json --study map --resume
cp one.csv keep.csv
usage_error "another study's CSV" "not this study's CSV" "$exe" study "${lhs[@]}" -o keep.csv --resume
cmp -s one.csv keep.csv || fail "resuming into another study's CSV changed it"

[ "$FAILS" = 0 ] && echo "study: all checks passed"
exit $((FAILS > 0))
