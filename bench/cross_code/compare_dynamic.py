#!/usr/bin/env python3
"""Dynamic micro-cases, grainbridge against LIGGGHTS 3.8 (README.md, "Dynamic micro-cases").

    compare_dynamic.py SCRATCH [--csv-dir DIR]

SCRATCH/dyn/ holds, per case, grainbridge's gb_<case>/snapshots.h5 and LIGGGHTS' <case>_atoms.dump
(run.sh). Cases: step1 (the dry frozen cluster advanced one step: forces, and the torques through
the spin change), rupture (a wet pair pulled apart through rupture), drop (a bead hitting the plane
obliquely). Prints the numbers; the exit
status is 0 (this script reports, it does not judge: the differences it shows are explained in
the README).
"""
import argparse
import csv
import json
import math
import os
import sys

import h5py
import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_frozen as C  # noqa: E402


def lig_frames(path):
    """All blocks of a dump custom: {step: dict of id-sorted arrays}."""
    with open(path) as f:
        lines = f.read().splitlines()
    out, k = {}, 0
    while k < len(lines):
        assert lines[k].startswith("ITEM: TIMESTEP")
        step = int(lines[k + 1])
        n = int(lines[k + 3])
        head = k + 4
        while not lines[head].startswith("ITEM: ATOMS"):
            head += 1
        cols = lines[head].split()[2:]
        a = np.array([list(map(float, l.split())) for l in lines[head + 1:head + 1 + n]]).reshape(n, len(cols))
        a = a[np.argsort(a[:, cols.index("id")])]
        col = {c: i for i, c in enumerate(cols)}
        out[step] = {"x": a[:, [col["x"], col["y"], col["z"]]], "v": a[:, [col["vx"], col["vy"], col["vz"]]],
                     "f": a[:, [col["fx"], col["fy"], col["fz"]]],
                     "w": a[:, [col["omegax"], col["omegay"], col["omegaz"]]]}
        k = head + 1 + n
    return out


def gb_frames(path):
    with h5py.File(path, "r") as f:
        p = f["particles/all"]
        steps = p["position/step"][:]
        return {int(s): {"x": p["position/value"][k], "v": p["velocity/value"][k], "f": p["force/value"][k],
                         "w": p["angular_velocity/value"][k]} for k, s in enumerate(steps)}


def rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    s = max(np.linalg.norm(a), np.linalg.norm(b))
    return float(np.linalg.norm(a - b) / s) if s > 0 else 0.0


