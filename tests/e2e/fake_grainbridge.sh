#!/bin/sh
# Stands in for the grainbridge program in pipeline tests (GRAINBRIDGE_PIPELINE_EXE): every
# subcommand writes the files the pipeline reads, with h_max depending on gamma so that the
# report's bookkeeping can be checked (model = 1.1 x DEM; no accuracy is tested here); `run` fails for scenes at 25 rpm, and with FAKE_PREDICT_FAILS
# set `predict` fails at gamma = 0.073 after writing its failure record, as the real one does; with
# FAKE_ANALYZE_FAILS=GAMMA `analyze` fails at that surface tension, and with FAKE_NO_LAYER=GAMMA
# it finds no flowing layer there (h_max 0); `run --restart`
# reports the last quarter of the steps; with FAKE_RUN_SECONDS set `run` takes that long and logs
# how many runs are alive in running.log. Calls go to calls.log
# in the directory named by $FAKE_LOG_DIR (default: beside this script).
echo "$@" >> "${FAKE_LOG_DIR:-$(dirname "$0")}/calls.log"
cmd=$1; shift
arg() { key=$1; shift; while [ $# -gt 0 ]; do [ "$1" = "$key" ] && { echo "$2"; return; }; shift; done; }
out=$(arg --out "$@")
case $cmd in
  run)
    if grep -q 'speed_rpm = 25' "$1"; then echo "run failed: unstable: overlap 30 %" >&2; exit 1; fi
    if [ -n "$FAKE_RUN_SECONDS" ]; then  # how many runs are alive at once goes to running.log
      log=${FAKE_LOG_DIR:-$(dirname "$0")}; touch "$log/alive.$$"
      ls "$log" | grep -c '^alive\.' >> "$log/running.log"; sleep "$FAKE_RUN_SECONDS"; rm -f "$log/alive.$$"
    fi
    mkdir -p "$out"
    if [ -n "$(arg --restart "$@")" ]; then  # the last quarter of the run after a kill
      echo '{"status": "completed", "wall_time": 12.5, "steps": 1000, "steps_this_run": 250}' > "$out/summary.json"
    else
      echo '{"status": "completed", "wall_time": 12.5, "steps": 1000, "steps_this_run": 1000}' > "$out/summary.json"
    fi;;
  coarse-grain) echo fields > "$out";;
  analyze)
    g=$(arg --surface-tension "$@")
    if [ -n "$FAKE_ANALYZE_FAILS" ] && [ "$g" = "$FAKE_ANALYZE_FAILS" ]; then echo "run failed: no surface" >&2; exit 1; fi
    layer=1; [ -n "$FAKE_NO_LAYER" ] && [ "$g" = "$FAKE_NO_LAYER" ] && layer=0
    awk -v g="$g" -v l="$layer" 'BEGIN { printf "{\"repose_angle_deg\": %g, \"surface_slope_deg\": %g, \"h_max\": %g, \"h_max_d\": %g, \"C_E\": %g, \"alpha\": 2.1, \"alpha_interval\": [2.0, 2.2]}\n", 32 + 100 * g, 30 + 100 * g, l * (0.01 + 0.1 * g), l * (5 + 50 * g), 2 + 10 * g }' > "$out";;
  calibrate)  # the rheology names how many fields files it was fitted to, as the real one does
    if echo " $* " | grep -qE -- ' --h-max( [0-9.e+-]+)* 0 '; then echo "--h-max: expected a number > 0, got 0" >&2; exit 2; fi
    printf '# from %d case(s)\n[rheology]\nmodel = "mu_i"\n' "$(echo "$@" | tr ' ' '\n' | grep -c 'fields.h5$')" > "$out"
    echo '{"mu_s": {"value": 0.38, "interval95": [0.37, 0.39]}}' > "$(arg --json "$@")";;
  predict)
    g=$(arg --surface-tension "$@")
    mkdir -p "$out"
    if [ -n "$FAKE_PREDICT_FAILS" ] && [ "$g" = "0.073" ]; then
      echo '{"converged": false, "error": "too steep"}' > "$out/prediction.json"; echo "run failed: too steep" >&2; exit 1
    fi
    awk -v g="$g" 'BEGIN { printf "{\"h_max\": %g, \"theta_deg\": %g, \"wall_time\": 0.02, \"converged\": true}\n", 1.1 * (0.01 + 0.1 * g), 30 + 100 * g }' > "$out/prediction.json";;
esac
