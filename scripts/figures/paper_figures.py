#!/usr/bin/python3
"""Figures of the drum analysis across runs, mirroring Dong et al. (partially saturated drum flow).

Usage: paper_figures.py REPORT.json --out DIR [--fields FIELDS.h5]

REPORT.json is written by `grainbridge report`; each run's analysis.json (its `source`) gives the
lines and cluster sizes. Every figure is skipped, with a note on stderr, when its data are absent.
A pipeline report (`grainbridge demo` / `sweep`, with `cases`) adds the upscaling figures:
layer_profiles.png (per case the DEM's flow depth and the continuum's h along the surface chord)
and h_max_dem_and_continuum_vs_C_E.png.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from drum_chord import along_chord, surface_chord  # noqa: E402
from figure_files import save  # noqa: E402


def note(text):
    print(f"paper_figures: {text}", file=sys.stderr)


def skip(out_dir, name, text=None):
    """A figure without data is not drawn, and one left by an earlier report into the same
    directory is removed: it would show runs this report does not hold."""
    if text:
        note(text)
    try:
        os.remove(os.path.join(out_dir, name))
    except FileNotFoundError:
        pass


def label(run):
    gamma, rpm = run.get("gamma"), run.get("omega_rpm")
    if gamma is None or rpm is None:
        return os.path.basename(os.path.dirname(run["source"])) or run["source"]
    return f"γ = {gamma:g} N/m, {rpm:g} rpm"


def load_analyses(runs):
    analyses = []
    for run in runs:
        try:
            with open(run["source"]) as f:
                analyses.append(json.load(f))
        except (OSError, ValueError) as e:
            note(f"cannot read {run['source']}: {e}")
            analyses.append({})
    return analyses


def lines_figure(runs, analyses, key, ylabel, name, out_dir):
    fig, ax = plt.subplots(figsize=(6, 4))
    drawn = 0
    for run, a in zip(runs, analyses):
        pts = np.asarray(a.get(key, []), dtype=float)
        if pts.size:
            ax.plot(pts[:, 0] * 1e3, pts[:, 1] * 1e3, label=label(run))
            drawn += 1
    if not drawn:
        plt.close(fig)
        return skip(out_dir, name, f"{name}: no '{key}' in the analyses")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    if key == "surface":
        ax.set_aspect("equal")
    save(fig, out_dir, name)


def scatter_figure(xs, ys, labels, xlabel, ylabel, name, out_dir, line=None, text=None):
    pairs = [(x, y, l) for x, y, l in zip(xs, ys, labels) if x is not None and y is not None]
    if not pairs:
        return skip(out_dir, name, f"{name}: no runs with both values")
    fig, ax = plt.subplots(figsize=(5, 4))
    for x, y, l in pairs:
        ax.plot(x, y, "o", label=l)
    if line:
        x = np.linspace(min(p[0] for p in pairs), max(p[0] for p in pairs), 50)
        ax.plot(x, line["intercept"] + line["slope"] * x, "k--",
                label=f"θ = {line['intercept']:.2f} + {line['slope']:.2f} C_E, R² = {line['r_squared']:.3f}")
    if text:
        ax.text(0.05, 0.92, text, transform=ax.transAxes)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    save(fig, out_dir, name)


def inverse(v):
    return None if v is None else (1.0 / v if v else math.inf)


def cluster_figure(runs, analyses, out_dir):
    fig, ax = plt.subplots(figsize=(5, 4))
    drawn = 0
    for run, a in zip(runs, analyses):
        sizes = np.asarray(a.get("clusters", {}).get("sizes", []), dtype=int)
        if sizes.size == 0:
            continue
        values, counts = np.unique(sizes, return_counts=True)
        (points,) = ax.loglog(values, counts / sizes.size, "o", ms=3, label=label(run))
        fit = a.get("power_law")
        if a.get("alpha") is not None and fit:
            n = np.arange(fit["n_min"], fit["n_max"] + 1)
            share = fit["tail_count"] / fit["sample_count"]
            norm = np.sum(np.arange(fit["n_min"], 100000, dtype=float) ** -a["alpha"])
            ax.loglog(n, share * n ** -a["alpha"] / norm, "-", color=points.get_color(), lw=1,
                      label=f"α = {a['alpha']:.2f} [{a['alpha_interval'][0]:.2f}, {a['alpha_interval'][1]:.2f}]")
        drawn += 1
    if not drawn:
        plt.close(fig)
        return skip(out_dir, "cluster_sizes.png", "cluster_sizes.png: no cluster sizes in the analyses")
    ax.set_xlabel("cluster size N")
    ax.set_ylabel("P(N)")
    ax.legend(fontsize=6)
    save(fig, out_dir, "cluster_sizes.png")


def field_figure(fields_path, runs, analyses, out_dir):
    try:
        import h5py
    except ImportError:
        return skip(out_dir, "eps_field.png", "eps_field.png: h5py missing")
    match = [a for a in analyses if os.path.abspath(a.get("input", "")) == os.path.abspath(fields_path)]
    a = match[0] if match else (analyses[0] if analyses else {})
    frame = a.get("parameters", {}).get("shear_frame", "lab")
    dataset, scale = ("shear_rate", 0.5) if frame == "invariant" else ("shear_strain_rate_paper", 1.0)
    with h5py.File(fields_path, "r") as f:
        g = f["fields"]
        x, y = g["grid/x"][:], g["grid/y"][:]
        if dataset not in g:
            return skip(out_dir, "eps_field.png", f"eps_field.png: {fields_path} has no {dataset}")
        eps = scale * np.abs(g[dataset][:])
    fig, ax = plt.subplots(figsize=(6, 5))
    mesh = ax.pcolormesh(x * 1e3, y * 1e3, eps, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=f"|ε̇_s| (1/s, {frame} frame)")
    for key, style in (("surface", "w-"), ("interface", "r-"), ("shear_band_top", "r:")):
        pts = np.asarray(a.get(key, []), dtype=float)
        if pts.size:
            ax.plot(pts[:, 0] * 1e3, pts[:, 1] * 1e3, style, lw=1.2, label=key.replace("_", " "))
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.legend(fontsize=7, loc="lower right")
    save(fig, out_dir, "eps_field.png")



def read_profile(path):
    """s and h columns of a continuum profile.csv."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        data = np.loadtxt(f, delimiter=",", ndmin=2)
    return data[:, header.index("s")], data[:, header.index("h")]


