# shellcheck shell=bash
# Shared by .ci/start and .ci/test: the Debian packages rotorhq needs (installed when missing, with
# progress), configuring and building a tree (with progress), and timing the phases. Source it; do not
# run it.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${ROTORHQ_BUILD_DIR:-$ROOT/build}
JOBS=${ROTORHQ_JOBS:-$(nproc)}

# Every Debian (12, bookworm) package rotorhq needs, one per line: the package, the group that needs
# it, and why. Adding a dependency is one line here. .ci/start installs the "build" group; .ci/test
# installs every group.
#   build  the Release tree in build/ (its configure also finds GoogleTest and Google Benchmark), and
#          the sanitizer tree in build-asan/ (gcc's libasan and libubsan come with build-essential)
#   test   what the test phases run besides the build (the end-to-end checks)
#   fuzz   the clang + libFuzzer tree in build-fuzz/
PACKAGE_TABLE='
build-essential     build  gcc, g++, make
cmake               build
pkg-config          build
libeigen3-dev       build
libsundials-dev     build  CVODE
libnlopt-cxx-dev    build
libncurses-dev      build  the workbench (ncursesw)
libfmt-dev          build
nlohmann-json3-dev  build
libcli11-dev        build
libgtest-dev        build  found by the configure of build/ and build-asan/
libgmock-dev        build
libbenchmark-dev    build  found by the configure of build/
libopenmpi-dev      build  rotorhq study under mpirun (MPI, optional at configure; libsundials-dev pulls it in too)
openmpi-bin         test   mpirun for tests/e2e/study.sh (the oversubscribed MPI runs)
tmux                test   tests/e2e/tui_tmux.sh drives the workbench in tmux
python3             test   the end-to-end checks edit and check JSON and CSV with it
chromium            test   tests/e2e/report.sh renders the HTML report headless (screenshots, PDF, layout)
fonts-dejavu-core   test   the font the report names, so its screenshots look as in the README
clang               fuzz
libclang-rt-14-dev  fuzz   libFuzzer and the sanitizer runtimes for clang
libomp-14-dev       fuzz   LLVM OpenMP: Debian SUNDIALSConfig.cmake requires OpenMP, with clang too
'

# The packages of the given groups, one per line.
packages_of() {
  local groups=" $* "
  local package group _
  while read -r package group _; do
    if [ -n "$package" ] && [[ $groups == *" $group "* ]]; then echo "$package"; fi
  done <<<"$PACKAGE_TABLE"
}

# "12 min 05 s" / "41 s".
format_duration() {
  local s=$1
  if [ "$s" -ge 60 ]; then printf '%d min %02d s' $((s / 60)) $((s % 60)); else printf '%d s' "$s"; fi
}

LOG_DIR=${ROTORHQ_LOG_DIR:-$BUILD/ci-logs}
mkdir -p "$LOG_DIR"

