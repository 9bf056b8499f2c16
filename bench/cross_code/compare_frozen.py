#!/usr/bin/env python3
"""Compares the first-evaluation contact forces of grainbridge and LIGGGHTS 3.8 (README.md).

    compare_frozen.py SCRATCH [--csv-dir DIR] [--tol 1e-6]

SCRATCH is what run.sh fills: config.json, gbout/<variant>_dt{1,2}/snapshots.h5 and
lig/<variant>_{pairs,atoms}.dump. Prints one table per force kind and a summary, writes
DIR/frozen_forces.csv (every compared row) and DIR/summary.csv (maximum per kind).

grainbridge's t = 0 evaluation advances no tangential or rolling spring (as LIGGGHTS' setup with
shearupdate = 0), so its t = 0 forces are compared directly (the dt1 run). The dt2 run is a check
of that: every t = 0 force (normal, tangential, capillary, per-atom) must be bitwise equal in both.

Exit status: 0 when every strict kind agrees to tol and the dt check holds; 1 otherwise.
Informational kinds (the wet_exact_share diagnostic: a constant bridge_share instead of the
preset's geometric volume, different by design for unequal radii) are printed with the
difference Python predicts from the two volume rules, and never fail.

Relative difference of a row = |F_gb - F_lig| / max(|F_gb|, |F_lig|), vectors in N, both forces on
the first partner (lower id; the particle for walls).
"""
import argparse
import csv
import json
import math
import os
import sys

import h5py
import numpy as np

# kinds that are reported but never fail the run
INFORMATIONAL = {
    "capillary_exact_share_unequal":
        "diagnostic: constant share 0.0669873 vs easo's geometric split, differs by design for unequal radii",
    "capillary_exact_share_equal":
        "diagnostic: constant share 0.0669873 equals easo's split for equal radii",
}


# ---------------------------------------------------------------- reading

def gb_frame0(path):
    with h5py.File(path, "r") as f:
        c = f["contacts"]
        s, n = int(c["frame_start"][0]), int(c["frame_count"][0])
        assert int(f["particles/all/position/step"][0]) == 0
        return {
            "pairs": c["pairs"][s:s + n],
            "fn": c["force_normal"][s:s + n],
            "ft": c["force_tangential"][s:s + n],
            "fc": c["force_capillary"][s:s + n],
            "bridge": c["bridge"][s:s + n],
            "force": f["particles/all/force/value"][0],
            "mass": f["particles/all/mass/value"][0],
        }


def gb_rows(frame):
    """{(i, j): (fn, ft, fc, bridged)} with i < j for pairs, j < 0 for walls; forces on i."""
    out = {}
    for k, (i, j) in enumerate(frame["pairs"]):
        i, j = int(i), int(j)
        sign = 1.0
        if j >= 0 and j < i:
            i, j, sign = j, i, -1.0
        out[(i, j)] = (sign * frame["fn"][k], sign * frame["ft"][k], sign * frame["fc"][k], int(frame["bridge"][k]))
    return out


