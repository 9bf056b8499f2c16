#!/bin/sh
# Block errors of the time-averaged drum angles (bench/cross_code/README.md, "The drum"): each run
# of run_drum.sh analysed again in 1 s blocks by the same command with --from/--to; the error of the
# window's mean is the blocks' standard deviation / sqrt(blocks). The per-frame pass (--frames) is left
# out: the mean-surface angles do not depend on it.
#   block_errors.sh [GRAINBRIDGE [SCRATCH]]     (SCRATCH as given to run_drum.sh)
#   DRUM_FROM, DRUM_TO (whole seconds, default 2 and 6), DRUM_CASES (default "dry wet")
# A LIGGGHTS text dump is split into one file per block first (one pass), so that a block's
# analysis reads its own second, not the whole run. A block whose analysis exists is not redone.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
gb=${1:-grainbridge}
out=${2:-${CROSS_CODE_DRUM:-/tmp/cross_code_drum}}
python=${PYTHON:-/usr/bin/python3}
export OMP_NUM_THREADS=1
first=${DRUM_FROM:-2}; first=${first%.*}
last=$(( ${DRUM_TO:-6} - 1 ))
cases=${DRUM_CASES:-dry wet}
mkdir -p "$out/results/blocks"
# frames with first <= t < last + 1 into block_<whole second>.dump ("ITEM: TIME" heads every frame)
split_dump() {
  awk -v dir="$2" -v lo="$first" -v hi="$last" '
    /^ITEM: TIME$/ { getline t; b = int(t + 1e-9)
                     file = (b >= lo && b <= hi) ? sprintf("%s/block_%d.dump", dir, b) : ""
                     if (file != "") print "ITEM: TIME\n" t > file; next }
    file != "" { print > file }' "$1"
}
for c in $cases; do
  g=0; [ "$c" = wet ] && g=0.073
  for code in gb lig; do
    if [ $code = lig ] && [ ! -f "$out/lig_$c/blocks/block_$last.dump" ]; then
      mkdir -p "$out/lig_$c/blocks" && split_dump "$out/lig_$c/drum.dump" "$out/lig_$c/blocks"
    fi
    for b in $(seq "$first" "$last"); do
      json="$out/results/blocks/analysis_${code}_${c}_$b.json"
      [ -f "$json" ] && continue
      if [ $code = gb ]; then input="$out/gb_$c/snapshots.h5"; else input="$out/lig_$c/blocks/block_$b.dump"; fi
      nice -n 10 "$gb" analyze "$input" --out "$json" --rpm 15 --surface-tension $g --drum-radius 0.048 \
        --from $b --to $b.995 --no-clusters > "$out/results/blocks/${code}_${c}_$b.log" 2>&1
    done
  done
done
"$python" - "$out/results" "$first" "$last" "$cases" <<'PY'
import csv, glob, json, math, os, sys
import numpy as np
res = sys.argv[1]
blocks = range(int(sys.argv[2]), int(sys.argv[3]) + 1)
rows = []
for c in sys.argv[4].split():
    per = {}
    for code in ("gb", "lig"):
        vals = {}
        for b in blocks:
            a = json.load(open(os.path.join(res, "blocks", f"analysis_{code}_{c}_{b}.json")))
            for k in ("surface_slope_deg", "repose_angle_deg", "straight_slope_deg", "h_max_d"):
                vals.setdefault(k, []).append(a[k])
        per[code] = vals
        for k, v in vals.items():
            v = np.array(v, float)
            rows.append({"code": code, "case": c, "quantity": k, "blocks": " ".join(f"{x:.3f}" for x in v),
                         "mean": v.mean(), "block_error": v.std(ddof=1) / math.sqrt(len(v))})
    for k in per["gb"]:
        d = np.array(per["gb"][k]) - np.array(per["lig"][k])
        rows.append({"code": "gb-lig", "case": c, "quantity": k, "blocks": " ".join(f"{x:.3f}" for x in d),
                     "mean": d.mean(), "block_error": d.std(ddof=1) / math.sqrt(len(d))})
with open(os.path.join(res, "blocks.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
for r in rows:
    print(f"{r['code']:>7} {r['case']} {r['quantity']:>20}: blocks {r['blocks']}  mean {r['mean']:.3f} +- {r['block_error']:.3f}")
PY
