#!/usr/bin/env python3
"""Writes the frozen-configuration cases for the grainbridge / LIGGGHTS 3.8 force comparison.

    gen_cases.py OUTDIR

OUTDIR/config.json        particles, material, liquid and which variant uses what
OUTDIR/gb/<variant>_dt<k>.toml   grainbridge scenes (k = 1, 2: two time steps; the t = 0 forces must
                                 not depend on dt, since the t = 0 evaluation advances no spring)
OUTDIR/lig/<case>.data, OUTDIR/lig/<variant>.in   LIGGGHTS data files and input scripts

Cases (particle sets):
  cluster  a tree of touching beads (overlaps 0.1-2 % of the smaller radius, random relative
           normal/tangential velocities and spins) plus isolated beads on the plane z = 0
  gap      isolated pairs at positive gaps (bridged in the wet variants), LIGGGHTS in two stages
Variants: dry, wet (gamma = 0.073, 2 % liquid, no viscosity), visc (wet + 1 mPa s),
wet_exact_share (informational: bridge_share = easo's exact equal-sphere split, i.e. the share rule
instead of the preset's geometric rule), wet_wall (the plane carries bridges in both codes),
gap_wet, gap_visc. The preset scenes leave [[walls]] bridges unset (the preset makes it false),
except wet_wall, which sets it true.
OUTDIR/dyn/<case>.{toml,data,in}: the dynamic micro-cases (step1, rupture, drop) for compare_dynamic.py.
Every number is written with repr() (17 significant digits), so both codes read the same doubles.
"""
import json
import math
import os
import sys

import numpy as np

E = 1.0e7          # Pa, as cases/drum_quick_*.toml
NU = 0.25
RHO = 2460.0
E_REST = 0.9
MU_PP = 0.5        # particle-particle sliding friction
MU_PW = 0.2        # particle-wall (walls_material of the quick drums)
MU_R = 0.001       # rolling friction (epsd2): torques only, no force is compared
GAMMA = 0.073
VOLFRAC = 0.02
VISC = 1.0e-3
LAMBDA_MIN = 1.0e-3
MAX_SEP_RATIO = 1.25   # easo cut-off (dist < (ratio-1)(ri+rj)); above every D_rupt here
EASO_EQUAL_SHARE = 0.5 * (1.0 - math.sqrt(0.75))  # 0.0669872981..., easo's split for equal spheres
DT1 = 1.0e-8       # grainbridge steps: the t = 0 forces of the DT1 and DT2 runs must be bitwise equal
DT2 = 2.0e-8


def r(x):
    return repr(float(x))


def unit(v):
    return v / np.linalg.norm(v)


def make_cluster(rng):
    """Tree of 24 beads: each new bead touches one existing bead and keeps >= 0.3 mm from the rest."""
    beads = []
    # every third bead has exactly 1 mm (equal-radius pairs), the rest uniform 0.95-1.05 mm
    def radius(k):
        return 1.0e-3 if k % 3 == 0 else float(rng.uniform(0.95e-3, 1.05e-3))
    beads.append({"x": np.array([0.0, 0.0, 0.012]), "r": 1.0e-3})
    pairs = []
    while len(beads) < 24:
        k = len(beads)
        rk = radius(k)
        parent = int(rng.integers(0, k))
        p = beads[parent]
        if k % 3 == 0 and p["r"] != 1.0e-3:
            # make equal-radius pairs likely: attach exact-1 mm beads to exact-1 mm parents
            cands = [i for i, b in enumerate(beads) if b["r"] == 1.0e-3]
            parent = int(rng.choice(cands))
            p = beads[parent]
        ratio = float(np.exp(rng.uniform(np.log(0.001), np.log(0.02))))
        overlap = ratio * min(rk, p["r"])
        n = unit(rng.normal(size=3))
        x = p["x"] + n * (p["r"] + rk - overlap)
        ok = x[2] - rk > 0.003
        for i, b in enumerate(beads):
            if i == parent:
                continue
            if np.linalg.norm(x - b["x"]) - b["r"] - rk < 0.3e-3:
                ok = False
                break
        if not ok:
            continue
        beads.append({"x": x, "r": rk})
        pairs.append((parent, k))
    for b in beads:
        b["v"] = rng.normal(scale=0.05, size=3)
        b["w"] = rng.normal(scale=60.0, size=3)
    # wall beads: isolated, on the plane z = 0, overlaps 0.1-2 %, sliding and spinning
    for k, (ratio, vz) in enumerate([(0.001, -0.05), (0.005, 0.03), (0.02, -0.02)]):
        rk = [1.0e-3, 0.97e-3, 1.04e-3][k]
        x = np.array([0.02 + 0.005 * k, -0.02, rk * (1.0 - ratio)])
        v = np.array([rng.normal(scale=0.05), rng.normal(scale=0.05), vz])
        beads.append({"x": x, "r": rk, "v": v, "w": rng.normal(scale=60.0, size=3), "wall": True})
    return beads, pairs


