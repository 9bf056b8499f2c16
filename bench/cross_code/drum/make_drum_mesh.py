#!/usr/bin/env python3
"""ASCII STL meshes of the cross-code drum for LIGGGHTS (bench/cross_code/README.md, "The drum").

    make_drum_mesh.py OUTDIR [--radius 0.048] [--depth 0.01] [--lifters 12] [--lifter-diameter 0.002]
                             [--mantle-segments 1440] [--lifter-segments 72] [--rows 4]

OUTDIR/mantle.stl   the mantle with the lifters, as grainbridge shapes them (dem/walls/walls.hpp):
                    the cylinder rho = R, and for each lifter k the cylinder of radius a = d_l / 2
                    whose axis lies on the mantle at the angle -pi/2 + 2 pi k / n (the first at the
                    bottom). The inner boundary of {rho < R} minus the lifter disks is a closed profile:
                    mantle arcs between the lifters and, per lifter, the arc of its circle inside the
                    drum (from the lifter axis, within arccos(a / 2R) of the inward direction). The
                    profile is extruded from z = 0 to z = depth in `rows` rows of quads (2 triangles).
OUTDIR/plate_front.stl, plate_back.stl   the end plates z = 0 and z = depth: squares of side 2 (R + 2 mm),
                    exact planes (the part outside the mantle is never reached).
The facets' chord error (sagitta) is R (1 - cos(pi / mantle_segments)) on the mantle (0.11 um at
1440) and a (1 - cos(half a lifter segment)) on a lifter (0.24 um at 72 over its ~179 deg arc),
against static contact overlaps of a few um at E = 5e6 Pa.
"""
import argparse
import math
import os


def profile(R, n_lifters, a, mantle_segments, lifter_segments):
    """Closed polyline (list of (x, y)) of the inner drum boundary, anticlockwise."""
    pts = []
    half = math.acos(a / (2.0 * R))       # lifter-circle angle (from the inward direction) at the mantle
    # the mantle angle subtended by that intersection point, seen from the drum centre
    px = R - a * math.cos(half)           # in the frame of a lifter on the +x axis
    py = a * math.sin(half)
    dphi = math.atan2(py, px)
    spacing = 2.0 * math.pi / n_lifters
    step = 2.0 * math.pi / mantle_segments
    for k in range(n_lifters):
        base = -0.5 * math.pi + spacing * k
        cx, cy = R * math.cos(base), R * math.sin(base)
        # lifter arc: from the intersection at angle base - dphi to base + dphi (anticlockwise in
        # the drum), walking the lifter circle; angle psi measured at the lifter axis
        inward = math.atan2(-cy, -cx)
        for s in range(lifter_segments + 1):
            psi = inward + half - 2.0 * half * s / lifter_segments  # from the -dphi side to the +dphi side
            pts.append((cx + a * math.cos(psi), cy + a * math.sin(psi)))
        # mantle arc to the next lifter, with vertices on the global 1440-grid between the ends
        phi0, phi1 = base + dphi, base + spacing - dphi
        m0 = math.floor(phi0 / step) + 1
        m1 = math.ceil(phi1 / step) - 1
        for m in range(m0, m1 + 1):
            pts.append((R * math.cos(m * step), R * math.sin(m * step)))
    return pts


def facet(f, a, b, c):
    ux, uy, uz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    vx, vy, vz = c[0] - a[0], c[1] - a[1], c[2] - a[2]
    nx, ny, nz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    n = math.sqrt(nx * nx + ny * ny + nz * nz)
    f.write(f" facet normal {nx / n:.9e} {ny / n:.9e} {nz / n:.9e}\n  outer loop\n")
    for p in (a, b, c):
        f.write(f"   vertex {p[0]:.12e} {p[1]:.12e} {p[2]:.12e}\n")
    f.write("  endloop\n endfacet\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outdir")
    ap.add_argument("--radius", type=float, default=0.048)
    ap.add_argument("--depth", type=float, default=0.01)
    ap.add_argument("--lifters", type=int, default=12)
    ap.add_argument("--lifter-diameter", type=float, default=0.002)
    ap.add_argument("--mantle-segments", type=int, default=1440)
    ap.add_argument("--lifter-segments", type=int, default=72)
    ap.add_argument("--rows", type=int, default=4)
    o = ap.parse_args()
    os.makedirs(o.outdir, exist_ok=True)
    pts = profile(o.radius, o.lifters, 0.5 * o.lifter_diameter, o.mantle_segments, o.lifter_segments)
    zs = [o.depth * k / o.rows for k in range(o.rows + 1)]
    n_tri = 0
    with open(os.path.join(o.outdir, "mantle.stl"), "w") as f:
        f.write("solid mantle\n")
        for k in range(len(pts)):
            p, q = pts[k], pts[(k + 1) % len(pts)]
            for r in range(o.rows):
                z0, z1 = zs[r], zs[r + 1]
                # normals point into the drum (LIGGGHTS does not need an orientation; kept consistent)
                facet(f, (p[0], p[1], z0), (q[0], q[1], z1), (q[0], q[1], z0))
                facet(f, (p[0], p[1], z0), (p[0], p[1], z1), (q[0], q[1], z1))
                n_tri += 2
        f.write("endsolid mantle\n")
    h = o.radius + 0.002
    for name, z in (("plate_front", 0.0), ("plate_back", o.depth)):
        with open(os.path.join(o.outdir, name + ".stl"), "w") as f:
            f.write(f"solid {name}\n")
            c = (0.0, 0.0, z)
            corners = [(-h, -h, z), (h, -h, z), (h, h, z), (-h, h, z)]
            for k in range(4):
                facet(f, c, corners[k], corners[(k + 1) % 4])
            f.write(f"endsolid {name}\n")
    print(f"mantle.stl: {len(pts)} profile points, {n_tri} triangles; end plates: 4 triangles each")


if __name__ == "__main__":
    main()
