"""The whole Fig 11 sweep per energy integrator (issue 7, item 6): prints a table and JSON.

Two series of `onion sweep` over examples/collapse.toml (peak profile, z_c = 2, to z = 0), at
M_f = 1e7 ... 1e17 solar masses every --step dex (21 masses each at the default 0.5 dex):
pure fluid (N_g = 1000) and mixed (Omega_b = 0.1, N_g = 500, N_d = 10,000), with all the
machine's cores (--jobs), simulated out to --mass M_f (8 by default, as fig11.py and the
paper's wall imply; 32 is examples/collapse.toml's). Configurations:
  explicit     the paper's scheme: eq (14), dt_cool, freezing (c_f = 1e-2)
  cvode        CVODE per zone, no dt_cool, no freezing, the wall accreting cooled gas
  arkode-imex  ARKODE IMEX over the zones, likewise
each with [boundary] cushion = 1 (cooled sheets sink through the hot zone at the wall,
docs/physics.md, "Cooling collapses and the energy integrators"); --paper adds `paper`, the explicit scheme with cushion = 0
(slow: the 1e15-1e17 runs take 0.7-12 million steps). Each sweep starts from an empty folder,
so its wall time is the figure's cost. Per run: steps, wall seconds, M_c/M_s.

--timesteps global block (the default) runs each sweep with both timestep schemes, one after
the other, with the compatible energy update for both (block timesteps need it); block
timesteps run gas only so far, so the mixed series is run with global timesteps alone.

A benchmark measures, it does not pass or fail. The machine is shared: compare ratios taken
in one invocation.
usage: bench_sweep.py --onion ONION --out DIR [--configs ...] [--series pure mixed] [--step 0.5] [--mass 8]
       [--timesteps global block]
"""
import argparse
import math
import csv
import json
import os
import shutil
import subprocess
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
p = argparse.ArgumentParser(description=__doc__)
p.add_argument("--onion", required=True)
p.add_argument("--out", required=True)
p.add_argument("--configs", nargs="+", default=["explicit", "cvode", "arkode-imex"])
p.add_argument("--paper", action="store_true", help="add the explicit scheme without the cushion")
p.add_argument("--series", nargs="+", default=["pure", "mixed"])
p.add_argument("--step", type=float, default=0.5, help="dex between masses")
p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
p.add_argument("--mass", type=float, default=8.0, help="[peak] mass: the simulated mass in M_f")
p.add_argument("--timesteps", nargs="+", default=["global", "block"], choices=["global", "block"])
args = p.parse_args()

CONFIGS = {
    "explicit": {"energy.integrator": "explicit", "energy.freezing": "on", "boundary.cushion": 1},
    "cvode": {"energy.integrator": "cvode", "energy.freezing": "off", "boundary.accrete": True,
              "boundary.cushion": 1},
    "arkode-imex": {"energy.integrator": "arkode-imex", "energy.freezing": "off", "boundary.accrete": True,
                    "boundary.cushion": 1},
    "paper": {"energy.integrator": "explicit", "energy.freezing": "on", "boundary.cushion": 0},
}
SERIES = {
    "pure": {},
    "mixed": {"cosmology.omega_b": 0.1, "initial.n_shells": 500, "dark.n_shells": 10000},
}


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return json.dumps(v)


def sweep_file(path, sets):
    lines = ["[sweep]", f"input = {json.dumps(os.path.join(root, 'examples', 'collapse.toml'))}", "",
             "[sweep.set]"]
    sets = {"peak.mass": args.mass, "output.snapshot_every": 0.25, "output.history_every": 1000, **sets}
    lines += [f'"{k}" = {toml_value(v)}' for k, v in sets.items()]
    lines += ["", "[sweep.vary]",
              f'"peak.filter_mass" = {{ log10_from = 7.0, log10_to = 17.0, step = {args.step} }}', ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


configs = args.configs + (["paper"] if args.paper and "paper" not in args.configs else [])
results = []
plan = [(config, series, timesteps) for config in configs for series in args.series
        for timesteps in args.timesteps if not (timesteps == "block" and series == "mixed")]
for config, series, timesteps in plan:
    folder = os.path.join(args.out, f"{config}-{series}-{timesteps}")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    toml = os.path.join(folder, "sweep.toml")
    scheme = ({"scheme.energy_update": "compatible", "scheme.timesteps": timesteps}
              if "block" in args.timesteps else {})
    sweep_file(toml, {**CONFIGS[config], **SERIES[series], **scheme})
    start = time.monotonic()
    subprocess.run([args.onion, "sweep", toml, "--out", os.path.join(folder, "out"), "--jobs",
                    str(args.jobs), "--quiet"], check=True)
    wall = time.monotonic() - start
    with open(os.path.join(folder, "out", "results.csv")) as f:
        rows = list(csv.DictReader(f))
    runs = [{"M_f": float(r["peak.filter_mass"]), "status": r["status"],
             "steps": int(float(r["steps"] or 0)), "wall_seconds": float(r["wall_seconds"] or 0),
             "Mc_over_Ms": float(r["M_c"]) / float(r["M_s"]) if r["status"] == "ok" else None}
            for r in rows]
    entry = {"config": config, "series": series, "timesteps": timesteps, "jobs": args.jobs,
             "wall_seconds": wall,
             "runs": runs, "failed": sum(r["status"] != "ok" for r in runs),
             "steps_total": sum(r["steps"] for r in runs)}
    results.append(entry)
    slowest = max(runs, key=lambda r: r["wall_seconds"])
    print(f"{config:12s} {series:6s} {timesteps:6s}: {len(runs)} runs in {wall:7.1f} s wall ({args.jobs} jobs), "
          f"{entry['steps_total']:10d} steps, {entry['failed']} failed; slowest M_f = {slowest['M_f']:.3g}: "
          f"{slowest['steps']} steps, {slowest['wall_seconds']:.1f} s", flush=True)

print()
print("M_c/M_s per run (columns: configuration-series; rows: log10 M_f)")
names = [f"{e['config']}-{e['series']}-{e['timesteps']}" for e in results]
print("log M_f " + " ".join(f"{n:>18s}" for n in names))
for k, run in enumerate(results[0]["runs"] if results else []):
    cells = []
    for e in results:
        r = e["runs"][k]
        cells.append(f"{r['Mc_over_Ms']:7.3f} {r['steps']:>9d}" if r["Mc_over_Ms"] is not None else f"{r['status']:>18s}")
    print(f"{math.log10(run['M_f']):7.2f} " + " ".join(f"{c:>18s}" for c in cells))
print()
print(json.dumps(results))
