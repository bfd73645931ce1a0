#!/usr/bin/env bash
# End-to-end test that the workbench never loses or mixes a user's work (the real binary in tmux):
#  - a new session in a missing folder is refused at start;
#  - a second workbench on a session is told who holds it and may view it read-only; optimize
#    --session is refused while a workbench holds it; a stale lock (SIGKILL) is taken over;
#  - quit without saving does not bring the edits back;
#  - after SIGKILL and after SIGHUP the reopened state is the one on screen (design, settings,
#    selection), also after going back to an already-evaluated design;
#  - save as onto another session asks first;
#  - open is refused while the optimizer runs, and a stopped run never reaches the new file;
#  - an edit while the optimizer is paused is where the next iteration starts;
#  - after the run ended, n says so and starts a new run.
# Every wait polls the screen with a generous timeout (a loaded 2-core machine).
# Usage: tui_safety.sh PATH-TO-ROTORHQ REPO-ROOT
set -u
exe=${1:?usage: tui_safety.sh PATH-TO-ROTORHQ REPO-ROOT}
command -v tmux >/dev/null 2>&1 || { echo "tui_safety: SKIPPED, tmux is not installed"; exit 0; }

tmp=$(mktemp -d)
sock="rotorhq-safety-$$"
cleanup() {
  tmux -L "$sock" kill-server >/dev/null 2>&1
  sleep 0.5
  rm -rf "$tmp" 2>/dev/null || { sleep 1; rm -rf "$tmp"; }
}
trap cleanup EXIT
win=main
cap() { tmux -L "$sock" capture-pane -p -t "$win" 2>/dev/null; }
keys() { tmux -L "$sock" send-keys -t "$win" "$@"; }
fail() {
  echo "tui_safety: FAIL: $*"
  echo "--- last screen ($win) ---"
  cap
  exit 1
}
# Waits up to $2 seconds (default 30) for the screen to match the extended regex $1.
wait_for() {
  local deadline=$(( $(date +%s) + ${2:-30} ))
  while [ "$(date +%s)" -le "$deadline" ]; do
    cap | grep -Eq -- "$1" && return 0
    sleep 0.2
  done
  return 1
}
wait_ready() { sleep 0.3; wait_for '^ready' "${1:-60}"; }
# Closes the message log (l) and waits until the panels are back.
close_log() { keys Escape; wait_for '─ Design variables' 10 || fail "the message log did not close"; }
# Starts the workbench on $2 in tmux session $1 (100x30) and makes it the current one.
start() {
  win=$1
  tmux -L "$sock" new-session -d -s "$1" -x 100 -y 30 \
    "cd '$tmp' && env LANG=C.UTF-8 TERM=xterm-256color '$exe' tui '$2'; rc=\$?; printf '\\033[?1049l\\033[H\\033[2J'; echo \"rotorhq exited with \$rc\"; sleep 600"
}
# The rotorhq process of tmux session $1.
pid_of() {
  local shell_pid
  shell_pid=$(tmux -L "$sock" display-message -p -t "$1" '#{pane_pid}')
  pgrep -P "$shell_pid" -x rotorhq | head -n 1
}
json_value() {  # json_value FILE KEY-PATH (e.g. design.k_p), via the session's own reader
  "$exe" session show --session "$1" --json 2>/dev/null |
    python3 -c "import json,sys; v=json.load(sys.stdin)
for k in sys.argv[1].split('.'): v=v[k]
print(v)" "$2"
}

s="$tmp/s.json"
"$exe" session new --session "$s" >/dev/null 2>&1 || fail "session new failed"

# 7. A missing folder: one sentence at start, exit 2, before the screen is taken.
out=$("$exe" tui "$tmp/no-such-folder/x.json" 2>&1 </dev/null); rc=$?
[ "$rc" = 2 ] || fail "tui in a missing folder exited with $rc: $out"
echo "$out" | grep -q "no-such-folder' does not exist" || fail "no clear message for a missing folder: $out"