def make_gap():
    """Isolated pairs along random directions at gaps 2-150 um; first stage: touching at rest."""
    rng = np.random.default_rng(7)
    beads, pairs = [], []
    gaps = [2e-6, 10e-6, 40e-6, 100e-6, 150e-6, 30e-6]
    radii = [(1e-3, 1e-3), (1e-3, 1e-3), (1e-3, 1e-3), (1.03e-3, 0.96e-3), (0.98e-3, 1.02e-3), (1.05e-3, 0.95e-3)]
    for k, (s, (ra, rb)) in enumerate(zip(gaps, radii)):
        xa = np.array([-0.02 + 0.006 * k, 0.02, 0.02])
        n = unit(rng.normal(size=3))
        xb = xa + n * (ra + rb + s)
        stage1 = xa + n * (ra + rb - 1e-6)  # touching by 1 um in the first LIGGGHTS stage
        a = {"x": xa, "r": ra, "v": rng.normal(scale=0.05, size=3), "w": rng.normal(scale=60.0, size=3)}
        b = {"x": xb, "x_stage1": stage1, "r": rb, "v": rng.normal(scale=0.05, size=3),
             "w": rng.normal(scale=60.0, size=3)}
        beads += [a, b]
        pairs.append((2 * k, 2 * k + 1))
    return beads, pairs


VARIANTS = {
    # name: (case, liquid dict or None)
    "dry": ("cluster", None),
    "wet": ("cluster", {"viscosity": 0.0}),
    "visc": ("cluster", {"viscosity": VISC}),
    "wet_exact_share": ("cluster", {"viscosity": 0.0, "bridge_share": EASO_EQUAL_SHARE}),
    "wet_wall": ("cluster", {"viscosity": 0.0, "wall_bridges": True}),
    "gap_wet": ("gap", {"viscosity": 0.0, "film": True}),
    "gap_visc": ("gap", {"viscosity": VISC, "film": True}),
    "hooke": ("cluster", None),
}
# Variants on Hooke's linear spring (LIGGGHTS model hooke; grainbridge [contact] normal = "hooke"),
# its stiffness chosen per contact from this impact speed in both codes.
HOOKE = {"hooke"}
CHAR_VEL = 0.5  # m/s


