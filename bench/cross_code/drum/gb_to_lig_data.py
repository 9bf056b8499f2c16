#!/usr/bin/env python3
"""LIGGGHTS data file from a grainbridge snapshots.h5 frame (bench/cross_code/README.md, "The drum").

    gb_to_lig_data.py SNAPSHOTS.h5 OUT.data [--frame 0]

Writes every particle as atom type 1 (2 types: 2 is the walls), diameter 2 r, the density from
mass / volume, position and velocity and spin of the frame, all with repr() (17 digits).
"""
import argparse
import math

import h5py


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("snapshots")
    ap.add_argument("out")
    ap.add_argument("--frame", type=int, default=0)
    o = ap.parse_args()
    with h5py.File(o.snapshots, "r") as f:
        p = f["particles/all"]
        k = o.frame
        ids = p["id/value"][k] if p["id/value"].ndim == 2 else p["id/value"][:]
        x, v, w = p["position/value"][k], p["velocity/value"][k], p["angular_velocity/value"][k]
        r = p["radius/value"][k] if p["radius/value"].ndim == 2 else p["radius/value"][:]
        m = p["mass/value"][k] if p["mass/value"].ndim == 2 else p["mass/value"][:]
    order = sorted(range(len(ids)), key=lambda i: int(ids[i]))
    lines = ["LIGGGHTS data file from a grainbridge frame (bench/cross_code/drum/gb_to_lig_data.py)", "",
             f"{len(ids)} atoms", "2 atom types", "", "-0.05 0.05 xlo xhi", "-0.05 0.05 ylo yhi",
             "-0.001 0.011 zlo zhi", "", "Atoms", ""]
    for n, i in enumerate(order):
        rho = float(m[i]) / (4.0 / 3.0 * math.pi * float(r[i]) ** 3)
        lines.append(f"{n + 1} 1 {float(2 * r[i])!r} {rho!r} {float(x[i][0])!r} {float(x[i][1])!r} {float(x[i][2])!r}")
    lines += ["", "Velocities", ""]
    for n, i in enumerate(order):
        lines.append(f"{n + 1} " + " ".join(repr(float(c)) for c in (*v[i], *w[i])))
    with open(o.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{o.out}: {len(ids)} atoms, radii {float(min(r)):.6g}-{float(max(r)):.6g} m")


if __name__ == "__main__":
    main()