def case_label(case):
    gamma = case["surface_tension"]
    kind = "dry" if gamma == 0 else f"γ = {gamma:g} N/m"
    return f"{kind}, {case['rpm']:g} rpm ({case['role']})"


def layer_profiles_figure(report_dir, cases, out_dir):
    """Per case: DEM flow depth and the continuum h along the chord, both in d."""
    shown = []
    for c in cases:
        # a case that failed this time may still hold an earlier run's analysis and profile
        if c.get("status", "ok") != "ok":
            continue
        directory = os.path.join(report_dir, c["directory"])
        analysis_path, profile_path = os.path.join(directory, "analysis.json"), os.path.join(directory, "predict", "profile.csv")
        if os.path.exists(analysis_path) and os.path.exists(profile_path):
            with open(analysis_path) as f:
                if json.load(f).get("flow_depth"):  # a run too short to flow has none
                    shown.append((c, analysis_path, profile_path))
    if not shown:
        return skip(out_dir, "layer_profiles.png",
                    "layer_profiles.png skipped: no case has a flow depth in analysis.json and predict/profile.csv")
    columns = min(3, len(shown))
    rows = math.ceil(len(shown) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 3.2 * rows), squeeze=False)
    for ax in axes.flat[len(shown):]:
        ax.set_visible(False)
    for ax, (c, analysis_path, profile_path) in zip(axes.flat, shown):
        with open(analysis_path) as f:
            analysis = json.load(f)
        d = 2.0 * analysis["drum"]["particle_radius"]
        foot, t, _ = surface_chord(analysis["surface"])
        depth = np.asarray(analysis["flow_depth"])
        # the flow depth is sampled per surface column: its station is the surface point at that x
        surface = np.asarray(analysis["surface"])
        y_at = np.interp(depth[:, 0], surface[:, 0], surface[:, 1])
        s_dem = along_chord(np.column_stack([depth[:, 0], y_at]), foot, t)
        s_cont, h_cont = read_profile(profile_path)
        ax.plot(s_dem / d, depth[:, 1] / d, "o", ms=2.5, label="DEM")
        ax.plot(s_cont / d, h_cont / d, "-", label="continuum")
        ax.set_title(case_label(c), fontsize=9)
        ax.set_xlabel("s / d (downslope)")
        ax.set_ylabel("h / d")
    axes.flat[0].legend(fontsize=8)
    fig.tight_layout()
    save(fig, out_dir, "layer_profiles.png")


