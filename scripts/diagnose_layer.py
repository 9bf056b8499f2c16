#!/usr/bin/python3
"""Compare the continuum drum layer with the DEM along the layer, from one case's files.

usage: diagnose_layer.py CASE_DIR [--rheology RHEOLOGY.toml] [--out DIR]

CASE_DIR is a sweep case directory (fields.h5, analysis.json, predict*/profile.csv). Along the
DEM's flowing layer, at each interface station of analysis.json, it samples the coarse-grained
fields on the normal to the local interface, from the free surface down to the interface:

  h        the DEM flow depth (analysis.json flow_depth)
  u_mean   depth-averaged velocity along the layer, u_surf the velocity at the surface
  q_dem    the layer's volume flux of bulk at phi_layer, int(phi u dn) / phi_layer
  q_kin    the rigid bed's flux through the same cut, phi_bed omega (L^2 - s^2 - 2 a h - h^2) / (2 phi_layer)
  chi      int(u^2) / (h u_mean^2)
  mu_base  tau / P of the cells within 1 d above the interface

and, if a rheology file is given, the friction T1 of a uniform layer that carries q_dem in the DEM's
depth h (what the continuum would need). Writes layer_diagnosis.csv and layer_diagnosis.png
(DEM and continuum h(s), u_mean, the fluxes, the friction budget) into --out (default CASE_DIR).
"""
import argparse
import csv
import json
import math
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures"))
from drum_chord import surface_chord  # noqa: E402


def load_fields(path):
    with h5py.File(path, "r") as f:
        g = f["fields"]
        x = g["grid/x"][()]
        y = g["grid/y"][()]
        out = {"x": x, "y": y, "d": float(g.attrs["mean_diameter"])}
        for name in ("solid_fraction", "pressure", "shear_stress", "inertial_number", "shear_rate"):
            if name in g:
                out[name] = g[name][()]
        out["velocity"] = g["velocity"][()]
        for name in ("boundary_force_front", "boundary_force_back"):
            if name in g:
                out[name] = g[name][()]
    return out


def bilinear(field, x, y, px, py):
    """Field [ny][nx](...) at (px, py); NaN outside the grid."""
    fx = (px - x[0]) / (x[1] - x[0])
    fy = (py - y[0]) / (y[1] - y[0])
    i, j = int(math.floor(fx)), int(math.floor(fy))
    if i < 0 or j < 0 or i + 1 >= len(x) or j + 1 >= len(y):
        return np.nan * np.ones(field.shape[2:]) if field.ndim > 2 else math.nan
    a, b = fx - i, fy - j
    return ((1 - a) * (1 - b) * field[j, i] + a * (1 - b) * field[j, i + 1]
            + (1 - a) * b * field[j + 1, i] + a * b * field[j + 1, i + 1])


