#!/bin/sh
# Speed of grainbridge and LIGGGHTS 3.8 on the cross-code drum (3,125 soft beads, dt = 2e-5 s),
# dry and wet, on 1 and on 2 MPI ranks of 1 thread each, and grainbridge also on 1 rank of 2
# OpenMP threads (the other way to use 2 cores), all in one session: 0.5 s of settling and
# DRUM_DURATION (default 0.1) s of rotation, each code writing a frame every 0.01 s as run_drum.sh
# has them. Nothing is analysed.
#   speed.sh [GRAINBRIDGE [SCRATCH]]      -> SCRATCH/speed.csv (default /tmp/cross_code_speed)
# Exit: 0 done, 77 LIGGGHTS not installed, 2 bad usage, 1 a run failed. About 10 minutes.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../common.sh"
cross_code_setup speed.sh "${1:-grainbridge}"
out=${2:-/tmp/cross_code_speed}
duration=${DRUM_DURATION:-0.1}
dt=2e-5
settle_steps=25000
run_steps=$("$python" -c "print(round($duration / $dt))")
steps=$((settle_steps + run_steps))

rm -rf "$out"
mkdir -p "$out"
for c in dry wet; do
  sed "s/^duration = .*/duration = $duration/" "$here/drum_$c.toml" > "$out/drum_$c.toml"
done
"$python" "$here/make_drum_mesh.py" "$out/mesh" --rows 2 --mantle-segments 720 --lifter-segments 36
"$gb" run "$out/drum_dry.toml" --out "$out/init" --threads 1 --steps 0 > "$out/init.log" 2>&1
"$python" "$here/gb_to_lig_data.py" "$out/init/snapshots.h5" "$out/drum.data"
n=$(grep -c '^[0-9]* 1 ' "$out/drum.data" || true)

now() { date +%s.%N; }
echo "code,case,ranks,threads,wall_s,steps,particles,particle_steps_per_s" > "$out/speed.csv"
record() {  # code case ranks threads t0 t1
  "$python" -c "w=$6-$5; print(f'$1,$2,$3,$4,{w:.1f},$steps,$n,{$n*$steps/w:.4g}')" >> "$out/speed.csv"
  tail -1 "$out/speed.csv"
}
run_grainbridge() {  # case ranks threads [launcher...]
  local c=$1 ranks=$2 threads=$3 t0
  shift 3
  t0=$(now)
  "$@" "$gb" run "$out/drum_$c.toml" --out "$out/gb_${c}_${ranks}x$threads" --threads "$threads" \
    > "$out/gb_${c}_${ranks}x$threads.log" 2>&1 ||
    { echo "grainbridge failed, see $out/gb_${c}_${ranks}x$threads.log" >&2; exit 1; }
  record grainbridge "$c" "$ranks" "$threads" "$t0" "$(now)"
}
for ranks in 1 2; do
  launch=""
  [ "$ranks" -gt 1 ] && launch="mpirun --allow-run-as-root --oversubscribe -np $ranks"
  for c in dry wet; do
    run_grainbridge "$c" "$ranks" 1 $launch
    [ "$ranks" -eq 1 ] && run_grainbridge "$c" 1 2
    wet=0; [ "$c" = wet ] && wet=1
    d="$out/lig_${c}_$ranks"
    mkdir -p "$d"
    t0=$(now)
    (cd "$d" && $launch liggghts -in "$here/drum.in" -var wet $wet -var mesh "$out/mesh" -var data "$out/drum.data" \
        -var dump raw.dump -var settle_steps $settle_steps -var run_steps "$run_steps" -var dump_every 500 \
        -log lig.log -echo none -screen screen.txt) ||
      { echo "LIGGGHTS failed, see $d/lig.log" >&2; exit 1; }
    # A rank without particles would make a 2-rank speed a 1-rank one (drum.in, processors).
    if awk '/^Nlocal:/ && $6 == 0 { idle = 1 } END { exit !idle }' "$d/lig.log"; then
      echo "LIGGGHTS left a rank without particles (Nlocal ... 0 min in $d/lig.log)" >&2
      exit 1
    fi
    record liggghts "$c" "$ranks" 1 "$t0" "$(now)"
  done
done
