#!/usr/bin/env bash
# EBBA set-up and entry point.
#   ./ebba.sh              install what is missing, build, start the operator station
#                          (with no display: say so and run the headless demo)
#   ./ebba.sh demo         the headless demo: an autonomous traversal of the drc course from
#                          the shipped demo knowledge base, live scores, a station screenshot
#   ./ebba.sh test         the same set-up, then every test (GUI tests under xvfb-run), and
#                          the GUI tests and CLI round trips once more under LANG=de_DE.UTF-8
#   ./ebba.sh test --asan  every headless test in an AddressSanitizer + UBSan build (build-asan)
#   ./ebba.sh test --tsan  the threaded tests (the station's worker thread beside a front end,
#                          the experiment harness) in a ThreadSanitizer build (build-tsan)
#   ./ebba.sh fuzz [TARGET] [--seconds N]
#                          libFuzzer on every parser (or one), N s each (default 600), in
#                          build-asan; new inputs are merged into test/fuzz/corpus/TARGET
#   ./ebba.sh build [--asan]  set-up and build only (--asan: the sanitizer build)
#   ./ebba.sh help         this text
# Extra arguments after the command go to ebba-station (default) or ctest (test).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
BUILD_DIR="${EBBA_BUILD_DIR:-$ROOT/build}"
JOBS="${EBBA_JOBS:-$(nproc 2>/dev/null || echo 2)}"

# The one list of Debian packages EBBA needs to build, test and run.
PACKAGES=(
  build-essential cmake pkg-config git
  qtbase5-dev libqt5opengl5-dev libqt5gamepad5-dev libqwt-qt5-dev
  libopenscenegraph-dev libode-dev libeigen3-dev liburdfdom-dev
  libyaml-cpp-dev libsqlite3-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth
  fonts-dejavu-core  # the vector font of the 3D view's overlay
  locales clang-14 libclang-rt-14-dev
  slurm-client slurmctld slurmd munge iproute2  # kb generate --slurm and its local-cluster test
)

log() { printf '[ebba] %s\n' "$*" >&2; }

install_missing() {
  local missing=()
  local p
  for p in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing missing Debian packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      sudo=(sudo)
    else
      log "not root and no sudo: install these packages and run again: ${missing[*]}"
      exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    log "configuring Release build in $BUILD_DIR"
    mkdir -p "$BUILD_DIR"
    if ! cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >"$BUILD_DIR/configure.log" 2>&1; then
      cat "$BUILD_DIR/configure.log" >&2
      rm -f "$BUILD_DIR/CMakeCache.txt"
      log "configure failed"; exit 1
    fi
  fi
  log "building (${JOBS} jobs)"
  if ! cmake --build "$BUILD_DIR" -j "$JOBS" >"$BUILD_DIR/build.log" 2>&1; then
    grep -E -A5 'error|Error' "$BUILD_DIR/build.log" | head -80 >&2 || tail -50 "$BUILD_DIR/build.log" >&2
    log "build failed (full log: $BUILD_DIR/build.log)"; exit 1
  fi
  if grep -q 'warning:' "$BUILD_DIR/build.log"; then
    grep -A3 'warning:' "$BUILD_DIR/build.log" >&2
    log "the build has warnings (see above)"
  fi
}

# The comma-decimal locale the locale step runs under (Debian ships only C and C.UTF-8).
ensure_locale() {
  if ! locale -a 2>/dev/null | grep -qi '^de_DE\.utf-\?8$'; then
    log "generating the de_DE.UTF-8 locale (localedef)"
    localedef -i de_DE -f UTF-8 de_DE.UTF-8 >/dev/null 2>&1 ||
      { log "localedef failed: install the locales package"; return 1; }
  fi
}