# Sets CPU_SECONDS to the CPU time (user + system, whole seconds) of all the child processes that have
# finished so far: a phase's share shows how long it takes on an idle machine (about half of it on 2
# cores for the parallel builds) when its wall-clock time is stretched by other load. Call it directly,
# not in $(...): `times` must run in this shell, not in a subshell (whose children are not these).
CPU_SECONDS=0
update_cpu_seconds() {
  times >"$LOG_DIR/.times"
  CPU_SECONDS=$(awk 'function sec(t) { split(t, a, "m"); return a[1] * 60 + a[2] }
    NR == 2 { printf "%d\n", sec($1) + sec($2) }' "$LOG_DIR/.times")
}

# Phases: `phase NAME` ends the previous phase (printing its duration and CPU time) and starts NAME;
# `end_phase` ends the current one; `print_phase_summary` lists every phase and the total. When the
# script exits non-zero, the EXIT trap names the phase that failed and prints the summary.
PHASE_NAMES=()
PHASE_SECONDS=()
PHASE_CPU=()
CURRENT_PHASE=""
PHASE_START=0
PHASE_CPU_START=0
SCRIPT_START=$(date +%s)
phase() {
  end_phase
  CURRENT_PHASE=$1
  PHASE_START=$(date +%s)
  update_cpu_seconds
  PHASE_CPU_START=$CPU_SECONDS
  echo "== $CURRENT_PHASE" >&2
}
end_phase() {
  [ -n "$CURRENT_PHASE" ] || return 0
  local seconds=$(($(date +%s) - PHASE_START))
  update_cpu_seconds
  local cpu=$((CPU_SECONDS - PHASE_CPU_START))
  PHASE_NAMES+=("$CURRENT_PHASE")
  PHASE_SECONDS+=("$seconds")
  PHASE_CPU+=("$cpu")
  echo "-- $CURRENT_PHASE: $(format_duration "$seconds") (CPU time $(format_duration "$cpu"))" >&2
  CURRENT_PHASE=""
}
print_phase_summary() {
  local i cpu=0
  echo "== phase durations (wall clock, CPU time)" >&2
  for i in "${!PHASE_NAMES[@]}"; do
    printf '   %-62s %12s %12s\n' "${PHASE_NAMES[$i]}" "$(format_duration "${PHASE_SECONDS[$i]}")" \
      "$(format_duration "${PHASE_CPU[$i]}")" >&2
    cpu=$((cpu + PHASE_CPU[i]))
  done
  printf '   %-62s %12s %12s\n' "total" "$(format_duration $(($(date +%s) - SCRIPT_START)))" \
    "$(format_duration "$cpu")" >&2
}
CLEANUP_COMMANDS=()
on_exit() {
  local rc=$?
  local c
  for c in "${CLEANUP_COMMANDS[@]}"; do eval "$c" || true; done
  if [ "$rc" -ne 0 ] && [ -n "$CURRENT_PHASE" ]; then
    local failed=$CURRENT_PHASE
    end_phase 2>/dev/null
    echo "== FAILED: $failed (exit status $rc)" >&2
    print_phase_summary
  fi
}
trap on_exit EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Shows progress read line by line from stdin as one line: rewritten in place when stderr is a
# terminal, otherwise printed each time the percentage passes a multiple of 10 (counted again for
# each stage, and when the percentage starts again). Input lines are PERCENT, STAGE and TEXT separated by $SEP; an empty PERCENT prints TEXT
# on a line of its own.
SEP=$'\x1f'

show_progress() {
  local label=$1
  local pct stage text last=-10 last_stage="" shown=0 tty=0
  [ -t 2 ] && tty=1
  while IFS=$SEP read -r pct stage text; do
    if [ -z "$pct" ]; then
      if [ "$tty" = 1 ] && [ "$shown" = 1 ]; then printf '\r\033[K' >&2; fi
      echo "$text" >&2
      continue
    fi
    if [ "$stage" != "$last_stage" ] || [ "$pct" -lt "$last" ]; then
      last=-10
      last_stage=$stage
    fi
    if [ "$tty" = 1 ]; then
      printf '\r\033[K%s %s %3d%%  %.50s' "$label" "$stage" "$pct" "$text" >&2
      shown=1
    elif [ $((pct / 10)) -gt $((last / 10)) ]; then
      printf '%s %s %3d%%  %s\n' "$label" "$stage" "$pct" "$text" >&2
      last=$pct
    fi
  done
  if [ "$tty" = 1 ] && [ "$shown" = 1 ]; then printf '\r\033[K' >&2; fi
}

# apt's machine-readable status lines (APT::Status-Fd) to show_progress input:
#   dlstatus:INDEX:PERCENT:Retrieving file 3 of 212
#   pmstatus:PACKAGE[:ARCH]:PERCENT:Unpacking libllvm14:amd64 (1:14.0.6-12)
#   pmerror:PACKAGE:PERCENT:MESSAGE
apt_status_to_progress() {
  local line kind rest pct text
  while IFS= read -r line; do
    kind=${line%%:*}
    rest=${line#*:}
    case $kind in
      dlstatus) rest=${rest#*:} ;;
      pmstatus | pmerror) ;;
      *) continue ;;
    esac
    # The first field that is a number is the percentage; the rest of the line is the message.
    pct=""
    while [ -n "$rest" ]; do
      local field=${rest%%:*}
      rest=${rest#"$field"}
      rest=${rest#:}
      if [[ $field =~ ^[0-9]+(\.[0-9]+)?$ ]]; then
        pct=${field%%.*}
        break
      fi
    done
    text=$rest
    case $kind in
      dlstatus) printf '%s\n' "$pct${SEP}downloading$SEP$text" ;;
      pmstatus) printf '%s\n' "$pct${SEP}installing$SEP$text" ;;
      pmerror) printf '%s\n' "$SEP${SEP}rotorhq: dpkg error: $text" ;;
    esac
  done
}

