#!/usr/bin/env bash
# Every command takes --session FILE. For each command: a missing file is created from the
# default preset (saying so), the session's design is the one used, and a bad session file is refused
# with exit 2, one sentence naming the file, and the file untouched.
# Usage: every_command_session.sh PATH-TO-ROTORHQ REPO-ROOT
set -u
exe=$(realpath "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
cd "$tmp" || exit 1

# The commands, with the arguments that make each one quick.
commands=(
  "trim"
  "linearize"
  "modes"
  "simulate --duration 0.5"
  "eval"
  "gradient --method tf31"
  "optimize --max-iter 0 --quiet"
  "analyze bandwidth --type acah --input 0 --output 6"
  "reproduce table1 --quick --out out-REPLACE"
)

# A bad file: a whole session whose "name" is a number.
"$exe" session new --session good.json >/dev/null || fail "session new"
python3 -c 'import json; d=json.load(open("good.json")); d["name"]=3; json.dump(d, open("bad.json","w"), indent=2)'
bad_sum=$(sha256sum bad.json)
n=0
for c in "${commands[@]}"; do
  n=$((n + 1))
  args=${c//REPLACE/$n}
  # A missing file: created, and said so.
  # shellcheck disable=SC2086
  out=$(timeout 120 "$exe" $args --session "new$n.json" 2>&1 >/dev/null)
  code=$?
  [ "$code" = 0 ] || fail "$c --session new$n.json: exit $code: $out"
  [ -f "new$n.json" ] || fail "$c: new$n.json was not created"
  case "$out" in *"did not exist; created it from preset bo105-hover"*) ;; *) fail "$c: no creation notice: $out" ;; esac
  # A bad file: refused, exit 2, one sentence naming the file, the file untouched.
  # shellcheck disable=SC2086
  out=$(timeout 60 "$exe" ${args//out-/bad-out-} --session bad.json 2>&1 >/dev/null)
  code=$?
  [ "$code" = 2 ] || fail "$c --session bad.json: exit $code, expected 2: $out"
  [ "$(printf '%s\n' "$out" | grep -c .)" = 1 ] || fail "$c: not one line: $out"
  case "$out" in *"bad.json"*"name"*) ;; *) fail "$c: the message does not name bad.json and the key: $out" ;; esac
  [ "$(sha256sum bad.json)" = "$bad_sum" ] || fail "$c: bad.json changed"
done

# The session's design is the one the commands use: a session whose a1 is 4 rad/s trims and evaluates
# differently from the default, and eval reports it.
python3 -c 'import json,sys; d=json.load(open("new1.json")); d["design"]["a1"]=4.0; json.dump(d, open("a1.json","w"))'
j_default=$("$exe" eval --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["objective"])' 2>/dev/null)
j_session=$("$exe" eval --session a1.json --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["objective"])' 2>/dev/null)
[ -n "$j_default" ] && [ -n "$j_session" ] || fail "eval --json lacks objective"
[ "$j_default" != "$j_session" ] || fail "eval --session a1.json gives the default's effort $j_default"
"$exe" eval --session a1.json 2>/dev/null | grep -q "a1.json" || fail "eval does not name the session it evaluated"

# Every constraint name the error message lists is accepted by gradient --constraint (the hyphenated
# "closed-loop stability" was refused once).
listed=$("$exe" gradient --constraint nonsense 2>&1 >/dev/null | sed -n 's/.*known: \(.*\)\./\1/p')
[ -n "$listed" ] || fail "gradient --constraint nonsense does not list the known constraints"
IFS=',' read -ra names <<<"$listed"
for name in "${names[@]}"; do
  name=${name# }
  case "$name" in *quickness*) continue ;; esac  # quickness gradients: the methods above
  timeout 120 "$exe" gradient --constraint "$name" --json >/dev/null 2>"$tmp/err" ||
    fail "gradient --constraint '$name' is refused: $(head -c 200 "$tmp/err")"
done

# Classes and the design margin on the command line: one class per constraint (a second is refused,
# exit 2, naming both options), the margin in range, a switched-off constraint reported as off, and
# the margin in force in eval --json.
"$exe" eval --soft "pitch quickness" --objective "pitch quickness" >/dev/null 2>"$tmp/err"
[ $? = 2 ] && grep -q -- "--soft and --objective" "$tmp/err" ||
  fail "two classes for one constraint are not refused: $(head -c 200 "$tmp/err")"
"$exe" eval --margin 60 >/dev/null 2>"$tmp/err"
[ $? = 2 ] && grep -q "design margin" "$tmp/err" || fail "--margin 60 is not refused"
"$exe" optimize --max-margin --margin 10 --no-save >/dev/null 2>"$tmp/err"
[ $? = 2 ] || fail "--margin with --max-margin is not refused"
"$exe" eval --json --margin 10 --off "heave response" --soft "yaw bandwidth" >"$tmp/m.json" ||
  fail "eval --margin 10 --off ... failed"
python3 - "$tmp/m.json" <<'PY' || fail "eval --json classes/margin: $(cat "$tmp/py.err" 2>/dev/null)"
import json, sys
d = json.load(open(sys.argv[1]))
assert abs(d["design_margin"] - 0.10) < 1e-12, d["design_margin"]
c = {x["name"]: x for x in d["constraints"]}
assert c["heave response"]["status"] == "off" and c["heave response"]["feasible"] is None
assert c["yaw bandwidth"]["class"] == "soft"
assert all(x["class"] in ("hard", "soft", "objective", "check-only") for x in d["constraints"])
q = c["pitch quickness"]
assert abs(q["margin_to_boundary_percent"] - q["margin_to_shifted_boundary_percent"] - 10) < 1e-9
PY

[ "$failures" = 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "all passed: ${#commands[@]} commands take --session; classes and margins on the command line"
