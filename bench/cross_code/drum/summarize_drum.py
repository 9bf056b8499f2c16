#!/usr/bin/env python3
"""Table of the cross-code drum (bench/cross_code/README.md, "The drum").

    summarize_drum.py RESULTS_DIR [--correlation-time 0.05] [--cases "dry wet"]

Reads RESULTS_DIR/analysis_{gb,lig}_{CASE}.json (grainbridge analyze) and timings.csv, prints
the four runs, the differences grainbridge - LIGGGHTS and the timings, and writes
RESULTS_DIR/drum.csv. Statistical error of a per-frame mean: standard deviation / sqrt(N_indep),
N_indep = window / correlation time (0.05 s, docs/analysis.md), also shown with the correlation
time measured on the series (integrated autocorrelation, summed to its first zero crossing).
The error of a difference is the two errors added in quadrature.
"""
import argparse
import csv
import json
import math
import os

import numpy as np

ANGLES = ("surface_slope_deg", "repose_angle_deg", "straight_slope_deg")


def integrated_time(t, y):
    """tau = dt (1/2 + sum_k rho_k) up to the first rho_k <= 0 (frames equally spaced)."""
    y = np.asarray(y, float) - np.mean(y)
    if len(y) < 4 or np.var(y) == 0:
        return float("nan")
    dt = float(np.median(np.diff(t)))
    n = len(y)
    tau = 0.5
    for k in range(1, n // 2):
        rho = float(np.dot(y[:-k], y[k:]) / ((n - k) * np.var(y)))
        if rho <= 0:
            break
        tau += rho
    return 2.0 * tau * dt  # spacing of independent samples


def run_row(code, case, a, tcorr):
    fa = a.get("frame_angles") or {}
    t = fa.get("time", [])
    row = {"code": code, "case": case, "frames": len(t), "frames_skipped": fa.get("frames_skipped"),
           "t_from": min(t) if t else None, "t_to": max(t) if t else None,
           "surface_slope_deg": a.get("surface_slope_deg"), "repose_angle_deg": a.get("repose_angle_deg"),
           "straight_slope_deg": a.get("straight_slope_deg"), "h_max_d": a.get("h_max_d"),
           "flow_mode": (a.get("flow_mode") or {}).get("mode")}
    window = (max(t) - min(t) + float(np.median(np.diff(t)))) if len(t) > 1 else float("nan")
    for ang in ANGLES:
        s = (fa.get("statistics") or {}).get(ang, {})
        y = fa.get(ang, [])
        sd = s.get("standard_deviation")
        n_ind = window / tcorr
        tau = integrated_time(t, y) if y else float("nan")
        n_meas = window / tau if tau and tau == tau else float("nan")
        short = ang.replace("_deg", "")
        row[f"frame_{short}_mean"] = s.get("mean")
        row[f"frame_{short}_sd"] = sd
        row[f"frame_{short}_p05"] = s.get("p05")
        row[f"frame_{short}_p95"] = s.get("p95")
        row[f"frame_{short}_err"] = sd / math.sqrt(n_ind) if sd is not None else None
        row[f"frame_{short}_tau_s"] = tau
        row[f"frame_{short}_err_measured_tau"] = sd / math.sqrt(max(n_meas, 1.0)) if sd is not None and n_meas == n_meas else None
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--correlation-time", type=float, default=0.05)
    ap.add_argument("--cases", default="dry wet", help="space-separated, as run_drum.sh's DRUM_CASES")
    o = ap.parse_args()
    cases = o.cases.split()
    rows = []
    for case in cases:
        for code in ("gb", "lig"):
            path = os.path.join(o.results, f"analysis_{code}_{case}.json")
            with open(path) as f:
                rows.append(run_row({"gb": "grainbridge", "lig": "liggghts"}[code], case, json.load(f),
                                    o.correlation_time))
    for case in cases:
        g = next(r for r in rows if r["case"] == case and r["code"] == "grainbridge")
        l = next(r for r in rows if r["case"] == case and r["code"] == "liggghts")
        d = {"code": "difference gb-lig", "case": case}
        for k, v in g.items():
            if k in ("code", "case", "flow_mode") or not isinstance(v, (int, float)) or v is None:
                continue
            lv = l.get(k)
            if not isinstance(lv, (int, float)):
                continue
            if k.endswith("_err") or k.endswith("_err_measured_tau"):
                d[k] = math.hypot(v, lv)
            elif k.endswith("_sd") or k.endswith("_tau_s") or k in ("frames", "frames_skipped", "t_from", "t_to"):
                continue
            else:
                d[k] = v - lv
        d["flow_mode"] = f"{g['flow_mode']} / {l['flow_mode']}"
        rows.append(d)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(os.path.join(o.results, "drum.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})

    def fmt(v, p=2):
        return "-" if v is None or (isinstance(v, float) and v != v) else (f"{v:.{p}f}" if isinstance(v, float) else str(v))

    print(f"{'run':>26} {'surface':>8} {'repose':>8} {'straight':>8} {'h_max/d':>8}  {'frame slope mean +- err (sd, p05-p95, tau)':<44} mode")
    for r in rows:
        name = f"{r['code']} {r['case']}"
        fr = (f"{fmt(r.get('frame_surface_slope_mean'))} +- {fmt(r.get('frame_surface_slope_err'))}"
              + (f" (sd {fmt(r.get('frame_surface_slope_sd'))}, {fmt(r.get('frame_surface_slope_p05'), 1)}-"
                 f"{fmt(r.get('frame_surface_slope_p95'), 1)}, {fmt(r.get('frame_surface_slope_tau_s'), 3)} s)"
                 if "frame_surface_slope_sd" in r else ""))
        print(f"{name:>26} {fmt(r.get('surface_slope_deg')):>8} {fmt(r.get('repose_angle_deg')):>8} "
              f"{fmt(r.get('straight_slope_deg')):>8} {fmt(r.get('h_max_d')):>8}  {fr:<44} {r.get('flow_mode')}")
    tpath = os.path.join(o.results, "timings.csv")
    if os.path.exists(tpath):
        print("\ntimings (1 thread each):")
        with open(tpath) as f:
            for t in csv.DictReader(f):
                print(f"  {t['code']:>12} {t['case']}: {float(t['wall_s']):8.1f} s wall, {t['steps']} steps x {t['particles']} "
                      f"particles, {float(t['particle_steps_per_s']):.3g} particle-steps/s")


if __name__ == "__main__":
    main()
