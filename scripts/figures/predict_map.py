#!/usr/bin/python3
"""Heat map of the continuum h_max over (surface tension, rpm) from `grainbridge predict --map`,
with the C_E contours of the rheology file's theta line (C_E = Bo^(1/2) + lambda Fr).

usage: predict_map.py MAP.csv --out DIR   (writes DIR/map.png)
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_map(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no points")
    rpm = sorted({float(r["rpm"]) for r in rows})
    gamma = sorted({float(r["surface_tension"]) for r in rows})
    h = np.full((len(gamma), len(rpm)), np.nan)
    c_e = np.full_like(h, np.nan)
    for r in rows:
        j, i = gamma.index(float(r["surface_tension"])), rpm.index(float(r["rpm"]))
        value = float(r["h_max_d"]) if r["h_max_d"] else math.nan  # empty: not solvable
        h[j, i] = value if math.isfinite(value) else np.nan
        c_e[j, i] = float(r["C_E"])
    return np.array(rpm), np.array(gamma), h, c_e, len(rows)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("map_csv")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    rpm, gamma, h, c_e, points = read_map(args.map_csv)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    mesh = ax.pcolormesh(rpm, gamma, h, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="continuum $h_{max}$ / d")
    if len(rpm) > 1 and len(gamma) > 1:
        lines = ax.contour(rpm, gamma, c_e, colors="white", linewidths=0.8)
        ax.clabel(lines, fmt="$C_E$ = %.1f", fontsize=7)
    failed = int(np.isnan(h).sum())
    title = f"h_max over {points} points"
    if failed:
        title += f" ({failed} not solvable, blank)"
    ax.set_title(title)
    ax.set_xlabel("drum speed (rpm)")
    ax.set_ylabel("surface tension (N/m)")
    os.makedirs(args.out, exist_ok=True)
    fig.savefig(os.path.join(args.out, "map.png"), dpi=120, bbox_inches="tight")


if __name__ == "__main__":
    main()
