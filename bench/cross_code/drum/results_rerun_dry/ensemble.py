"""Surface slope of the dry cross-code drum over t = 2-6 s, per run: the whole window, its four 1 s
blocks and the per-frame series (bench/cross_code/README.md, "The dry offset, run again")."""
import csv, json, statistics as st, sys
out = csv.writer(sys.stdout)
out.writerow(["run", "surface_slope_deg", "block_2", "block_3", "block_4", "block_5", "block_error",
              "frame_mean", "frame_sd", "frame_error"])
for name in sys.argv[1:]:
    whole = json.load(open(f"an_{name}.json"))
    blocks = [json.load(open(f"blk_{name}_{b}.json"))["surface_slope_deg"] for b in (2, 3, 4, 5)]
    series = whole["frame_angles"]["statistics"]["surface_slope_deg"]
    out.writerow([name, f"{whole['surface_slope_deg']:.4f}", *(f"{b:.4f}" for b in blocks),
                  f"{st.stdev(blocks) / 2:.4f}", f"{series['mean']:.4f}", f"{series['standard_deviation']:.4f}",
                  f"{series['standard_deviation'] / 80 ** 0.5:.4f}"])