def gb_scene(variant, beads, liquid, dt, walls):
    out = [f'name = "{variant}"', "", "[material]", f"youngs_modulus = {r(E)}", f"poisson_ratio = {r(NU)}",
           f"density = {r(RHO)}", f"restitution = {r(E_REST)}", f"sliding_friction = {r(MU_PP)}",
           f"rolling_friction = {r(MU_R)}", 'rolling_model = "epsd2"', "",
           "[walls_material]", f"youngs_modulus = {r(E)}", f"poisson_ratio = {r(NU)}",
           f"density = {r(RHO)}", f"restitution = {r(E_REST)}", f"sliding_friction = {r(MU_PW)}",
           f"rolling_friction = {r(MU_R)}", 'rolling_model = "epsd2"', ""]
    for b in beads:
        out += ["[[particles.list]]", f"position = [{', '.join(r(c) for c in b['x'])}]",
                f"velocity = [{', '.join(r(c) for c in b['v'])}]",
                f"angular_velocity = [{', '.join(r(c) for c in b['w'])}]", f"radius = {r(b['r'])}", ""]
    if liquid is not None:
        out += ["[liquid]", 'preset = "liggghts_easo"', f"surface_tension = {r(GAMMA)}", "contact_angle_deg = 0.0",
                f"volume_fraction = {r(VOLFRAC)}", f"viscosity = {r(liquid['viscosity'])}",
                f"min_separation_ratio = {r(LAMBDA_MIN)}"]
        if "bridge_share" in liquid:
            # beside the preset, bridge_share switches back to the share rule (the diagnostic)
            out.append(f"bridge_share = {r(liquid['bridge_share'])}")
        if liquid.get("film"):
            # easo needs a history to bridge a separated pair (born on contact); grainbridge
            # forms the same bridge (constants depend on the radii only) at t = 0 when the
            # birth distance reaches the gap.
            out.append("film_thickness_ratio = 0.08")
        out.append("")
    if variant in HOOKE:
        out += ["[contact]", 'normal = "hooke"', f"characteristic_velocity = {r(CHAR_VEL)}", ""]
    if walls:
        out += ["[[walls]]", 'type = "plane"', "point = [0.0, 0.0, 0.0]", "normal = [0.0, 0.0, 1.0]"]
        # the preset makes bridges default to false (as a wall/gran wall without cohesion): the
        # dry-plane wet variants rely on that default; wet_wall asks for the bridges
        if (liquid or {}).get("wall_bridges"):
            out.append("bridges = true")
        out.append("")
    out += ["[time]", f"step = {r(dt)}", "settle = 0.0", f"duration = {r(dt)}", "",
            "[output]", f"snapshot_interval = {r(dt)}", "vtk = false", "checkpoint_interval = 1.0", ""]
    return "\n".join(out)


def lig_data(beads, key="x"):
    out = ["LIGGGHTS data file written by bench/cross_code/gen_cases.py", "", f"{len(beads)} atoms", "2 atom types", "",
           "-0.05 0.05 xlo xhi", "-0.05 0.05 ylo yhi", "-0.01 0.05 zlo zhi", "", "Atoms", ""]
    for i, b in enumerate(beads):
        x = b.get(key, b["x"])
        out.append(f"{i + 1} 1 {r(2.0 * b['r'])} {r(RHO)} {' '.join(r(c) for c in x)}")
    out += ["", "Velocities", ""]
    for i, b in enumerate(beads):
        # the gap case's first stage keeps the final velocities and spins: without an integrator
        # nothing moves, and LIGGGHTS' set command has no omega keyword
        out.append(f"{i + 1} {' '.join(r(c) for c in b['v'])} {' '.join(r(c) for c in b['w'])}")
    return "\n".join(out) + "\n"


