#!/usr/bin/env bash
# DEM speed on 1 rank x 1 thread, 1 x 2 and 2 ranks x 1 thread (docs/parallel.md), on the
# settled quick and paper drums that build/bench/dem_drum caches, drum turning, output only at
# the end. Configurations run interleaved, ROUNDS times. Prints CSV.
#
#   bash bench/parallel_speed.sh [ROUNDS] > bench/results/parallel_speed.csv
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-2}
build=build
g=$build/grainbridge
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 GRAINBRIDGE_SNAPSHOT_FSYNC=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

settled() {  # the benchmark's cached bed of a case, settled by dem_drum if missing
  local f
  f=$(ls "$build"/bench/"$1"_settled_*.h5 2>/dev/null | head -1 || true)
  if [ -z "$f" ]; then
    "$build"/bench/dem_drum --benchmark_filter="$2/0/1" > /dev/null
    f=$(ls "$build"/bench/"$1"_settled_*.h5 | head -1)
  fi
  echo "$f"
}

scene_of() {  # the checkpoint's own scene, without periodic output
  /usr/bin/python3 - "$1" "$2" <<'PY'
import re, sys, h5py
s = h5py.File(sys.argv[1])["/"].attrs["scene"]
s = s.decode() if isinstance(s, bytes) else s
for key, value in (("snapshot_interval", "1e9"), ("checkpoint_interval", "1e9"), ("vtk", "false")):
    s = re.sub(r"(?m)^%s = .*$" % key, "%s = %s" % (key, value), s)
open(sys.argv[2], "w").write(s)
PY
}

measure() {  # label checkpoint steps
  local label=$1 checkpoint=$2 steps=$3
  scene_of "$checkpoint" "$work/$label.toml"
  for cfg in "1 1" "1 2" "2 1"; do
    set -- $cfg
    local ranks=$1 threads=$2 d="$work/$label-$1x$2"
    rm -rf "$d" && mkdir -p "$d" && cp "$checkpoint" "$d/checkpoint.h5"
    local launch=()
    [ "$ranks" -gt 1 ] && launch=(mpirun --oversubscribe -np "$ranks")
    "${launch[@]}" "$g" run "$work/$label.toml" --restart "$d/checkpoint.h5" --out "$d" --steps "$steps" \
      --threads "$threads" > "$d/log" 2>&1
    /usr/bin/python3 - "$d" "$label" "$ranks" "$threads" <<'PY'
import json, sys
d, label, r, t = sys.argv[1:]
s = json.load(open(d + "/summary.json"))
dec = s.get("decomposition", {})
print(f"{label},{r},{t},{s['particles']},{s['steps_this_run']},{s['wall_time']:.3f},"
      f"{s['particle_steps_per_second'] / 1e6:.3f},{dec.get('ghosts', 0)},{dec.get('ghost_bytes_per_step', 0):.0f},"
      f"{dec.get('migrations', 0)},{dec.get('rebalances', 0)},{dec.get('exchange_seconds_rank_0', 0):.3f},"
      f"{dec.get('imbalance', 1):.3f}")
PY
  done
}

quick=$(settled drum_quick_dry QuickDrumCase)
paper=$(settled drum_paper_dry PaperDrumCase)
echo "case,ranks,threads,particles,steps,wall_s,M_particle_steps_per_s,ghosts,ghost_bytes_per_step,migrations,rebalances,exchange_s_rank0,imbalance"
for _ in $(seq "$rounds"); do
  measure quick "$quick" 20000
  measure paper "$paper" 3000
done