# 8. Two workbenches on one session.
start a "$s"
wait_for 'Level [123]' 60 || fail "the first workbench did not draw"
wait_ready || fail "the first evaluation did not finish"
pid_a=$(pid_of a)
start b "$s"
wait_for "in use by pid $pid_a on host" 30 || fail "the second workbench was not told who holds the session"
wait_for 'r open read-only' 5 || fail "no read-only choice"
keys r
wait_for '\[read-only\]' 10 || fail "no read-only mark in the header"
wait_ready || fail "the read-only view did not evaluate"
keys s
wait_for 'read-only: S saves a copy' 10 || fail "s in the read-only view was not refused"
keys q
wait_for 'rotorhq exited with 0' 10 || fail "the read-only view did not quit"
[ -e "$s.journal" ] && grep -q '"seq"' "$s.journal" && [ "$(grep -c . "$s.journal")" -gt 3 ] &&
  fail "the read-only view wrote to the journal"
out=$("$exe" optimize --session "$s" --max-iter 1 --quiet 2>&1); rc=$?
[ "$rc" = 2 ] || fail "optimize --session ran while a workbench holds the session (exit $rc): $out"
echo "$out" | grep -q "in use by pid $pid_a" || fail "optimize did not name the holder: $out"
# session show names the workbench that has it open, and recovers nothing (no crash happened).
out=$("$exe" session show --session "$s" 2>&1 >/dev/null) || fail "session show of an open session: $out"
echo "$out" | grep -q "is open in pid $pid_a" || fail "session show did not say who has it open: $out"
echo "$out" | grep -q "Recovered" && fail "session show of an open session spoke of recovery: $out"
win=a
kill -KILL "$pid_a"
wait_for 'rotorhq exited with 137' 10 || fail "the first workbench was not killed"
start c "$s"
wait_ready || fail "no evaluation after taking the lock over"
keys l  # the message log: everything opening said, whole
wait_for "took over the lock of pid $pid_a on .*, which is no longer running" 10 ||
  fail "the stale lock was not taken over with a message"
close_log

# 2. Quit without saving: the edits do not come back.
keys Escape + +
wait_for 'k_p = k_φ +-0\.0900' 10 || fail "the two nudges did not reach the screen"
wait_ready || fail "the edited design was not evaluated"
keys q
wait_for 'quitting without saving loses' 10 || fail "the quit question does not say what is lost"
keys y
wait_for 'rotorhq exited with 0' 10 || fail "q y did not quit"
[ "$(json_value "$s" design.k_p)" = "-0.1" ] || fail "quit without saving kept k_p = $(json_value "$s" design.k_p)"
[ -e "$s.journal.discarded" ] || fail "the discarded work was not kept aside"

# 4. SIGKILL, then SIGHUP: the reopened state is the one on screen.
start d "$s"
wait_ready || fail "no evaluation on reopening"
cap | grep -q 'Recovered' && fail "the discarded edits were recovered"
keys +
wait_for 'k_p = k_φ +-0\.0950' 10 || fail "the nudge did not reach the screen"
wait_ready || fail "the nudged design was not evaluated"
keys -
wait_for 'k_p = k_φ +-0\.1000' 10 || fail "the way back did not reach the screen"
keys a
wait_for 'optimizer algorithm: ccsa' 10 || fail "a did not change the algorithm"
keys g
wait_for 'quickness gradients: tf21' 10 || fail "g did not change the gradient method"
keys Down
sleep 1
kill -KILL "$(pid_of d)"
wait_for 'rotorhq exited with 137' 10 || fail "kill -9 did not end the workbench"
start e "$s"
wait_ready || fail "no evaluation after SIGKILL"
keys l
wait_for 'Recovered the unsaved state' 10 || fail "the state was not recovered after SIGKILL"
close_log
cap | grep -Eq '▸k_q' || fail "the selection (k_q) was not restored after SIGKILL"
cap | grep -Eq 'k_p = k_φ +-0\.1000' || fail "the design on screen (k_p = -0.1) was not restored after SIGKILL"
keys p
wait_for 'algorithm +ccsa' 10 || fail "the algorithm (ccsa) was not restored after SIGKILL"
cap | grep -Eq 'gradient +tf21' || fail "the gradient method (tf21) was not restored after SIGKILL"
keys p + A
wait_for 'k_q +0\.3100' 10 || fail "the nudge of k_q did not reach the screen"
wait_for 'optimizer algorithm: slsqp' 10 || fail "A did not change the algorithm back"
sleep 1
kill -HUP "$(pid_of e)"
wait_for 'rotorhq exited with 0' 10 || fail "SIGHUP did not end the workbench cleanly"
start f "$s"
wait_ready || fail "no evaluation after SIGHUP"
cap | grep -Eq 'k_q +0\.3100' || fail "the design on screen (k_q = 0.31) was not restored after SIGHUP"
keys p
wait_for 'algorithm +slsqp' 10 || fail "the algorithm was not restored after SIGHUP"
keys p

