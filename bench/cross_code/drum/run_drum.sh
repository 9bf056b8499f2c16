#!/bin/sh
# The cross-code drum, dry and wet, in grainbridge and LIGGGHTS 3.8, analysed by the same command
# (bench/cross_code/README.md, "The drum").
#   run_drum.sh [GRAINBRIDGE [SCRATCH]]
#   defaults: grainbridge on PATH, $CROSS_CODE_DRUM or /tmp/cross_code_drum
# Exit: 0 done, 77 LIGGGHTS not installed, 2 bad usage, 1 a run failed. It judges nothing: the
# numbers go to SCRATCH/results/ (drum.csv, timings.csv, blocks.csv, analysis_*.json) and are printed.
# Everything runs single-threaded under nice, one job at a time: about 35 minutes (grainbridge 4-6
# min per run, LIGGGHTS 9-14, analyses 3). DRUM_DURATION (s of rotation, default 5.5) and DRUM_FROM (first
# analysed time, default 2.0) shorten it for a smoke test or lengthen the window; DRUM_CASES (default
# "dry wet") runs one case alone. Dumps and snapshots (~1 GB per 6 s) stay in SCRATCH.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../common.sh"
cross_code_setup run_drum.sh "${1:-grainbridge}"
out=${2:-${CROSS_CODE_DRUM:-/tmp/cross_code_drum}}
duration=${DRUM_DURATION:-5.5}
from=${DRUM_FROM:-2.0}
cases=${DRUM_CASES:-dry wet}
dt=2e-5
settle=0.5
settle_steps=25000                                        # settle / dt
run_steps=$("$python" -c "print(round($duration / $dt))")  # rotation steps
dump_every=500                                            # 0.01 s, as snapshot_interval

rm -rf "$out"
mkdir -p "$out/results"
for c in dry wet; do
  sed "s/^duration = .*/duration = $duration/" "$here/drum_$c.toml" > "$out/drum_$c.toml"
done
"$gb" --version > "$out/results/grainbridge_version.txt" 2>&1 || true
(cd "$out" && liggghts -h 2>/dev/null | head -1 > results/liggghts_version.txt) || true  # -h writes log.liggghts in the cwd

# the mesh (mantle with the lifters, end plates) and the common initial packing (grainbridge's t = 0)
"$python" "$here/make_drum_mesh.py" "$out/mesh" --rows 2 --mantle-segments 720 --lifter-segments 36
nice -n 10 "$gb" run "$out/drum_dry.toml" --out "$out/init" --threads 1 --steps 0 > "$out/init.log" 2>&1
"$python" "$here/gb_to_lig_data.py" "$out/init/snapshots.h5" "$out/drum.data"

now() { date +%s.%N; }
echo "code,case,wall_s,steps,particles,particle_steps_per_s,loop_s" > "$out/results/timings.csv"
n=$(grep -c '^[0-9]* 1 ' "$out/drum.data" || true)
n=${n:-3125}
steps=$((settle_steps + run_steps))

for c in $cases; do
  echo "grainbridge $c ..."
  t0=$(now)
  nice -n 10 "$gb" run "$out/drum_$c.toml" --out "$out/gb_$c" --threads 1 > "$out/gb_$c.log" 2>&1 ||
    { echo "grainbridge failed on drum_$c, see $out/gb_$c.log" >&2; exit 1; }
  t1=$(now)
  loop=$(sed -n 's/.* \([0-9.e+]*\) s wall clock.*/\1/p' "$out/gb_$c.log" | tail -1)
  "$python" -c "w=$t1-$t0; print(f'grainbridge,$c,{w:.1f},$steps,$n,{$n*$steps/w:.4g},${loop:-}')" >> "$out/results/timings.csv"
  tail -1 "$out/gb_$c.log"
done

for c in $cases; do
  echo "LIGGGHTS $c ..."
  wet=0; [ "$c" = wet ] && wet=1
  mkdir -p "$out/lig_$c"
  t0=$(now)
  # -screen none crashes LIGGGHTS 3.8 in the STL reader (it prints to the missing screen): use a file
  (cd "$out/lig_$c" && nice -n 10 liggghts -in "$here/drum.in" -var wet $wet -var mesh "$out/mesh" \
      -var data "$out/drum.data" -var dump raw.dump -var settle_steps $settle_steps -var run_steps "$run_steps" \
      -var dump_every $dump_every -log lig.log -echo none -screen screen.txt) ||
    { echo "LIGGGHTS failed on drum_$c, see $out/lig_$c/lig.log" >&2; exit 1; }
  t1=$(now)
  loop=$(awk '/^Loop time of/ {s += $4} END {print s}' "$out/lig_$c/lig.log")
  "$python" -c "w=$t1-$t0; print(f'liggghts,$c,{w:.1f},$steps,$n,{$n*$steps/w:.4g},$loop')" >> "$out/results/timings.csv"
  # grainbridge analyze has no --time-step (coarse-grain has): give every frame LAMMPS' 'ITEM: TIME'
  awk -v dt=$dt '/^ITEM: TIMESTEP/ {getline s; printf "ITEM: TIME\n%.10g\nITEM: TIMESTEP\n%s\n", s * dt, s; next} {print}' \
    "$out/lig_$c/raw.dump" > "$out/lig_$c/drum.dump" && rm "$out/lig_$c/raw.dump"
done

# the same analysis command for all four runs: only the input and gamma differ
for c in $cases; do
  g=0; [ "$c" = wet ] && g=0.073
  for code in gb lig; do
    if [ $code = gb ]; then input="$out/gb_$c/snapshots.h5"; else input="$out/lig_$c/drum.dump"; fi
    cmd="analyze $input --out $out/results/analysis_${code}_$c.json --rpm 15 --surface-tension $g --drum-radius 0.048 --from $from --frames $input --no-clusters"
    echo "grainbridge $cmd" >> "$out/results/analyze_commands.txt"
    # shellcheck disable=SC2086
    nice -n 10 "$gb" $cmd > "$out/analyze_${code}_$c.log" 2>&1 ||
      { echo "analyze failed on $input, see $out/analyze_${code}_$c.log" >&2; exit 1; }
  done
done
"$python" "$here/summarize_drum.py" "$out/results" --cases "$cases"
# block errors of the time means (1 s blocks from DRUM_FROM to the end; about 30 s per block)
DRUM_FROM=$from DRUM_TO=$("$python" -c "print(int($settle + $duration))") DRUM_CASES=$cases sh "$here/block_errors.sh" "$gb" "$out"
echo "results: $out/results (drum.csv, timings.csv, blocks.csv, analysis_*.json, analyze_commands.txt)"