def lig_input(variant, case, liquid, beads):
    wet = liquid is not None
    model = "hooke" if variant in HOOKE else "hertz"
    fmt13 = " ".join(["%.17g"] * 13)
    cols = " ".join(f"c_cpl[{k}]" for k in range(1, 14))
    s = ["# LIGGGHTS 3.8 input written by bench/cross_code/gen_cases.py", "units si", "atom_style granular",
         "atom_modify map array", "boundary f f f", "newton off", "communicate single vel yes",
         f"read_data {case}{'_stage1' if case == 'gap' else ''}.data", "neighbor 0.0005 bin", "neigh_modify delay 0",
         f"fix m1 all property/global youngsModulus peratomtype {r(E)} {r(E)}",
         f"fix m2 all property/global poissonsRatio peratomtype {r(NU)} {r(NU)}",
         f"fix m3 all property/global coefficientRestitution peratomtypepair 2 {r(E_REST)} {r(E_REST)} {r(E_REST)} {r(E_REST)}",
         f"fix m4 all property/global coefficientFriction peratomtypepair 2 {r(MU_PP)} {r(MU_PW)} {r(MU_PW)} {r(MU_PW)}",
         f"fix m5 all property/global coefficientRollingFriction peratomtypepair 2 {r(MU_R)} {r(MU_R)} {r(MU_R)} {r(MU_R)}"]
    if wet:
        s += [f"fix m6 all property/global surfaceTension scalar {r(GAMMA)}",
              "fix m7 all property/global contactAngle peratomtype 0.0 0.0",
              f"fix m8 all property/global surfaceLiquidContentInitial scalar {r(VOLFRAC)}",
              f"fix m9 all property/global fluidViscosity scalar {r(liquid['viscosity'])}",
              f"fix m10 all property/global minSeparationDistanceRatio scalar {r(LAMBDA_MIN)}",
              f"fix m11 all property/global maxSeparationDistanceRatio scalar {r(MAX_SEP_RATIO)}",
              "pair_style gran model hertz tangential history cohesion easo/capillary/viscous rolling_friction epsd2"]
    else:
        if model == "hooke":
            s += [f"fix m12 all property/global characteristicVelocity scalar {r(CHAR_VEL)}"]
        s += [f"pair_style gran model {model} tangential history rolling_friction epsd2"]
    s += ["pair_coeff * *", f"timestep {r(DT1)}"]
    if case == "cluster":
        # dry plane (no cohesion model in the wall model): grainbridge's preset default, no bridges;
        # wet_wall names easo in the wall model too: grainbridge [[walls]] bridges = true
        coh = "cohesion easo/capillary/viscous " if wet and liquid.get("wall_bridges") else ""
        s += [f"fix wall all wall/gran model {model} tangential history {coh}rolling_friction epsd2 primitive type 2 zplane 0.0"]
    if case == "gap":
        # stage 1: every pair touches for one step (no integrator: nothing moves), so easo's
        # contflag = 1; then the stage-2 positions are set (velocities and spins are already final).
        s += ["run 1"]
        for i, b in enumerate(beads):
            s.append(f"set atom {i + 1} x {r(b['x'][0])} y {r(b['x'][1])} z {r(b['x'][2])}")
    s += ["fix integr all nve/sphere"]
    if case == "cluster":
        # pair/gran/local lists touching pairs only (count_pairs: r < ri + rj); the gap case is
        # compared through the per-atom forces of its isolated pairs
        s += ["compute cpl all pair/gran/local id force force_normal force_tangential delta",
              f"dump dl all local 1 {variant}_pairs.dump {cols}",
              f'dump_modify dl format "{fmt13}"']
    s += [f"dump da all custom 1 {variant}_atoms.dump id x y z vx vy vz fx fy fz omegax omegay omegaz radius mass",
          f'dump_modify da format "%d {" ".join(["%.17g"] * 14)}"',
          "run 0", ""]
    return "\n".join(s)


DT_DYN = 1.0e-6      # dynamic micro-cases: ~300 steps per Hertz contact at E = 1e7 Pa
DYN_STEPS = {"rupture": 1600, "drop": 700, "step1": 1}
DYN_EVERY = {"rupture": 10, "drop": 10, "step1": 1}


def dynamic_cases():
    """Micro-cases run for many steps in both codes (compare_dynamic.py).
    rupture: two equal 1 mm beads touching (overlap 0.5 um) pulled apart at 0.25 m/s, wet;
    drop: a 1 mm bead hitting the plane z = 0 obliquely (vz = -0.5, vx = 0.3 m/s, spin), dry;
    step1: the frozen dry cluster advanced by one step at dt = DT1."""
    rup = [{"x": np.array([0.0, 0.0, 0.01]), "r": 1e-3, "v": np.array([0.0, 0.0, -0.125]), "w": np.zeros(3)},
           {"x": np.array([0.0, 0.0, 0.01 + 2e-3 - 0.5e-6]), "r": 1e-3, "v": np.array([0.0, 0.0, 0.125]),
            "w": np.zeros(3)}]
    drop = [{"x": np.array([0.0, 0.0, 1e-3 + 20e-6]), "r": 1e-3, "v": np.array([0.3, 0.0, -0.5]),
             "w": np.array([0.0, 50.0, 0.0])}]
    return {"rupture": (rup, {"viscosity": 0.0}, False), "drop": (drop, None, True)}