# 5. Save as onto another session asks first.
other="$tmp/other.json"
"$exe" session new --session "$other" >/dev/null 2>&1
cp "$other" "$tmp/other.copy"
keys S C-u
keys -l "$other"
keys Enter
wait_for 'is another session file: replace' 10 || fail "save as onto another session did not ask"
keys n
wait_for 'save as:' 5 || fail "n did not return to the file name"
keys Escape
cmp -s "$other" "$tmp/other.copy" || fail "the other session file was changed"

# 1. Open while the optimizer runs is refused; a stopped run never reaches the new file.
fresh="$tmp/fresh.json"
"$exe" session new --session "$fresh" >/dev/null 2>&1
# Short runs in the fresh session: at most two iterations each.
sed -i 's/"max_iterations": [0-9]*/"max_iterations": 2/' "$fresh"
"$exe" session validate --session "$fresh" >/dev/null || fail "the edited session does not validate"
wait_ready 120
keys r
wait_for 'opt(imizer|\.) running' 30 || fail "r did not run the optimizer"
keys o
wait_for 'the optimizer is running: stop it' 10 || fail "o while running was not refused"
keys x
wait_for 'opt(imizer|\.) stopped' 120 || fail "x did not stop the optimizer"
keys o
if wait_for 'opening another file loses' 5; then keys y; fi
wait_for 'open:' 10 || fail "o did not ask for a file"
keys -l "$fresh"
keys Enter
wait_for "opened $fresh" 20 || fail "the fresh session did not open"
wait_ready 60
sleep 2
if [ -e "$fresh.journal" ] && grep -q '"kind":"iteration"' "$fresh.journal"; then
  fail "the old run's iteration went into the new file's journal"
fi
cap | grep -Eq 'iteration [1-9]' && fail "the new session shows the old run's iteration"
# 3. An edit while paused is where the next iteration starts.
keys s
wait_for "saved $fresh" 10 || fail "s did not save"
keys n
wait_for 'opt(imizer|\.) paused' 240 || fail "n did not pause after one iteration"
wait_ready 120 || fail "the iteration's design was not evaluated"
keys Enter C-u  # k_p, the selection of the fresh session
keys -l " -0.2"
keys Enter
wait_for 'k_p set to -0\.2000' 10 || fail "the value was not accepted"
keys n
wait_for 'one iteration from the design on screen \(it was changed while paused\)' 10 ||
  fail "n after an edit while paused did not say where it starts"

# 6. After the run ended, n says so and starts a new run.
wait_for 'opt(imizer|\.) (paused|converged|failed)' 240 || fail "the restarted run did not pause"
keys r
wait_for 'after [0-9]+ iterations? of this run' 300 || fail "the end of the run was not reported"
keys n
sleep 1
keys l  # the new run may end at once: its start is in the log
wait_for 'in a new run from the design on screen' 10 || fail "n after the end did not start a new run"
close_log
wait_for 'opt(imizer|\.) (paused|converged|failed)' 240 || fail "the new run did not stop"

keys q
wait_for 'rotorhq exited with 0' 10 || { keys y; wait_for 'rotorhq exited with 0' 10 || fail "q did not quit"; }
echo "tui_safety: PASS (missing folder, lock and read-only view, stale lock, quit discards, SIGKILL/SIGHUP state, save-as question, paused edit, run end, open during a run)"
