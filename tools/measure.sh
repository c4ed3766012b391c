#!/usr/bin/env bash
# Regenerates the figures of the README's "Measured figures" section into docs/measurements.md:
# every row with the machine, the date and the exact command that produced it, and the
# command's output. Sections can be measured on their own; the others keep their last output.
#
#   tools/measure.sh                 every section (about an hour on 2 cores)
#   tools/measure.sh physics walking only these sections
#   tools/measure.sh --list          the sections
#   tools/measure.sh --assemble      rewrite docs/measurements.md from the sections' last output
#
# Speed figures are ratios of two sides measured interleaved in one run (ebba bench ...), so
# they hold on a loaded machine; absolute microseconds and real-time factors do not: the
# machine's load is recorded with every section. Deterministic figures (standing, walking,
# autonomous runs) do not depend on the load.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${EBBA_BUILD_DIR:-$ROOT/build}"
EBBA="$BUILD/app/ebba"
BENCH="$BUILD/test/bench"
OUT="$ROOT/docs/measurements.md"
PARTS="$ROOT/docs/measurements"  # one file per section, concatenated into $OUT
DATA="$ROOT/../shared/data"
TMP="$(mktemp -d "${TMPDIR:-/tmp}/ebba_measure.XXXXXX")"
trap 'rm -rf "$TMP"' EXIT

SECTIONS=(physics fidelity station standing walking generation case_base regression adaptation model
  operators learning model_based quadruped_drc follower_speed gui)

machine() {
  local cpu
  cpu="$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //')"
  printf '%s, %s cores, %s' "$(uname -n)" "$(nproc)" "${cpu:-unknown CPU}"
}

# row TITLE COMMAND...: runs the command in the repo root and appends its output as a row.
row() {
  local title="$1"
  shift
  local start end
  start="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  local out
  out="$(cd "$ROOT" && "$@" 2>&1)" || out="$out
(exit status $?)"
  end="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
  {
    printf '### %s\n\n' "$title"
    printf -- '- machine: %s\n' "$(machine)"
    printf -- '- date: %s .. %s; load average at the end: %s\n' "$start" "$end" \
      "$(cut -d' ' -f1-3 /proc/loadavg)"
  local shown="$*"
  shown="${shown/#sim_summary/ebba sim}"    # the summaries print a subset of the JSON
  shown="${shown/#walk_summary/ebba walk}"
  shown="${shown//"$ROOT/"/}"
  printf -- '- command: `%s`\n\n' "$shown"
    printf '```\n%s\n```\n\n' "$out"
  } >>"$PART"
  printf '[measure] %s done\n' "$title" >&2
}

walk_summary() {  # ebba walk ... | the figures of a README walking row
  "$EBBA" walk "$@" | python3 -c '
import json, sys
j = json.load(sys.stdin)
keys = ["velocity_actual_mps", "velocity_theoretical_mps", "heading_drift_deg", "falls",
        "rms_roll_pitch_deg", "path_deviation_mean_m", "path_done", "sim_time_s"]
print(json.dumps({k: j[k] for k in keys if k in j}))'
}

sim_summary() {  # ebba sim ... | standing height, tilt, penetration
  "$EBBA" sim "$@" | python3 -c '
import json, sys
j = json.load(sys.stdin)
e = j["base_end"]
print(json.dumps({"robot": j["robot"], "height_m": e["z"], "roll_deg": e["roll_deg"],
                  "pitch_deg": e["pitch_deg"],
                  "max_penetration_mm": 1000 * j["max_penetration_m"],
                  "step_s": j["physics_step_s"], "iterations": j["iterations"]}))'
}

section_physics() {
  row "Physics: full simulation step against the bare ODE loop (standing)" \
    "$EBBA" bench sim --reps 5
}

section_fidelity() {  # about 40 minutes: the exact stepper is the reference
  row "Physics fidelity: walking figures per step and quickstep iterations against the exact stepper" \
    "$EBBA" bench fidelity --seconds 40
}

section_station() {
  row "Station: full station step against the bare physics replaying the same joint targets" \
    "$EBBA" bench walk --reps 5
}

section_standing() {
  local r
  for r in hexapod quadruped; do
    row "Standing: $r, 10 s on flat" sim_summary --robot "$r" --track flat --duration 10
  done
}

