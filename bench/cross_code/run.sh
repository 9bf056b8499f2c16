#!/bin/sh
# Frozen-configuration force comparison grainbridge <-> LIGGGHTS 3.8 (bench/cross_code/README.md).
#   run.sh [GRAINBRIDGE [SCRATCH [compare_frozen.py options ...]]]
#   defaults: grainbridge on PATH, $CROSS_CODE_RUN or /tmp/cross_code_run
#   e.g. run.sh ./build/grainbridge /tmp/cc
# Exit: compare_frozen.py's status (0: every strict kind agrees to 1e-6 and the t = 0 forces do not
# depend on dt; 1 otherwise; the informational wet_exact_share diagnostic never fails), 77 LIGGGHTS
# not installed, 2 bad usage. The drum (drum/run_drum.sh) is separate: about 35 minutes.
# Everything runs single-threaded under nice; the whole script takes about ten seconds.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/common.sh"
cross_code_setup run.sh "${1:-grainbridge}"
out=${2:-${CROSS_CODE_RUN:-/tmp/cross_code_run}}
[ $# -ge 2 ] && shift 2 || shift $#

rm -rf "$out/gb" "$out/lig" "$out/gbout" "$out/dyn" "$out/results"
mkdir -p "$out"
"$python" "$here/gen_cases.py" "$out"
(cd "$out" && liggghts -h 2>/dev/null | head -1 > liggghts_version.txt) || true  # -h writes log.liggghts in the cwd
"$gb" --version > "$out/grainbridge_version.txt" 2>&1 || true

for scene in "$out"/gb/*.toml; do
  name=$(basename "$scene" .toml)
  nice -n 10 "$gb" run "$scene" --out "$out/gbout/$name" --threads 1 --steps 0 > "$out/gbout_$name.log" 2>&1 ||
    { echo "grainbridge failed on $scene, see $out/gbout_$name.log" >&2; exit 1; }
done
for input in "$out"/lig/*.in; do
  name=$(basename "$input" .in)
  liggghts_in "$out/lig" "$name.in" "$name"
done
# dynamic micro-cases (many steps; reported, not judged)
for input in "$out"/dyn/*.in; do
  name=$(basename "$input" .in)
  liggghts_in "$out/dyn" "$name.in" "$name"
  (cd "$out/dyn" && nice -n 10 "$gb" run "$name.toml" --out "gb_$name" --threads 1 > "gb_$name.log" 2>&1) ||
    { echo "grainbridge failed on dyn/$name.toml, see $out/dyn/gb_$name.log" >&2; exit 1; }
done
status=0
"$python" "$here/compare_frozen.py" "$out" --csv-dir "$out/results" "$@" || status=$?
echo
"$python" "$here/compare_dynamic.py" "$out" --csv-dir "$out/results" || status=1
echo
echo "results: $out/results (frozen_forces.csv, summary.csv, dynamic.csv)"
exit $status