# The sanitizer build (clang: ASan + UBSan, instrumented for libFuzzer too, so one build
# serves `test --asan` and `fuzz`).
ASAN_DIR="${EBBA_ASAN_BUILD_DIR:-$ROOT/build-asan}"
# configure_clang DIR WHAT CMAKE_OPTION...: configures a clang-14 RelWithDebInfo build in DIR
# once (the sanitizer builds), with ccache where there is one.
configure_clang() {
  local dir="$1" what="$2"
  shift 2
  [ -f "$dir/CMakeCache.txt" ] && return 0
  log "configuring the $what build in $dir (clang-14)"
  mkdir -p "$dir"
  local launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  if ! CXX=clang++-14 CC=clang-14 cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      "$@" "${launcher[@]}" >"$dir/configure.log" 2>&1; then
    cat "$dir/configure.log" >&2
    rm -f "$dir/CMakeCache.txt"
    log "configure failed"; exit 1
  fi
}

build_asan() {
  configure_clang "$ASAN_DIR" "ASan + UBSan sanitizer" -DEBBA_SANITIZE=ON -DEBBA_FUZZ=ON
  # Only what the headless tests and the fuzzer need (not the Qt GUI and the benchmarks).
  local targets=("$@")
  [ ${#targets[@]} -eq 0 ] &&
    targets=(ebba test_sim test_control test_adaptation test_app test_slurm test_fuzz_replay ebba_fuzz)
  log "building the sanitizer build (${JOBS} jobs, ${targets[*]})"
  if ! cmake --build "$ASAN_DIR" -j "$JOBS" --target "${targets[@]}" >"$ASAN_DIR/build.log" 2>&1; then
    grep -E -A5 'error|Error' "$ASAN_DIR/build.log" | head -80 >&2 || tail -50 "$ASAN_DIR/build.log" >&2
    log "sanitizer build failed (full log: $ASAN_DIR/build.log)"; exit 1
  fi
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

run_asan_tests() {
  local t0=$SECONDS rc=0
  log "running headless tests under AddressSanitizer + UBSan"
  # The sanitizer build has no GUI targets: ctest lists test_gui as test_gui_NOT_BUILT.
  (cd "$ASAN_DIR" && ctest --output-on-failure -j "$JOBS" -LE gui -E '_NOT_BUILT$' "$@") || rc=1
  log "sanitizer tests took $((SECONDS - t0)) s"
  if [ $rc -ne 0 ]; then log "SANITIZER TESTS FAILED"; else log "all sanitizer tests passed"; fi
  return $rc
}

# The ThreadSanitizer build (clang) of the headless app tests: the station's worker thread
# beside the thread that posts commands and reads views, as in the station window.
TSAN_DIR="${EBBA_TSAN_BUILD_DIR:-$ROOT/build-tsan}"
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
run_tsan_tests() {
  configure_clang "$TSAN_DIR" "ThreadSanitizer" -DEBBA_SANITIZE_THREAD=ON
  log "building the ThreadSanitizer build (${JOBS} jobs, test_app)"
  if ! cmake --build "$TSAN_DIR" -j "$JOBS" --target test_app >"$TSAN_DIR/build.log" 2>&1; then
    grep -E -A5 'error|Error' "$TSAN_DIR/build.log" | head -80 >&2 || tail -50 "$TSAN_DIR/build.log" >&2
    log "ThreadSanitizer build failed (full log: $TSAN_DIR/build.log)"; exit 1
  fi
  local t0=$SECONDS rc=0
  log "running the threaded tests under ThreadSanitizer"
  "$TSAN_DIR/test/app/test_app" --gtest_filter='Session.*:Station.*:ExperimentHarness.*' "$@" || rc=1
  log "ThreadSanitizer tests took $((SECONDS - t0)) s"
  if [ $rc -ne 0 ]; then log "THREADSANITIZER TESTS FAILED"; else log "all ThreadSanitizer tests passed"; fi
  return $rc
}

run_fuzz() {
  local only="" seconds=600
  while [ $# -gt 0 ]; do
    case "$1" in
      --seconds) seconds="$2"; shift 2 ;;
      --seconds=*) seconds="${1#*=}"; shift ;;
      -*) log "fuzz: unknown option $1"; exit 2 ;;
      *) only="$1"; shift ;;
    esac
  done
  build_asan ebba_fuzz
  local fuzz="$ASAN_DIR/test/fuzz/ebba_fuzz" corpus="$ROOT/test/fuzz/corpus" rc=0 t
  local targets
  targets=$(ls "$corpus")
  if [ -n "$only" ]; then
    [ -d "$corpus/$only" ] || { log "fuzz: unknown target '$only' (known: $(echo $targets))"; exit 2; }
    targets="$only"
  fi
  for t in $targets; do
    local work="$ASAN_DIR/fuzz/$t" found="$ASAN_DIR/fuzz/$t-artifacts"
    mkdir -p "$work" "$found"
    log "fuzz $t for ${seconds} s (corpus $corpus/$t, new inputs in $work, crashers in $found)"
    # The repo's corpus seeds the run; -max_len keeps inputs small.
    EBBA_FUZZ_TARGET="$t" "$fuzz" -max_total_time="$seconds" -max_len=8192 -timeout=20 \
      -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="$found/" "$work" "$corpus/$t" \
      >"$ASAN_DIR/fuzz/$t.log" 2>&1 || rc=1
    grep -E '^stat::number_of_executed_units|^#[0-9]+ *DONE' "$ASAN_DIR/fuzz/$t.log" | tail -2 >&2 || true
    # Keep what adds coverage (small, minimized by libFuzzer's merge) and every crasher.
    EBBA_FUZZ_TARGET="$t" "$fuzz" -merge=1 -max_len=8192 "$corpus/$t" "$work" \
      >>"$ASAN_DIR/fuzz/$t.log" 2>&1 || true
    if ls "$found"/* >/dev/null 2>&1; then
      log "fuzz $t: CRASHERS in $found (copied into the corpus; see $ASAN_DIR/fuzz/$t.log)"
      cp "$found"/* "$corpus/$t/"
      rc=1
    fi
  done
  return $rc
}

# Once more under a comma-decimal locale: the station's GUI tests (QApplication takes LC_ALL
# from LANG) and the CLI round trips (kb export/import, sim) must give the same numbers.
run_locale_tests() {
  local xvfb=(xvfb-run -a -s "-screen 0 1280x1024x24")
  ensure_locale || return 1
  log "running the GUI tests and CLI round trips under LANG=de_DE.UTF-8"
  (cd "$BUILD_DIR" && LANG=de_DE.UTF-8 LC_ALL=de_DE.UTF-8 "${xvfb[@]}" \
    ctest --output-on-failure -L gui) || return 1
  (cd "$BUILD_DIR" && LANG=de_DE.UTF-8 LC_ALL=de_DE.UTF-8 \
    ctest --output-on-failure -R 'ReliabilityCli|Cli\.|Reliability\.') || return 1
}

have_display() { [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; }

run_tests() {
  local xvfb=(xvfb-run -a -s "-screen 0 1280x1024x24")
  local rc=0
  # Tests write their scratch files to the temporary directory: one of its own per run, so
  # that two checkouts testing on one machine never share a file.
  TMPDIR="$(mktemp -d "${TMPDIR:-/tmp}/ebba-test.XXXXXX")"
  export TMPDIR
  trap 'rm -rf "$TMPDIR"' EXIT
  ensure_locale || rc=1
  # As root, with the packages above installed, the Slurm test must run, not skip.
  if [ "$(id -u)" -eq 0 ]; then export EBBA_REQUIRE_SLURM=1; fi
  log "running headless tests"
  (cd "$BUILD_DIR" && ctest --output-on-failure -j "$JOBS" -LE gui "$@") || rc=1
  log "running GUI tests under xvfb-run"
  (cd "$BUILD_DIR" && "${xvfb[@]}" ctest --output-on-failure -L gui "$@") || rc=1
  [ $# -eq 0 ] && { run_locale_tests || rc=1; }
  if [ $rc -ne 0 ]; then log "TESTS FAILED"; else log "all tests passed"; fi
  return $rc
}

# The headless demo: the hexapod crosses the DRC course autonomously (case-based, thesis 5.3)
# from the shipped demo knowledge base (two scripted operators, kept as text and imported on
# first use), with live scores; where xvfb-run exists, a screenshot of the station at the end.
run_demo() {
  local dir="${EBBA_DEMO_DIR:-$BUILD_DIR/demo}" ebba="$BUILD_DIR/app/ebba"
  local lib="$dir/demo_hexapod.ebba" csv="$ROOT/resources/libraries/demo_hexapod.csv"
  mkdir -p "$dir"
  if [ -f "$lib" ] && [ "$csv" -nt "$lib" ]; then
    # The shipped knowledge changed (recorded again): import it anew, keeping the old library.
    log "the demo knowledge base changed; the previous import is kept as $lib.old"
    local ext
    for ext in "" -wal -shm; do
      if [ -f "$lib$ext" ]; then mv -f "$lib$ext" "$lib.old$ext"; fi
    done
  fi
  if [ ! -f "$lib" ]; then
    log "importing the demo knowledge base $csv into $lib"
    rm -f "$lib.part" "$lib.part-wal" "$lib.part-shm"
    "$ebba" kb create --robot hexapod --library "$lib.part" >/dev/null &&
      "$ebba" kb import --library "$lib.part" --csv "$csv" >/dev/null &&
      mv "$lib.part" "$lib" || { log "could not import the demo knowledge base"; exit 1; }
  fi
  log "the hexapod crosses the drc course (a 15 deg ramp, a step, two brick fields) by itself:"
  log "the case-based configurator chooses its behavior from $lib; scores every 20 s:"
  "$ebba" run --robot hexapod --track drc --mode cbr --library "$lib" --seed 1 --live 20 \
    --report "$dir/demo_report.json" || exit $?
  log "the whole report (scores, score trace, behaviors chosen): $dir/demo_report.json"
  if command -v xvfb-run >/dev/null 2>&1; then
    log "rendering the station in autonomous mode offscreen (20 s of the same course)..."
    if xvfb-run -a -s "-screen 0 1280x800x24" "$BUILD_DIR/app/ebba-station" --robot hexapod \
      --track drc --library "$lib" --mode cbr --speed 0 --screenshot "$dir/station.png" \
      --quit-after 20 >"$dir/station.log" 2>&1; then
      log "a screenshot of the station: $dir/station.png"
    else
      log "the station could not render offscreen (log: $dir/station.log)"
    fi
  fi
  log "on a desktop, ./ebba.sh starts the station; --library $lib lets you try autonomous mode"
}

cmd="${1:-run}"
[ $# -gt 0 ] && shift
case "$cmd" in
  help|-h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  build)
    install_missing
    if [ "${1:-}" = "--asan" ]; then build_asan; else build; fi
    ;;
  test)
    install_missing
    if [ "${1:-}" = "--asan" ]; then
      shift; build_asan; run_asan_tests "$@"
    elif [ "${1:-}" = "--tsan" ]; then
      shift; run_tsan_tests "$@"
    else
      build; run_tests "$@"
    fi
    ;;
  fuzz) install_missing; run_fuzz "$@" ;;
  demo) install_missing; build; run_demo ;;
  run)
    install_missing; build
    if have_display; then
      exec "$BUILD_DIR/app/ebba-station" "$@"
    else
      log "no display found (DISPLAY and WAYLAND_DISPLAY are unset): running a headless demo instead"
      run_demo
    fi
    ;;
  *)
    # Anything that looks like an option goes to the station.
    if [[ "$cmd" == -* ]]; then
      install_missing; build
      exec "$BUILD_DIR/app/ebba-station" "$cmd" "$@"
    fi
    log "unknown command '$cmd' (try ./ebba.sh help)"; exit 2 ;;
esac