def write_dynamic(out, cluster):
    d = os.path.join(out, "dyn")
    os.makedirs(d, exist_ok=True)
    cases = dynamic_cases()
    cases["step1"] = (cluster, None, True)
    for name, (beads, liquid, walls) in cases.items():
        dt = DT1 if name == "step1" else DT_DYN
        n, every = DYN_STEPS[name], DYN_EVERY[name]
        toml = gb_scene(name, beads, liquid, dt, walls)
        toml = toml.replace(f"duration = {r(dt)}", f"duration = {r(n * dt)}")
        toml = toml.replace(f"snapshot_interval = {r(dt)}", f"snapshot_interval = {r(every * dt)}")
        with open(os.path.join(d, f"{name}.toml"), "w") as f:
            f.write(toml)
        with open(os.path.join(d, f"{name}.data"), "w") as f:
            f.write(lig_data(beads))
        case = name
        s = lig_input(name, case, liquid, beads).splitlines()
        s = [l for l in s if not l.startswith(("compute cpl", "dump dl", "dump_modify dl"))]
        s = [l.replace(f"read_data {case}.data", f"read_data {name}.data") for l in s]
        s = [l.replace(f"timestep {r(DT1)}", f"timestep {r(dt)}") for l in s]
        s = [l.replace("dump da all custom 1", f"dump da all custom {every}") for l in s]
        if not walls:
            s = [l for l in s if not l.startswith("fix wall")]
        elif not any(l.startswith("fix wall") for l in s):
            s.insert(s.index("fix integr all nve/sphere"),
                     "fix wall all wall/gran model hertz tangential history rolling_friction epsd2 primitive type 2 zplane 0.0")
        s = [f"run {n}" if l == "run 0" else l for l in s]
        with open(os.path.join(d, f"{name}.in"), "w") as f:
            f.write("\n".join(s) + "\n")


def main():
    out = sys.argv[1]
    os.makedirs(os.path.join(out, "gb"), exist_ok=True)
    os.makedirs(os.path.join(out, "lig"), exist_ok=True)
    rng = np.random.default_rng(20261218)
    cluster, cluster_pairs = make_cluster(rng)
    gap, gap_pairs = make_gap()
    cases = {"cluster": (cluster, cluster_pairs), "gap": (gap, gap_pairs)}
    with open(os.path.join(out, "lig", "cluster.data"), "w") as f:
        f.write(lig_data(cluster))
    with open(os.path.join(out, "lig", "gap_stage1.data"), "w") as f:
        f.write(lig_data(gap, key="x_stage1"))
    for variant, (case, liquid) in VARIANTS.items():
        beads = cases[case][0]
        for k, dt in ((1, DT1), (2, DT2)):
            with open(os.path.join(out, "gb", f"{variant}_dt{k}.toml"), "w") as f:
                f.write(gb_scene(variant, beads, liquid, dt, walls=(case == "cluster")))
        if variant == "wet_exact_share":
            continue  # the LIGGGHTS side is the wet run
        with open(os.path.join(out, "lig", f"{variant}.in"), "w") as f:
            f.write(lig_input(variant, case, liquid, beads))
    write_dynamic(out, cluster)
    cfg = {
        "material": {"E": E, "nu": NU, "rho": RHO, "restitution": E_REST, "mu_pp": MU_PP, "mu_pw": MU_PW, "mu_r": MU_R},
        "liquid": {"gamma": GAMMA, "volume_fraction": VOLFRAC, "viscosity": VISC, "lambda_min": LAMBDA_MIN,
                   "easo_equal_share": EASO_EQUAL_SHARE, "max_sep_ratio": MAX_SEP_RATIO},
        "dt": [DT1, DT2],
        "dynamic": {"dt": DT_DYN, "steps": DYN_STEPS, "every": DYN_EVERY},
        "hooke_characteristic_velocity": CHAR_VEL,
        "variants": {k: {"case": v[0], "liquid": v[1]} for k, v in VARIANTS.items()},
        "cases": {name: {"pairs": [list(p) for p in pairs],
                         "particles": [{"x": list(map(float, b["x"])), "v": list(map(float, b["v"])),
                                        "w": list(map(float, b["w"])), "r": b["r"], "wall": bool(b.get("wall", False))}
                                       for b in beads]}
                  for name, (beads, pairs) in cases.items()},
    }
    with open(os.path.join(out, "config.json"), "w") as f:
        json.dump(cfg, f, indent=1)


if __name__ == "__main__":
    main()