# Runs apt-get ARGS as root (sudo when not root), its output in LOG, its progress on stderr. On failure
# prints the end of the log.
apt_get() {
  local log=$1
  shift
  local sudo=()
  if [ "$(id -u)" != 0 ]; then
    if ! command -v sudo >/dev/null 2>&1; then
      echo "rotorhq: installing Debian packages needs root: install sudo, or run this as root" >&2
      return 1
    fi
    sudo=(sudo)
  fi
  # sudo closes file descriptors above 2, so the status descriptor is set up by a shell it starts:
  # apt's status lines go to the pipe, its ordinary output to LOG.
  if ! "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive sh -c \
    'exec apt-get -q -o APT::Status-Fd=3 "$@" 3>&1 1>&2' apt-get "$@" 2>>"$log" |
    apt_status_to_progress | show_progress "rotorhq:"; then
    echo "rotorhq: apt-get $* failed; the end of its output ($log):" >&2
    tail -n 25 "$log" >&2
    return 1
  fi
}

# Installs the packages of the given groups that are missing. Safe to run again: with nothing
# missing it neither updates nor installs.
install_dependencies() {
  local missing=() p
  while read -r p; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done < <(packages_of "$@")
  if [ ${#missing[@]} -eq 0 ]; then
    echo "rotorhq: the Debian packages ($*) are installed" >&2
    return 0
  fi
  local log=$LOG_DIR/apt.log t0
  t0=$(date +%s)
  echo "rotorhq: updating the package lists (apt-get update)" >&2
  apt_get "$log" update
  echo "rotorhq: installing ${#missing[@]} Debian packages and their dependencies: ${missing[*]}" >&2
  apt_get "$log" install -y --no-install-recommends "${missing[@]}"
  echo "rotorhq: installed in $(format_duration $(($(date +%s) - t0))) (log: $log)" >&2
}

# configure_tree DIR NAME CMAKE-ARGS...: configures DIR; on failure prints CMake's output and names
# the tree.
configure_tree() {
  local dir=$1 name=$2
  shift 2
  mkdir -p "$LOG_DIR"
  local log=$LOG_DIR/configure-$name.log
  if ! cmake -S "$ROOT" -B "$dir" "$@" >"$log" 2>&1; then
    cat "$log" >&2
    echo "rotorhq: configuring the $name tree ($dir) failed (log: $log)" >&2
    return 1
  fi
  echo "rotorhq: configured the $name tree in $dir" >&2
}

# Make's progress lines to show_progress input:
#   [ 45%] Building CXX object core/CMakeFiles/rotorhq_core.dir/analysis/trim.cpp.o
make_output_to_progress() {
  local line
  while IFS= read -r line; do
    if [[ $line =~ ^\[\ *([0-9]+)%\]\ (.*)$ ]]; then
      local pct=${BASH_REMATCH[1]} text=${BASH_REMATCH[2]}
      text=${text#Building CXX object }
      text=${text#Building C object }
      if [[ $text =~ ^(.*)CMakeFiles/[^/]*\.dir/(.*)\.o$ ]]; then
        text=${BASH_REMATCH[1]}${BASH_REMATCH[2]}
      fi
      printf '%s\n' "$pct${SEP}building$SEP$text"
    fi
  done
}

# build_tree DIR NAME TARGET...: builds TARGETs (all when none is given) in DIR with a progress line;
# the full output goes to a log, whose end is printed when the build fails.
build_tree() {
  local dir=$1 name=$2
  shift 2
  local log=$LOG_DIR/build-$name.log targets=()
  [ $# -eq 0 ] || targets=(--target "$@")
  if ! cmake --build "$dir" -j"$JOBS" "${targets[@]}" 2>&1 | tee "$log" | make_output_to_progress |
    show_progress "rotorhq: $name"; then
    grep -E -A5 'error|Error' "$log" | head -n 60 >&2 || tail -n 40 "$log" >&2
    echo "rotorhq: building the $name tree ($dir) failed (log: $log)" >&2
    return 1
  fi
  local warnings note=""
  warnings=$(grep -c 'warning:' "$log" || true)
  [ "$warnings" = 0 ] || note=" ($warnings compiler warnings: $log)"
  echo "rotorhq: built ${*:-all targets} of the $name tree$note" >&2
}

# The Release tree in build/: everything .ci/test builds there, and the workbench .ci/start runs.
configure_release() {
  configure_tree "$BUILD" release -DCMAKE_BUILD_TYPE=Release
}