def fill_geometry(radius, fill):
    lo, hi = 0.0, 2 * math.pi
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if (mid - math.sin(mid)) / (2 * math.pi) < fill:
            lo = mid
        else:
            hi = mid
    alpha = 0.5 * (lo + hi)
    return radius * math.cos(alpha / 2), radius * math.sin(alpha / 2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case_dir")
    ap.add_argument("--out")
    ap.add_argument("--drum-depth", type=float, default=0.01, help="W (m), for the end-plate traction")
    args = ap.parse_args()
    case = args.case_dir
    out_dir = args.out or case
    fields = load_fields(os.path.join(case, "fields.h5"))
    analysis = json.load(open(os.path.join(case, "analysis.json")))
    d = fields["d"]
    omega = analysis["omega_rpm"] * 2 * math.pi / 60
    radius = analysis["drum"]["drum_radius"]
    phi_bed = analysis["bed_solid_fraction"]
    surface = np.array(analysis["surface"])
    interface = np.array(analysis["interface"])
    depth = np.array(analysis["flow_depth"])
    foot, t, slope = surface_chord(surface)
    n_out = np.array([-t[1], t[0]])
    if n_out[1] < 0:
        n_out = -n_out
    a = float(np.dot(foot, n_out))  # signed distance of the chord from the centre (> 0: centre above)
    a = -a if a < 0 else a
    half_length = math.sqrt(max(radius * radius - a * a, 0.0))
    phi_field = fields["solid_fraction"]
    rho_p = 2460.0
    depth_w = args.drum_depth
    sin_t = math.sin(math.atan(abs(slope)))
    cos_t = math.cos(math.atan(abs(slope)))
    # rotation sense: the one whose rigid rotation matches the bed's velocity
    bed = (fields["shear_rate"] < omega) & (fields["solid_fraction"] > 0.8 * phi_bed)
    X, Y = np.meshgrid(fields["x"], fields["y"])
    mismatch = [np.nanmean(np.hypot(fields["velocity"][..., 0] + sg * omega * Y, fields["velocity"][..., 1] - sg * omega * X)[bed])
                for sg in (1.0, -1.0)]
    omega_sign = 1.0 if mismatch[0] < mismatch[1] else -1.0
    vel = fields["velocity"]
    rows = []
    for k, (px, py) in enumerate(interface):
        # flow depth at this station: nearest flow_depth entry in x
        h = float(depth[np.argmin(np.abs(depth[:, 0] - px)), 1])
        s = float(np.dot(np.array([px, py]) - foot, t))
        samples = 40
        us, phis = [], []
        for m in range(samples + 1):
            z = h * m / samples  # from the interface up to the surface
            p = np.array([px, py]) + z * n_out
            v = bilinear(vel, fields["x"], fields["y"], p[0], p[1])
            ph = bilinear(phi_field, fields["x"], fields["y"], p[0], p[1])
            us.append(float(np.dot(v[:2], t)) if np.all(np.isfinite(v)) else math.nan)
            phis.append(ph)
        us, phis = np.array(us), np.array(phis)
        if not np.all(np.isfinite(us)):
            continue
        u_mean = float(np.trapz(us, dx=h / samples) / h)
        q_phi = float(np.trapz(np.nan_to_num(phis) * us, dx=h / samples))
        chi = float(np.trapz(us * us, dx=h / samples) / (h * u_mean * u_mean)) if u_mean > 0 else math.nan
        # Momentum budget per unit area of the layer: driving rho_p g sin(theta) int(phi),
        # basal shear tau_b, end-plate friction int(-b.u_rel) against the plates' slip (both plates).
        wall = []
        for m in range(samples + 1):
            p = np.array([px, py]) + h * m / samples * n_out
            rel = bilinear(vel, fields["x"], fields["y"], p[0], p[1])[:2] - omega_sign * omega * np.array([-p[1], p[0]])
            speed = np.hypot(rel[0], rel[1])
            total = 0.0
            for name in ("boundary_force_front", "boundary_force_back"):
                if name in fields:
                    b = bilinear(fields[name], fields["x"], fields["y"], p[0], p[1])[:2]
                    total += -float(np.dot(b, rel)) / speed if speed > 0 else 0.0
            wall.append(total)
        wall_traction = float(np.trapz(np.nan_to_num(wall), dx=h / samples))
        weight = rho_p * 9.81 * float(np.trapz(np.nan_to_num(phis), dx=h / samples))
        pb = np.array([px, py]) + 0.5 * d * n_out
        tau = bilinear(fields["shear_stress"], fields["x"], fields["y"], pb[0], pb[1])
        pres = bilinear(fields["pressure"], fields["x"], fields["y"], pb[0], pb[1])
        tau_b = bilinear(fields["shear_stress"], fields["x"], fields["y"], pb[0], pb[1])
        rows.append({"weight_sin": weight * sin_t, "tau_base": tau_b, "wall_traction": wall_traction,
                     "wall_over_weight_cos": wall_traction / (weight * cos_t), "P_base_over_weight_cos": pres / (weight * cos_t),
                     "x": px, "s": s, "h": h, "h_d": h / d, "u_mean": u_mean, "u_surf": us[-1],
                     "u_interface": us[0], "phi_mean": float(np.nanmean(phis)), "q_phi": q_phi,
                     "chi": chi, "mu_base": tau / pres if pres > 0 else math.nan})
    rows.sort(key=lambda r: r["s"])
    phi_layer = float(np.nanmean([r["phi_mean"] for r in rows]))
    for r in rows:
        r["q_dem"] = r["q_phi"] / phi_layer
        r["q_kin"] = phi_bed * omega * (half_length ** 2 - r["s"] ** 2 - 2 * a * r["h"] - r["h"] ** 2) / (2 * phi_layer)
    os.makedirs(out_dir, exist_ok=True)
    keys = list(rows[0].keys())
    with open(os.path.join(out_dir, "layer_diagnosis.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    summary = {
        "theta_chord_deg": math.degrees(math.atan(abs(slope))), "chord_offset_a": a, "half_length_L": half_length,
        "phi_layer_sampled": phi_layer, "phi_bed": phi_bed,
        "h_max_d": max(r["h_d"] for r in rows),
        "chi_centre": float(np.nanmedian([r["chi"] for r in rows if abs(r["s"]) < half_length / 3])),
        "q_dem_over_q_kin_centre": float(np.nanmedian([r["q_dem"] / r["q_kin"] for r in rows if abs(r["s"]) < half_length / 3])),
        "tau_base_over_weight_sin_centre": float(np.nanmedian([r["tau_base"] / r["weight_sin"] for r in rows if abs(r["s"]) < half_length / 3])),
        "wall_over_weight_sin_centre": float(np.nanmedian([r["wall_traction"] / r["weight_sin"] for r in rows if abs(r["s"]) < half_length / 3])),
        "wall_over_weight_cos_centre": float(np.nanmedian([r["wall_over_weight_cos"] for r in rows if abs(r["s"]) < half_length / 3])),
        "P_base_over_weight_cos_centre": float(np.nanmedian([r["P_base_over_weight_cos"] for r in rows if abs(r["s"]) < half_length / 3])),
        "mu_base_centre": float(np.nanmedian([r["mu_base"] for r in rows if abs(r["s"]) < half_length / 3])),
        "u_surf_over_u_mean_centre": float(np.nanmedian([r["u_surf"] / r["u_mean"] for r in rows if abs(r["s"]) < half_length / 3])),
        "u_interface_over_u_mean_centre": float(np.nanmedian([r["u_interface"] / r["u_mean"] for r in rows if abs(r["s"]) < half_length / 3])),
    }
    json.dump(summary, open(os.path.join(out_dir, "layer_diagnosis.json"), "w"), indent=2)
    print(json.dumps(summary, indent=2))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    s = np.array([r["s"] for r in rows]) / d
    ax[0, 0].plot(s, [r["h_d"] for r in rows], "k.", label="DEM")
    for name, style in (("predict", "b-"), ("predict_dem_theta", "r--")):
        prof = os.path.join(case, name, "profile.csv")
        if os.path.exists(prof):
            p = np.genfromtxt(prof, delimiter=",", names=True)
            ax[0, 0].plot(p["s"] / d, p["h"] / d, style, label=f"continuum ({name})")
            ax[0, 1].plot(p["s"] / d, p["u_mean"], style)
    ax[0, 0].set_ylabel("h / d")
    ax[0, 0].legend(fontsize=7)
    ax[0, 1].plot(s, [r["u_mean"] for r in rows], "k.", label="u_mean DEM")
    ax[0, 1].plot(s, [r["u_surf"] for r in rows], "g.", label="u_surf DEM")
    ax[0, 1].set_ylabel("m/s")
    ax[0, 1].legend(fontsize=7)
    ax[1, 0].plot(s, [r["q_dem"] for r in rows], "k.", label="q DEM")
    ax[1, 0].plot(s, [r["q_kin"] for r in rows], "b-", label="q rigid bed")
    ax[1, 0].set_ylabel("m^2/s")
    ax[1, 0].legend(fontsize=7)
    ax[1, 1].plot(s, [r["mu_base"] for r in rows], "k.", label="tau/P near the interface")
    ax[1, 1].axhline(math.tan(math.radians(summary["theta_chord_deg"])), color="b", label="tan theta (chord)")
    ax[1, 1].legend(fontsize=7)
    for a_ in ax.flat:
        a_.set_xlabel("s / d (downslope)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "layer_diagnosis.png"), dpi=110)


if __name__ == "__main__":
    main()