section_walking() {
  row "Walking: hexapod, default tripod" walk_summary --robot hexapod --track flat \
    --velocity 0.1,0,0 --duration 60
  row "Walking: hexapod, default tripod, at the defaults (--physics rigid)" walk_summary \
    --robot hexapod --track flat --velocity 0.1,0,0 --duration 60 --physics rigid
  row "Walking: hexapod, wave gait" walk_summary --robot hexapod --track flat \
    --behavior "$TMP/wave.yaml" --velocity 0.05,0,0 --duration 60
  row "Walking: quadruped, default single-leg walk" walk_summary --robot quadruped \
    --track flat --velocity 0.05,0,0 --duration 60
  row "Walking: quadruped, trot" walk_summary --robot quadruped --track flat \
    --behavior resources/behaviors/quadruped_trot.yaml --velocity 0.06,0,0 --duration 60
  row "Walking: hexapod, point turn" walk_summary --robot hexapod --track flat \
    --velocity 0,0,8 --duration 30
  row "Walking: hexapod, follow the path on flat" walk_summary --robot hexapod --track flat \
    --follow-path --duration 200
  row "Walking: hexapod, climb behavior, follow the path on drc" walk_summary --robot hexapod \
    --track drc --behavior resources/behaviors/hexapod_climb.yaml --follow-path --duration 300
  row "Walking: EDR on the stepping field" walk_summary --robot hexapod \
    --track test/app/data/tracks/stepping_field.yaml --velocity 0.08,0,0 --duration 40
  row "Walking: no EDR on the stepping field" walk_summary --robot hexapod \
    --track test/app/data/tracks/stepping_field.yaml --velocity 0.08,0,0 --duration 40 --no-edr
}

section_generation() {
  row "Knowledge-base generation: experiences per CPU-hour, each robot's own physics against the defaults (1 ms, 40 cold sweeps, rigid loop)" \
    "$EBBA" bench generate --reps 5
}

section_case_base() {
  row "Case base: build, rank and merge, in memory and from SQLite" "$BENCH/bench_case_base"
}

section_regression() {
  local d="$DATA/sarcos_inv_test.csv"
  row "Regression: SOGPR, M = 200" "$EBBA" regress --data "$d" --inputs 21 --model sogpr \
    --budget 200 --optimize-hyper
  row "Regression: SOGPR, M = 200, sparse posterior" "$EBBA" regress --data "$d" --inputs 21 \
    --model sogpr --budget 200 --optimize-hyper --posterior sparse --adapt-delta --delta-min 0.2
  row "Regression: exact GP, all training points" "$EBBA" regress --data "$d" --inputs 21 \
    --model exact --optimize-hyper
  row "Regression: exact GP, 200 random points" "$EBBA" regress --data "$d" --inputs 21 \
    --model exact --max-train 200
}

section_adaptation() {
  row "SOGPR speed" "$BENCH/bench_adaptation"
}

section_model() {
  row "Model-based configurator solve" "$BENCH/bench_model"
}

section_operators() {
  local lib="$TMP/operators.ebba"
  row "Operators: op1 records on flat" "$EBBA" record --robot hexapod --track flat \
    --library "$lib" --operator op1 --schedule resources/schedules/flat_operator.yaml
  row "Operators: op2 records on drc" "$EBBA" record --robot hexapod --track drc \
    --library "$lib" --operator op2 --schedule resources/schedules/drc_operator.yaml
  row "Operators: the knowledge base" "$EBBA" kb stats --library "$lib"
  local seed  # not the main loop's section variable
  for seed in 1 2 3 4 5; do
    row "Autonomous hexapod on drc, seed $seed" "$EBBA" run --robot hexapod --track drc \
      --mode cbr --library "$lib" --seed "$seed"
  done
}

section_learning() {
  row "Learning over an obstacle" "$BUILD/test/app/test_app" \
    --gtest_filter=Autonomous.LearningOverAnObstacleNeedsFewerNewContexts
}

section_model_based() {
  local lib="$TMP/model.ebba"
  row "Model-based: generate the quadruped's knowledge base" "$EBBA" kb generate \
    --robot quadruped --grid test/app/data/quadruped_small_grid.yaml \
    --scenarios resources/generation/flat.yaml --library "$lib" --jobs 2 --quiet
  row "Model-based: follow the velocity profile" "$EBBA" run --robot quadruped --track flat \
    --mode model --library "$lib" --profile resources/profiles/velocity_steps.yaml
}

