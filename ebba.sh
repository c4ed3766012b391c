#!/usr/bin/env bash
# EBBA set-up and entry point.
#   ./ebba.sh              install what is missing, build, start the operator station
#                          (with no display: say so and run a short headless demo)
#   ./ebba.sh test         the same set-up, then every test (GUI tests under xvfb-run)
#   ./ebba.sh build        set-up and build only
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

have_display() { [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; }

run_tests() {
  local xvfb=(xvfb-run -a -s "-screen 0 1280x1024x24")
  local rc=0
  # Tests write their scratch files to the temporary directory: one of its own per run, so
  # that two checkouts testing on one machine never share a file.
  TMPDIR="$(mktemp -d "${TMPDIR:-/tmp}/ebba-test.XXXXXX")"
  export TMPDIR
  trap 'rm -rf "$TMPDIR"' EXIT
  log "running headless tests"
  (cd "$BUILD_DIR" && ctest --output-on-failure -j "$JOBS" -LE gui "$@") || rc=1
  log "running GUI tests under xvfb-run"
  (cd "$BUILD_DIR" && "${xvfb[@]}" ctest --output-on-failure -L gui "$@") || rc=1
  if [ $rc -ne 0 ]; then log "TESTS FAILED"; else log "all tests passed"; fi
  return $rc
}

cmd="${1:-run}"
[ $# -gt 0 ] && shift
case "$cmd" in
  help|-h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  build) install_missing; build ;;
  test) install_missing; build; run_tests "$@" ;;
  run)
    install_missing; build
    if have_display; then
      exec "$BUILD_DIR/app/ebba-station" "$@"
    else
      log "no display found (DISPLAY and WAYLAND_DISPLAY are unset): running a headless demo instead"
      log "the hexapod stands on the flat track for 5 s; start the station on a desktop with ./ebba.sh"
      exec "$BUILD_DIR/app/ebba" sim --robot hexapod --track flat --duration 5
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