def read_dump_blocks(path):
    """Last block of a LAMMPS text dump: (column names, rows as float array). Each input ends with
    `run 0`, so the last block is its setup evaluation (step 0; step 1 for the two-stage gap case)."""
    with open(path) as f:
        lines = f.read().splitlines()
    starts = [k for k, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    block = lines[starts[-1]:]
    head = next(k for k, l in enumerate(block) if l.startswith("ITEM: ENTRIES") or l.startswith("ITEM: ATOMS"))
    cols = block[head].split()[2:]
    rows = [list(map(float, l.split())) for l in block[head + 1:] if l.strip()]
    return cols, np.array(rows).reshape(-1, len(cols))


def lig_pairs(path):
    """pair/gran/local id force force_normal force_tangential delta -> {(i, j): (f, fn, ft)} (0-based ids, on i)."""
    _, a = read_dump_blocks(path)
    out = {}
    for row in a:
        i, j = int(row[0]) - 1, int(row[1]) - 1
        f, fn, ft = row[3:6], row[6:9], row[9:12]
        if j < i:
            i, j, f, fn, ft = j, i, -f, -fn, -ft
        out[(i, j)] = (f, fn, ft)
    return out


def lig_atoms(path):
    cols, a = read_dump_blocks(path)
    k = {c: n for n, c in enumerate(cols)}
    order = np.argsort(a[:, k["id"]])
    a = a[order]
    return {"f": a[:, [k["fx"], k["fy"], k["fz"]]], "x": a[:, [k["x"], k["y"], k["z"]]],
            "mass": a[:, k["mass"]], "radius": a[:, k["radius"]]}


# ---------------------------------------------------------------- model pieces used in Python

def contact_geometry(p, i, j):
    """n (from j to i), overlap, R*, v_tc for a pair (j >= 0) or the plane z = 0 (j < 0)."""
    xi, vi, wi, ri = (np.array(p[i][k]) if k != "r" else p[i][k] for k in ("x", "v", "w", "r"))
    if j < 0:
        n = np.array([0.0, 0.0, 1.0])
        overlap = ri - xi[2]
        ci = ri - 0.5 * overlap
        vn = vi.dot(n)
        vtc = vi - vn * n - ci * np.cross(wi, n)
        return n, overlap, ri, vtc, 0.0
    xj, vj, wj, rj = (np.array(p[j][k]) if k != "r" else p[j][k] for k in ("x", "v", "w", "r"))
    d = xi - xj
    dist = np.linalg.norm(d)
    n = d / dist
    overlap = ri + rj - dist
    touch = max(overlap, 0.0)
    ci, cj = ri - 0.5 * touch, rj - 0.5 * touch
    vr = vi - vj
    vn = vr.dot(n)
    vtc = vr - vn * n - np.cross(ci * wi + cj * wj, n)
    return n, overlap, ri * rj / (ri + rj), vtc, -overlap


def soulie(gap, ri, rj, v_bridge, gamma):
    """Soulie capillary magnitude at gap (clamped at 0), theta = 0."""
    r2 = max(ri, rj)
    lv = math.log(v_bridge / r2 ** 3)
    a = -1.1 * math.exp(-0.53 * lv)
    b = -0.0082 * lv + 0.48
    c = 0.0018 * lv + 0.078
    return math.pi * gamma * math.sqrt(ri * rj) * (c + math.exp(a * max(gap, 0.0) / r2 + b))


def bridge_volumes(ri, rj, liquid, share):
    """(share rule: share (V_liq,i + V_liq,j), easo's geometric cap split) for a pair."""
    vi = liquid["volume_fraction"] * 4.0 / 3.0 * math.pi * ri ** 3
    vj = liquid["volume_fraction"] * 4.0 / 3.0 * math.pi * rj ** 3
    shared = share * (vi + vj)
    s = ri + rj
    easo = 0.5 * vi * (1.0 - math.sqrt(1.0 - rj * rj / (s * s))) + 0.5 * vj * (1.0 - math.sqrt(1.0 - ri * ri / (s * s)))
    return shared, easo


# ---------------------------------------------------------------- comparison

class Table:
    def __init__(self):
        self.rows = []

    def add(self, variant, kind, i, j, gb, lig, note="", predicted="", residual=""):
        """predicted / residual: informational rows only (the relative difference Python predicts
        from the two bridge-volume rules, and what is left after applying it to grainbridge)."""
        gb, lig = np.asarray(gb, float), np.asarray(lig, float)
        self.rows.append({"variant": variant, "kind": kind, "i": i, "j": j,
                          "gb_x": gb[0], "gb_y": gb[1], "gb_z": gb[2], "lig_x": lig[0], "lig_y": lig[1], "lig_z": lig[2],
                          "gb_mag": float(np.linalg.norm(gb)), "lig_mag": float(np.linalg.norm(lig)),
                          "rel_diff": rel_diff(gb, lig), "predicted_rel_diff": predicted,
                          "residual_after_prediction": residual, "note": note})


def rel_diff(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(np.linalg.norm(a), np.linalg.norm(b))
    return float(np.linalg.norm(a - b) / scale) if scale > 0 else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scratch")
    ap.add_argument("--csv-dir", default=None)
    ap.add_argument("--tol", type=float, default=1e-6)
    args = ap.parse_args()
    S = args.scratch
    cfg = json.load(open(os.path.join(S, "config.json")))
    liq = cfg["liquid"]

    # ---- grainbridge: the dt1 run is compared; the dt2 run must give bitwise the same t = 0 forces
    gb = {}
    dt_check = {"contacts": 0, "atoms": 0, "differ": []}
    for v in cfg["variants"]:
        f1 = gb_frame0(os.path.join(S, "gbout", f"{v}_dt1", "snapshots.h5"))
        f2 = gb_frame0(os.path.join(S, "gbout", f"{v}_dt2", "snapshots.h5"))
        r1, r2 = gb_rows(f1), gb_rows(f2)
        if r1.keys() != r2.keys():
            dt_check["differ"].append(f"{v}: contact sets differ")
        for key in r1.keys() & r2.keys():
            dt_check["contacts"] += 1
            for name, a, b in zip(("force_normal", "force_tangential", "force_capillary"), r1[key][:3], r2[key][:3]):
                if not np.array_equal(a, b):
                    dt_check["differ"].append(f"{v} {key} {name}: rel {rel_diff(a, b):.3e}")
        dt_check["atoms"] += len(f1["force"])
        if not np.array_equal(f1["force"], f2["force"]):
            dt_check["differ"].append(f"{v}: per-atom force, max |dF| {np.abs(f1['force'] - f2['force']).max():.3e} N")
        gb[v] = {key: {"fn": fn, "ft": ft, "fc": fc, "bridge": b} for key, (fn, ft, fc, b) in r1.items()}

    lig = {}
    for v, spec in cfg["variants"].items():
        if v == "wet_exact_share":
            continue
        entry = {"atoms": lig_atoms(os.path.join(S, "lig", f"{v}_atoms.dump"))}
        if spec["case"] == "cluster":
            entry["pairs"] = lig_pairs(os.path.join(S, "lig", f"{v}_pairs.dump"))
        lig[v] = entry

    T = Table()

    # ---- cluster pairs and the plane
    P = cfg["cases"]["cluster"]["particles"]
    for v in ("dry", "wet", "visc", "wet_exact_share", "hooke"):
        lv = "wet" if v == "wet_exact_share" else v
        gbp = gb[v]
        ligp = lig[lv]["pairs"]
        pair_keys = sorted(k for k in gbp if k[1] >= 0)
        assert set(pair_keys) == set(ligp.keys()), f"{v}: different contact sets {set(pair_keys) ^ set(ligp.keys())}"
        for (i, j) in pair_keys:
            g, (lf, lfn, lft) = gbp[(i, j)], ligp[(i, j)]
            ri, rj = P[i]["r"], P[j]["r"]
            note = "equal radii" if ri == rj else "unequal radii"
            if v in ("dry", "hooke"):
                T.add(v, f"{v}_normal", i, j, g["fn"], lfn, note=note)
                T.add(v, f"{v}_tangential", i, j, g["ft"], lft, note=note)
            elif v == "wet":
                T.add(v, "wet_normal", i, j, g["fn"], lfn, note=note)
                T.add(v, "wet_tangential", i, j, g["ft"], lft, note=note)
                lcap = lfn - lig["dry"]["pairs"][(i, j)][1]
                T.add(v, "capillary", i, j, g["fc"], lcap, note=note)
            elif v == "wet_exact_share":
                # informational: Soulie's force with the share volume against easo's volume
                share = cfg["variants"][v]["liquid"]["bridge_share"]
                vshare, veaso = bridge_volumes(ri, rj, liq, share)
                ratio = soulie(0.0, ri, rj, veaso, liq["gamma"]) / soulie(0.0, ri, rj, vshare, liq["gamma"])
                lcap = lfn - lig["dry"]["pairs"][(i, j)][1]
                T.add(v, "capillary_exact_share_" + ("equal" if ri == rj else "unequal"), i, j, g["fc"], lcap,
                      note=note, predicted=abs(ratio - 1.0), residual=rel_diff(g["fc"] * ratio, lcap))
            elif v == "visc":
                T.add(v, "visc_total_normal", i, j, g["fn"], lfn, note=note)
                T.add(v, "visc_total_tangential", i, j, g["ft"], lft, note=note)
                T.add(v, "viscous_normal", i, j, g["fn"] - gb["wet"][(i, j)]["fn"], lfn - lig["wet"]["pairs"][(i, j)][1],
                      note=note)
                T.add(v, "viscous_tangential", i, j, g["ft"] - gb["wet"][(i, j)]["ft"],
                      lft - lig["wet"]["pairs"][(i, j)][2], note=note)
        if v == "wet_exact_share":
            continue
        atoms = lig[lv]["atoms"]
        for (i, j) in sorted(k for k in gbp if k[1] < 0):
            g = gbp[(i, j)]
            f = atoms["f"][i]  # an isolated bead: its total force is the wall force
            fn = np.array([0.0, 0.0, f[2]])
            prefix = "hooke_" if v == "hooke" else ""
            T.add(v, prefix + "wall_normal", i, j, g["fn"], fn, note="plane z = 0, dry in both")
            T.add(v, prefix + "wall_tangential", i, j, g["ft"], f - fn, note="plane z = 0, dry in both")

    # ---- wet plane: easo in the wall model (the isolated wall beads of the cluster case)
    gbp, atoms = gb["wet_wall"], lig["wet_wall"]["atoms"]
    for (i, j) in sorted(k for k in gbp if k[1] < 0):
        g = gbp[(i, j)]
        f = atoms["f"][i]
        fd = lig["dry"]["atoms"]["f"][i]
        lcap = np.array([0.0, 0.0, f[2] - fd[2]])
        note = "plane z = 0, easo in the wall model (V_b = 0.5 V_liq,i)"
        T.add("wet_wall", "wall_capillary", i, j, g["fc"], lcap, note=note)
        fn = np.array([0.0, 0.0, f[2]])
        T.add("wet_wall", "wall_wet_normal", i, j, g["fn"], fn, note=note)
        T.add("wet_wall", "wall_wet_tangential", i, j, g["ft"], f - fn, note=note)

    # ---- separated bridged pairs (per-atom forces of isolated pairs)
    G = cfg["cases"]["gap"]["particles"]
    for v in ("gap_wet", "gap_visc"):
        gbp = gb[v]
        atoms = lig[v]["atoms"]
        for (i, j) in cfg["cases"]["gap"]["pairs"]:
            n, overlap, r_eff, vtc, gap = contact_geometry(G, i, j)
            g = gbp.get((i, j))
            assert g is not None and g["bridge"] == 1, f"{v}: pair {(i, j)} not bridged in grainbridge"
            f = atoms["f"][i]
            fn = f.dot(n) * n
            ri, rj = G[i]["r"], G[j]["r"]
            note = f"gap {gap * 1e6:.1f} um, {'equal' if ri == rj else 'unequal'} radii"
            if v == "gap_wet":
                T.add(v, "gap_capillary", i, j, g["fc"], fn, note=note)
                T.add(v, "gap_normal", i, j, g["fn"], fn, note=note)
            else:
                lw = lig["gap_wet"]["atoms"]["f"][i]
                T.add(v, "gap_total_normal", i, j, g["fn"], fn, note=note)
                T.add(v, "gap_viscous_normal", i, j, g["fn"] - gb["gap_wet"][(i, j)]["fn"], fn - lw.dot(n) * n, note=note)
                T.add(v, "gap_viscous_tangential", i, j, g["ft"], f - fn, note=note)

    # ---- print
    kinds = []
    for row in T.rows:
        if row["kind"] not in kinds:
            kinds.append(row["kind"])
    failed = False
    summary = []
    for kind in kinds:
        rows = [r for r in T.rows if r["kind"] == kind]
        info = kind in INFORMATIONAL
        print(f"\n== {kind} ({rows[0]['variant']})" + (f"  [informational: {INFORMATIONAL[kind]}]" if info else ""))
        extra = f" {'predicted':>10} {'residual':>10}" if info else ""
        print(f"{'pair':>10} {'|F| grainbridge':>16} {'|F| LIGGGHTS':>16} {'rel diff':>10}{extra}  note")
        for r in rows:
            pair = f"{r['i']}-{r['j']}" if r["j"] >= 0 else f"{r['i']}-wall"
            extra = f" {r['predicted_rel_diff']:10.2e} {r['residual_after_prediction']:10.2e}" if info else ""
            print(f"{pair:>10} {r['gb_mag']:16.9e} {r['lig_mag']:16.9e} {r['rel_diff']:10.2e}{extra}  {r['note']}")
        worst = max(r["rel_diff"] for r in rows)
        ok = worst <= args.tol
        if info:
            status = "info"
        else:
            status = "ok" if ok else "DIFFERS"
            failed |= not ok
        summary.append({"kind": kind, "variant": rows[0]["variant"], "rows": len(rows), "max_rel_diff": worst,
                        "role": "informational" if info else "strict", "status": status,
                        "max_predicted_rel_diff": max(r["predicted_rel_diff"] for r in rows) if info else "",
                        "max_residual_after_prediction": max(r["residual_after_prediction"] for r in rows) if info else ""})
    print("\n== summary (tolerance %.0e; informational kinds never fail)" % args.tol)
    print(f"{'kind':>30} {'rows':>5} {'max rel diff':>13}  status")
    for s in summary:
        tail = ""
        if s["role"] == "informational":
            tail = (f"  (predicted from the volume rules {s['max_predicted_rel_diff']:.3e}, "
                    f"residual {s['max_residual_after_prediction']:.3e})")
        print(f"{s['kind']:>30} {s['rows']:5d} {s['max_rel_diff']:13.3e}  {s['status']}{tail}")
    ok_dt = not dt_check["differ"]
    print(f"t = 0 forces independent of dt (dt1 = {cfg['dt'][0]:.0e} s vs dt2 = {cfg['dt'][1]:.0e} s, bitwise): "
          f"{'ok' if ok_dt else 'DIFFERS'} ({dt_check['contacts']} contacts: normal, tangential, capillary; "
          f"{dt_check['atoms']} per-atom forces)")
    for line in dt_check["differ"][:20]:
        print("   " + line)
    failed |= not ok_dt
    summary.append({"kind": "t0_force_dt_independent", "variant": "all", "rows": dt_check["contacts"],
                    "max_rel_diff": 0.0 if ok_dt else math.nan, "role": "strict", "status": "ok" if ok_dt else "DIFFERS",
                    "max_predicted_rel_diff": "", "max_residual_after_prediction": ""})
    print(f"strict run: {'every strict kind agrees to %.0e' % args.tol if not failed else 'FAILED'}")
    if args.csv_dir:
        os.makedirs(args.csv_dir, exist_ok=True)
        with open(os.path.join(args.csv_dir, "frozen_forces.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(T.rows[0].keys()))
            w.writeheader()
            for r in T.rows:
                w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})
        with open(os.path.join(args.csv_dir, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(summary[0].keys()))
            w.writeheader()
            for s in summary:
                w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in s.items()})
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