section_quadruped_drc() {  # README: The quadruped on drc
  local std="$TMP/quadruped_std.ebba" empty="$TMP/quadruped_empty.ebba" lib seed
  local opts=(--edr-inhibition corner --lift-guard 1 --attitude-gain 0 --gravity-com-rate 2)
  for seed in 1 2 3 4 5; do
    row "Quadruped: the DRC operator records on drc, seed $seed" "$EBBA" record \
      --robot quadruped --track drc --library "$TMP/op_$seed.ebba" --operator drc_quadruped \
      --schedule resources/schedules/drc_quadruped.yaml --seed "$seed" "${opts[@]}"
  done
  row "Quadruped: the quick standard knowledge base" "$EBBA" kb standard --robot quadruped \
    --library "$std" --scale quick --jobs 2
  row "Quadruped: the quick standard knowledge base's figures" "$EBBA" kb stats --library "$std"
  "$EBBA" kb create --robot quadruped --library "$empty" >/dev/null
  # quadruped_cbr_runs LIBRARY NAME SEEDS...: one case-based run per seed, each on its own copy
  quadruped_cbr_runs() {
    local from="$1" name="$2"
    shift 2
    for seed in "$@"; do
      lib="$TMP/cbr_${seed}_$(basename "$from")"
      cp "$from" "$lib"
      row "Quadruped: case-based on drc, $name, seed $seed" "$EBBA" run --robot quadruped \
        --track drc --mode cbr --library "$lib" --max-time 900 --seed "$seed" "${opts[@]}"
    done
  }
  quadruped_cbr_runs "$std" "quick standard base" 1 2 3 4 5 6 7 8 9 10
  quadruped_cbr_runs "$empty" "empty library" 1 2 3
}

section_follower_speed() {  # README: The hexapod's follower at 0.15 m/s (about 25 minutes)
  local std="$TMP/hexapod_std.ebba" v mode track seed
  row "Follower speed: the hexapod's quick standard knowledge base" "$EBBA" kb standard \
    --robot hexapod --library "$std" --scale quick --jobs 2
  for v in 0.1 0.15; do
    for mode in cbr model; do
      for track in drc indoor outdoor; do
        for seed in 1 2 3 4 5; do
          row "Follower speed: hexapod $mode on $track at $v m/s, seed $seed" "$EBBA" run \
            --robot hexapod --track "$track" --mode "$mode" --library "$std" --max-time 900 \
            --max-velocity "$v" --seed "$seed"
        done
      done
    done
  done
  for track in drc indoor outdoor; do
    row "Follower speed: fixed behaviors against the configurators on $track, --prio efficiency" \
      "$EBBA" experiment fixed-vs-adaptive --robot hexapod --track "$track" --library "$std" \
      --seeds 3 --jobs 2 --max-time 900 --prio efficiency --out "$TMP/fva_$track" --quiet
  done
}

section_gui() {
  local r
  for r in hexapod quadruped; do
    row "Station under Xvfb: $r, default window, real time" xvfb-run -a \
      -s "-screen 0 1280x1024x24" "$BUILD/app/ebba-station" --robot "$r" --speed 1 \
      --quit-after 30 --stats
    row "Station under Xvfb: $r, 1280x1024 window, real time" xvfb-run -a \
      -s "-screen 0 1280x1024x24" "$BUILD/app/ebba-station" --robot "$r" --speed 1 \
      --quit-after 30 --stats --window-size 1280x1024
    row "Station under Xvfb: $r, 1280x1024 window, simulation as fast as possible" xvfb-run -a \
      -s "-screen 0 1280x1024x24" "$BUILD/app/ebba-station" --robot "$r" --speed 0 \
      --quit-after 120 --stats --window-size 1280x1024
  done
}

if [ "${1:-}" = "--list" ]; then
  printf '%s\n' "${SECTIONS[@]}"
  exit 0
fi
assemble_only=false
if [ "${1:-}" = "--assemble" ]; then  # write $OUT from the sections' last output, measure nothing
  assemble_only=true
  shift
fi
[ -x "$EBBA" ] || {
  echo "measure: $EBBA is missing; build first (./ebba.sh build)" >&2
  exit 1
}
printf 'phase_shift: 1.0\n' >"$TMP/wave.yaml"
todo=("$@")
[ ${#todo[@]} -eq 0 ] && todo=("${SECTIONS[@]}")
$assemble_only && todo=()
mkdir -p "$PARTS"
for section in "${todo[@]}"; do
  if ! declare -F "section_$section" >/dev/null; then
    echo "measure: unknown section '$section' (tools/measure.sh --list)" >&2
    exit 2
  fi
  PART="$TMP/$section.md"
  : >"$PART"
  "section_$section"
  mv "$PART" "$PARTS/$section.md"
done
{
  printf '# Measurements\n\n'
  printf 'Generated by `tools/measure.sh` (do not edit by hand; rerun it: `tools/measure.sh SECTION`\n'
  printf 'updates one section). Build: Release, `%s`. Speed figures are ratios of two sides\n' \
    "$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  printf 'measured interleaved in one run with their median and [min, max] over the repetitions;\n'
  printf 'absolute times depend on the load of the machine, which is given with every row.\n\n'
  for section in "${SECTIONS[@]}"; do
    [ -f "$PARTS/$section.md" ] || continue
    printf '## %s\n\n' "$section"
    cat "$PARTS/$section.md"
  done
} >"$OUT"
echo "measure: wrote $OUT" >&2
