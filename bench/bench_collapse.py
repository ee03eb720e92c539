"""Whole cooling collapses per energy integrator (issue 6, item 6): prints JSON.

For each filter mass (default 1e9, 1e12, 1e14 solar masses, z_c = 2, pure fluid, N_g = 1000,
examples/collapse.toml) and each integrator, with freezing on (c_f = 1e-2), one run to z = 0:
hydro steps, the share of steps each timestep criterion bound, the energy solver's work (rate,
RHS and Jacobian evaluations), wall seconds in total and per part of the step loop, shocked
and cooled mass. Stiff integrators without freezing are run twice: with the paper's wall, for
--budget steps at most, reporting how far they got (cold gas piles up on the wall), and with
the wall accreting cold gas ([boundary] accrete) to z = 0. For the stiff runs it also estimates what individual timesteps per
shell (§2.4) would save: from the snapshots, each zone's own limit dt_i = min of eqs (19),
(20), (22) at its edges; the global step costs N / min_i dt_i zone-updates per unit time,
individual steps sum_i 1 / dt_i; the ratio of their time integrals is the saving (an upper
bound: it ignores the synchronisation a block-step scheme needs).

With --timesteps global block (the default) every run is made with both timestep schemes, one
after the other (the compatible energy update for both, which block timesteps need), and
"block_against_global" gives, per run, the ratios global / block of the zone updates and of the
wall seconds, and block's M_s and M_c over global's.

A benchmark measures, it does not pass or fail. The machine is shared: compare ratios taken
in one invocation.
usage: bench_collapse.py --onion ONION --out DIR [--masses 1e9 1e12 1e14] [--budget STEPS]
       [--integrators ...] [--timesteps global block] [--block-levels K]
"""
import argparse
import json
import os
import subprocess
import sys

import h5py
import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
p = argparse.ArgumentParser(description=__doc__)
p.add_argument("--onion", required=True)
p.add_argument("--out", required=True)
p.add_argument("--masses", nargs="+", type=float, default=[1e9, 1e12, 1e14])
p.add_argument("--budget", type=int, default=300000, help="step limit of runs without freezing")
p.add_argument("--integrators", nargs="+", default=["explicit", "cvode", "arkode-imex"])
p.add_argument("--timesteps", nargs="+", default=["global", "block"], choices=["global", "block"])
p.add_argument("--block-levels", type=int, help="[scheme] block_levels of the block runs")
args = p.parse_args()
toml = os.path.join(root, "examples", "collapse.toml")
C_DYN, C_COURANT, C_VEL, GAMMA = 0.01, 0.2, 0.05, 5.0 / 3.0


def individual_step_saving(folder):
    """Time integral of N / min dt_i over that of sum 1/dt_i, from the snapshots."""
    with h5py.File(os.path.join(folder, "run.h5"), "r") as f:
        names = sorted(f["snapshots"])
        t = np.array([f["snapshots"][n].attrs["t"] for n in names])
        glob, indiv = [], []
        for n in names:
            g = f["snapshots"][n]["gas"]
            r, v, m, u = g["r"][()], g["v"][()], g["m"][()], g["u"][()]
            dr, dv = np.diff(r), np.diff(v)
            with np.errstate(divide="ignore", invalid="ignore"):
                dyn = C_DYN * np.sqrt(np.pi**2 * r[1:] ** 3 / (4 * m[1:]))       # eq (19)
                cou = C_COURANT * dr / np.sqrt(GAMMA * (GAMMA - 1) * u)          # eq (20)
                vel = C_VEL * np.abs(dr / dv)                                    # eq (22)
            dt = np.nanmin(np.vstack([dyn, cou, vel]), axis=0)
            dt = dt[np.isfinite(dt) & (dt > 0)]
            glob.append(len(dt) / dt.min())
            indiv.append(np.sum(1.0 / dt))
    w = np.diff(t)
    return float(np.sum(w * np.array(glob)[:-1]) / np.sum(w * np.array(indiv)[:-1]))


def run(mass, integrator, freezing, budget=None, accrete=False, timesteps="global"):
    name = (f"M{mass:.0e}_{integrator}_{'freeze' if freezing else 'nofreeze'}"
            f"{'_accrete' if accrete else ''}_{timesteps}")
    folder = os.path.join(args.out, name)
    cmd = [args.onion, "run", toml, "--out", folder, "--quiet",
           "--set", f"peak.filter_mass={mass!r}", "--set", "cooling.enabled=true",
           "--set", f"energy.integrator={integrator}",
           "--set", f"energy.freezing={'on' if freezing else 'off'}", "--set", "output.snapshot_every=0.02"]
    if budget:
        cmd += ["--set", f"run.max_steps={budget}"]
    if accrete:
        cmd += ["--set", "boundary.accrete=true"]
    if "block" in args.timesteps:
        cmd += ["--set", "scheme.energy_update=compatible", "--set", f"scheme.timesteps={timesteps}"]
    if timesteps == "block" and args.block_levels is not None:
        cmd += ["--set", f"scheme.block_levels={args.block_levels}"]
    subprocess.run(cmd, check=False)
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    steps = max(s["steps"], 1)
    result = {
        "status": s["status"], "z_end": s.get("z"), "steps": s["steps"],
        "limiter_share": {k: v / steps for k, v in s["limiter_steps"].items() if v},
        "wall_seconds": s["wall_seconds"], "wall_seconds_parts": s["wall_seconds_parts"],
        "zone_updates": s.get("zone_updates"),
        "energy_error": s["energy_error"],
        "M_s_msun": s["shell_masses"]["shocked"] * s["shell_masses"]["unit_msun"],
        "M_c_msun": s["shell_masses"]["cooled"] * s["shell_masses"]["unit_msun"],
        "frozen_zones": s["frozen_zones"],
        "solver": {k: s["solver_stats"][k] for k in ("rate_evals", "rhs_evals", "jac_evals", "steps")},
    }
    if integrator != "explicit" and timesteps == "global":
        result["individual_timestep_saving"] = individual_step_saving(folder)
    print(f"{name}: {result['steps']} steps to z = {result['z_end']:.3g}, {result['wall_seconds']:.1f} s",
          file=sys.stderr)
    return name, result


results = {}
for mass in args.masses:
    for integrator in args.integrators:
        configs = [(True, None, False)]
        if integrator != "explicit":
            configs += [(False, args.budget, False), (False, None, True)]
        for freezing, budget, accrete in configs:
            for timesteps in args.timesteps:
                name, r = run(mass, integrator, freezing, budget, accrete, timesteps)
                results[name] = r
comparison = {}
for name, g in results.items():
    if not name.endswith("_global") or name[: -len("global")] + "block" not in results:
        continue
    b = results[name[: -len("global")] + "block"]
    comparison[name[: -len("_global")]] = {
        "zone_updates": g["zone_updates"] / max(b["zone_updates"], 1),
        "wall_seconds": g["wall_seconds"] / b["wall_seconds"],
        "M_s": b["M_s_msun"] / g["M_s_msun"] if g["M_s_msun"] else None,
        "M_c": b["M_c_msun"] / g["M_c_msun"] if g["M_c_msun"] else None,
        "energy_error": b["energy_error"] / g["energy_error"] if g["energy_error"] else None,
    }
print(json.dumps({"benchmark": "collapse", "description": __doc__.split("\n")[0],
                  "results": results, "block_against_global": comparison}, indent=1))