def h_max_pair_figure(cases, out_dir):
    """h_max of the DEM and of the continuum (theta from the line) against C_E."""
    rows = [c for c in cases if c.get("h_max_dem") is not None and c.get("C_E") is not None]
    if not rows:
        return skip(out_dir, "h_max_dem_and_continuum_vs_C_E.png",
                    "h_max_dem_and_continuum_vs_C_E.png skipped: no case with h_max and C_E")
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for role, marker in (("train", "o"), ("test", "s")):
        sel = [c for c in rows if c["role"] == role]
        ax.plot([c["C_E"] for c in sel], [1e3 * c["h_max_dem"] for c in sel], marker, color="C0", ls="none",
                label=f"DEM ({role})")
        solved = [c for c in sel if c.get("h_max_continuum") is not None]
        ax.plot([c["C_E"] for c in solved], [1e3 * c["h_max_continuum"] for c in solved], marker, color="C1",
                mfc="none", ls="none", label=f"continuum ({role})")
    ax.set_xlabel("C_E = Bo^½ + λ Fr")
    ax.set_ylabel("h_max (mm)")
    ax.legend(fontsize=8)
    save(fig, out_dir, "h_max_dem_and_continuum_vs_C_E.png")

def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("report")
    parser.add_argument("--out", required=True)
    parser.add_argument("--fields")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with open(args.report) as f:
        report = json.load(f)
    runs, fits = report["runs"], report.get("fits", {})
    analyses = load_analyses(runs)
    labels = [label(r) for r in runs]
    col = lambda key: [r.get(key) for r in runs]  # noqa: E731
    lines_figure(runs, analyses, "surface", "y (mm)", "surface_profiles.png", args.out)
    lines_figure(runs, analyses, "flow_depth", "h (mm)", "flow_depth.png", args.out)
    scatter_figure([inverse(w) for w in col("We_paper")], col("theta"), labels, "1 / We (paper convention)",
                   "θ (deg)", "theta_vs_inverse_We.png", args.out)
    scatter_figure(col("C_E"), col("theta"), labels, "C_E = Bo^½ + λ Fr", "θ (deg)", "theta_vs_C_E.png", args.out,
                   line=fits.get("theta_vs_C_E"))
    h_max_d = col("h_max_d")
    scatter_figure(col("We_paper"), h_max_d, labels, "We (paper convention)", "h_max / d", "h_max_vs_We.png", args.out)
    scatter_figure(col("C_E"), h_max_d, labels, "C_E", "h_max / d", "h_max_vs_C_E.png", args.out)
    cluster_figure(runs, analyses, args.out)
    scatter_figure(col("We_paper"), col("alpha"), labels, "We (paper convention)", "α", "alpha_vs_We.png", args.out)
    r = fits.get("pearson_h_max_alpha")
    scatter_figure(col("alpha"), h_max_d, labels, "α", "h_max / d", "h_max_vs_alpha.png", args.out,
                   text=None if r is None else f"Pearson r = {r:.2f}")
    if args.fields:
        field_figure(args.fields, runs, analyses, args.out)
    else:
        skip(args.out, "eps_field.png")
    if "cases" in report:
        layer_profiles_figure(os.path.dirname(os.path.abspath(args.report)), report["cases"], args.out)
        h_max_pair_figure(report["cases"], args.out)
    else:
        for name in ("layer_profiles.png", "h_max_dem_and_continuum_vs_C_E.png"):
            skip(args.out, name)


if __name__ == "__main__":
    main()
