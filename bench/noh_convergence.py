"""Spherical Noh (1988) with each energy update ([scheme] energy_update), over N: prints JSON.

bench/noh_adiabatic.toml (rho = 1, v = -1, u = 1e-6 on r in [0, 1], equal-mass zones, gravity
off, c_C = 0.2) to t = 0.6. The exact solution for gamma = 5/3: a shock at r = t/3 = 0.2, the
density 64 behind it and (1 + t/r)^2 in front. For each N and update: the plateau (the mean
density over 0.08 < r < 0.16, away from the wall heating at the centre and the shock's
spread), the shock radius (where the density crosses 40, halfway from the 16 in front to the 64
behind), the L1 error of the density over r < 0.4, the largest relative energy error of the
run, steps and wall seconds.

A benchmark measures, it does not pass or fail.
usage: noh_convergence.py --onion ONION --out DIR [--n 200 400 ...] [--updates paper compatible]
"""
import argparse
import glob
import json
import os
import subprocess

import h5py
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
p = argparse.ArgumentParser(description=__doc__)
p.add_argument("--onion", required=True)
p.add_argument("--out", required=True)
p.add_argument("--n", nargs="+", type=int, default=[200, 400, 800, 1600, 3200, 6400, 12800])
p.add_argument("--updates", nargs="+", default=["paper", "compatible"])
p.add_argument("--courant", type=float, default=0.2)
args = p.parse_args()
T = 0.6


def exact_density(r):
    return np.where(r < T / 3.0, 64.0, (1.0 + T / r) ** 2)


def measure(run_dir):
    last = sorted(glob.glob(os.path.join(run_dir, "snapshots", "*.h5")))[-1]
    with h5py.File(last, "r") as f:
        r_edge = f["gas/r"][:]
        rho = f["gas/rho"][:]
    r = 0.5 * (r_edge[1:] + r_edge[:-1])
    plateau = float(np.mean(rho[(r > 0.08) & (r < 0.16)]))
    k = int(np.nonzero((rho[:-1] >= 40.0) & (rho[1:] < 40.0))[0][-1])
    shock = float(r[k] + (40.0 - rho[k]) * (r[k + 1] - r[k]) / (rho[k + 1] - rho[k]))
    inner = r < 0.4
    dr = np.diff(r_edge)[inner]
    l1 = float(np.sum(np.abs(rho[inner] - exact_density(r[inner])) * dr) / np.sum(dr))
    with open(os.path.join(run_dir, "summary.json")) as f:
        s = json.load(f)
    return {"plateau": plateau, "shock": shock, "l1_density": l1,
            "energy_error": s["energy_error"], "steps": s["steps"],
            "wall_seconds": s["wall_seconds"]}


rows = []
for n in args.n:
    for update in args.updates:
        run_dir = os.path.join(args.out, f"{update}-{n}")
        subprocess.run([args.onion, "run", os.path.join(here, "noh_adiabatic.toml"), "--quiet",
                        "--out", run_dir, "--set", f"initial.n_shells={n}",
                        "--set", f"scheme.energy_update={update}",
                        "--set", f"scheme.c_courant={args.courant}",
                        "--set", "output.snapshot_every=0.6"],
                       check=True, stdout=subprocess.DEVNULL)
        row = {"n": n, "update": update, **measure(run_dir)}
        print(json.dumps(row), flush=True)
        rows.append(row)