def setup_rolling_torque(cfg, mass):
    """Torque on each bead of the frozen cluster from one EPSD2 increment (LIGGGHTS 3.8
    rolling_model_epsd2.h: k_r = k_t R*^2, torque on i = -min(k_r w_r dt, mu_r R* |F_n|) along w_r,
    w_r the relative spin without its normal part; the plane is at rest)."""
    m = cfg["material"]
    dt = cfg["dt"][0]
    g_eff = m["E"] / (4.0 * (2.0 - m["nu"]) * (1.0 + m["nu"]))
    y_eff = m["E"] / (2.0 * (1.0 - m["nu"] ** 2))
    beta = math.log(m["restitution"]) / math.sqrt(math.log(m["restitution"]) ** 2 + math.pi ** 2)
    P = cfg["cases"]["cluster"]["particles"]
    out = np.zeros((len(P), 3))

    def add(i, j):
        n, overlap, r_eff, _, _ = C.contact_geometry(P, i, j)
        wr = np.array(P[i]["w"]) - (np.array(P[j]["w"]) if j >= 0 else 0.0)
        wr = wr - wr.dot(n) * n
        vn = (np.array(P[i]["v"]) - (np.array(P[j]["v"]) if j >= 0 else 0.0)).dot(n)
        m_eff = mass[i] * mass[j] / (mass[i] + mass[j]) if j >= 0 else mass[i]
        a = math.sqrt(r_eff * overlap)
        gamma_n = -2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(2.0 * y_eff * a * m_eff)
        fn = 4.0 / 3.0 * y_eff * a * overlap - gamma_n * vn
        t = 8.0 * g_eff * a * r_eff * r_eff * wr * dt
        cap = m["mu_r"] * r_eff * abs(fn)
        if np.linalg.norm(t) > cap:
            t *= cap / np.linalg.norm(t)
        out[i] -= t
        if j >= 0:
            out[j] += t

    for i, j in cfg["cases"]["cluster"]["pairs"]:
        add(i, j)
    for k, p in enumerate(P):
        if p["wall"]:
            add(k, -1)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scratch")
    ap.add_argument("--csv-dir", default=None)
    args = ap.parse_args()
    S = args.scratch
    D = os.path.join(S, "dyn")
    cfg = json.load(open(os.path.join(S, "config.json")))
    dt1 = cfg["dt"][0]
    rows = []

    # ---- step 1 of the dry cluster: per-atom forces (LIGGGHTS' pair/gran/local re-evaluates the
    # damping with end-of-step velocities, the per-atom f is the force the step used). Neither code
    # advances a spring at t = 0, so step 1 holds exactly one increment in both. The spin change
    # over the step (omega(1) - omega(0)) / dt tests the torques, the EPSD2 rolling spring included.
    G1 = gb_frames(os.path.join(D, "gb_step1", "snapshots.h5"))
    L1 = lig_frames(os.path.join(D, "step1_atoms.dump"))
    g, l = G1[1], L1[1]
    raw = [rel(g["f"][i], l["f"][i]) for i in range(len(g["f"]))]
    with h5py.File(os.path.join(D, "gb_step1", "snapshots.h5"), "r") as f:
        mass, radius = f["particles/all/mass/value"][0], f["particles/all/radius/value"][0]
    inertia = 0.4 * mass * radius * radius
    tq_g = inertia[:, None] * (g["w"] - G1[0]["w"]) / dt1  # mean torque over the step, (T(0) + T(1)) / 2
    tq_l = inertia[:, None] * (l["w"] - L1[0]["w"]) / dt1
    spin = [rel(tq_g[i], tq_l[i]) for i in range(len(tq_g))]
    # LIGGGHTS' setup evaluation computes the EPSD2 torque with one increment k_r w_r dt (no
    # shearupdate test in rolling_model_epsd2.h) without keeping it, so its T(0) holds one rolling
    # increment and grainbridge's none; T(1) is one increment in both. Predicted difference of the
    # mean torque: half of LIGGGHTS' setup rolling torque.
    half_setup = 0.5 * setup_rolling_torque(cfg, mass)
    res = [rel(tq_g[i] + half_setup[i], tq_l[i]) for i in range(len(tq_g))]
    walls = [p["wall"] for p in cfg["cases"]["cluster"]["particles"]]
    res_pairs = max(r for r, w in zip(res, walls) if not w)
    res_walls = max(r for r, w in zip(res, walls) if w)
    print("== step1: dry cluster after one step (dt = %.0e s)" % dt1)
    print("  positions after the step: max |dx| = %.2e m" % np.abs(g["x"] - l["x"]).max())
    print("  per-atom total force: max rel diff %.3e" % max(raw))
    print("  mean torque over the step, I (omega(1) - omega(0)) / dt: max rel diff %.3e" % max(spin))
    print("    after LIGGGHTS' setup rolling increment (half of it, Python): %.3e on beads in pair contacts only, "
          "%.3e on the wall beads" % (res_pairs, res_walls))
    rows += [{"case": "step1", "quantity": "per_atom_force_rel_diff_max", "grainbridge": "", "liggghts": "",
              "rel_diff": max(raw)},
             {"case": "step1", "quantity": "mean_torque_rel_diff_max", "grainbridge": "", "liggghts": "",
              "rel_diff": max(spin)},
             {"case": "step1", "quantity": "mean_torque_after_setup_rolling_increment_pair_beads", "grainbridge": "",
              "liggghts": "", "rel_diff": res_pairs},
             {"case": "step1", "quantity": "mean_torque_after_setup_rolling_increment_wall_beads", "grainbridge": "",
              "liggghts": "", "rel_diff": res_walls}]

    # ---- rupture
    G, L = gb_frames(os.path.join(D, "gb_rupture", "snapshots.h5")), lig_frames(os.path.join(D, "rupture_atoms.dump"))
    steps = sorted(set(G) & set(L))
    print("\n== rupture: equal 1 mm beads, wet (preset liggghts_easo), pulled apart at 0.25 m/s")
    print(f"{'step':>6} {'gap um gb':>10} {'gap um lig':>10} {'F_z gb':>13} {'F_z lig':>13} {'rel diff':>9}")

    def gap(fr):
        return np.linalg.norm(fr["x"][1] - fr["x"][0]) - 2e-3

    last = {"gb": None, "lig": None}
    first_zero = {"gb": None, "lig": None}
    worst_bridge = 0.0
    for s in steps:
        fg, fl = G[s]["f"][0][2], L[s]["f"][0][2]
        d = rel([fg], [fl])
        for name, fr, fz in (("gb", G[s], fg), ("lig", L[s], fl)):
            if fz != 0.0:
                last[name] = (s, gap(fr))
            elif first_zero[name] is None and s > 0:
                first_zero[name] = (s, gap(fr))
        if fg != 0.0 and fl != 0.0 and s > 0:
            worst_bridge = max(worst_bridge, d)
        if s % 100 == 0 or (fg == 0.0) != (fl == 0.0):
            print(f"{s:6d} {gap(G[s]) * 1e6:10.4f} {gap(L[s]) * 1e6:10.4f} {fg:13.6e} {fl:13.6e} {d:9.2e}")
    sl = steps[-1]
    print(f"  max rel diff of the bridge force while both hold it: {worst_bridge:.3e}")
    print(f"  last frame with a force: grainbridge step {last['gb'][0]} gap {last['gb'][1] * 1e6:.4f} um, "
          f"LIGGGHTS step {last['lig'][0]} gap {last['lig'][1] * 1e6:.4f} um")
    print(f"  first frame without:     grainbridge {first_zero['gb']}, LIGGGHTS {first_zero['lig']}")
    vg, vl = G[sl]["v"][1][2] - G[sl]["v"][0][2], L[sl]["v"][1][2] - L[sl]["v"][0][2]
    print(f"  final separation speed: grainbridge {vg:.9f} m/s, LIGGGHTS {vl:.9f} m/s, rel diff {rel([vg], [vl]):.3e}")
    rows += [{"case": "rupture", "quantity": "bridge_force_rel_diff_max", "grainbridge": "", "liggghts": "",
              "rel_diff": worst_bridge},
             {"case": "rupture", "quantity": "last_gap_with_force_m", "grainbridge": last["gb"][1],
              "liggghts": last["lig"][1], "rel_diff": rel([last["gb"][1]], [last["lig"][1]])},
             {"case": "rupture", "quantity": "final_separation_speed_m_per_s", "grainbridge": vg, "liggghts": vl,
              "rel_diff": rel([vg], [vl])}]

    # ---- drop
    G, L = gb_frames(os.path.join(D, "gb_drop", "snapshots.h5")), lig_frames(os.path.join(D, "drop_atoms.dump"))
    steps = sorted(set(G) & set(L))
    s0, s1 = steps[0], steps[-1]
    print("\n== drop: 1 mm bead on the plane z = 0, v = (0.3, 0, -0.5) m/s, omega_y = 50 rad/s, dry")
    worst = 0.0
    for s in steps:
        if np.linalg.norm(L[s]["f"][0]) > 0:
            worst = max(worst, rel(G[s]["f"][0], L[s]["f"][0]))
    for q, k in (("vz", ("v", 2)), ("vx", ("v", 0)), ("omega_y", ("w", 1))):
        a, b = G[s1][k[0]][0][k[1]], L[s1][k[0]][0][k[1]]
        print(f"  final {q:8s} grainbridge {a: .9e}  LIGGGHTS {b: .9e}  rel diff {rel([a], [b]):.3e}")
        rows.append({"case": "drop", "quantity": f"final_{q}", "grainbridge": a, "liggghts": b, "rel_diff": rel([a], [b])})
    eg = -G[s1]["v"][0][2] / G[s0]["v"][0][2]
    el = -L[s1]["v"][0][2] / L[s0]["v"][0][2]
    print(f"  rebound ratio -vz_out/vz_in: grainbridge {eg:.9f}, LIGGGHTS {el:.9f} (restitution set: 0.9)")
    print(f"  max rel diff of the wall force over the contact (frames every 10 steps): {worst:.3e}")
    rows += [{"case": "drop", "quantity": "rebound_ratio", "grainbridge": eg, "liggghts": el, "rel_diff": rel([eg], [el])},
             {"case": "drop", "quantity": "wall_force_rel_diff_max", "grainbridge": "", "liggghts": "", "rel_diff": worst}]

    if args.csv_dir:
        os.makedirs(args.csv_dir, exist_ok=True)
        with open(os.path.join(args.csv_dir, "dynamic.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            for r in rows:
                w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})
    return 0


if __name__ == "__main__":
    sys.exit(main())
