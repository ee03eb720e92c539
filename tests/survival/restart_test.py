"""Checkpoint and restart: a run killed with SIGKILL at a random moment and continued with
`onion run --restart DIR` (killed and restarted several times) ends with snapshots, history
and summary.json bit-identical, apart from wall-clock fields, to the same run left alone.

Cases: gas only (the pulsating polytrope, with each [scheme] energy_update, and on block
timesteps), a cooling collapse on block timesteps (arkode-imex, accretion, the cushion), mixed gas and dark matter (the §3.4 top hat), and
a cooling collapse (examples/collapse.toml at N_g = 200) with each energy integrator (and the
explicit one in a Lambda-CDM background, whose checkpoint carries the virial sphere at z_c), whose
checkpoints carry the integrator's state, the shell events and the zones removed at the wall:
frozen (freezing on) for explicit and arkode-imex, absorbed by the wall ([boundary] accrete,
freezing off) for cvode; with explicit and cvode cooled zones also sink through the hot
cushion at the wall ([boundary] cushion = 1), which reorders the zones (7 and 2 of them).
usage: restart_test.py --onion ONION --out DIR
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "..", "..")
sys.path.insert(0, os.path.join(here, "..", "determinism"))
from check import compare_runs  # noqa: E402

p = argparse.ArgumentParser()
p.add_argument("--onion", required=True)
p.add_argument("--out", required=True)
p.add_argument("--kills", type=int, default=3)
p.add_argument("--case", nargs="*", help="only these cases (default: all)")
args = p.parse_args()

# Frequent snapshots make each run take seconds, so the kills land mid-run and often mid-write.
cases = {
    "gas": (os.path.join(root, "examples", "polytrope.toml"),
            ["run.t_end=20", "output.snapshot_every=0.05", "output.checkpoint_every_steps=3000"]),
    # v at t^n and the predictor's scratch: nothing of [scheme] energy_update = "compatible"
    # outlives a step but the State (for the dark shells too: to past the collapse at t = 37).
    "gas-compatible": (os.path.join(root, "examples", "polytrope.toml"),
                       ["run.t_end=20", "output.snapshot_every=0.05",
                        "output.checkpoint_every_steps=3000", "scheme.energy_update=compatible"]),
    # Block timesteps: nothing of a block outlives it but the State; kills land inside blocks.
    "gas-block": (os.path.join(root, "examples", "polytrope.toml"),
                  ["run.t_end=20", "output.snapshot_every=0.05", "output.checkpoint_every_steps=100",
                   "scheme.energy_update=compatible", "scheme.timesteps=block"]),
    "mixed": (os.path.join(root, "validation", "dark", "discreteness.toml"),
              ["output.snapshot_every=0.1", "output.checkpoint_every_steps=1000"]),
    "mixed-compatible": (os.path.join(root, "validation", "dark", "discreteness.toml"),
                         ["run.t_end=45", "output.snapshot_every=0.1",
                          "output.checkpoint_every_steps=1000", "scheme.energy_update=compatible"]),
    # Dark shells on block timesteps: the order of shells and its bookings live within a block.
    "mixed-block": (os.path.join(root, "validation", "dark", "discreteness.toml"),
                    ["run.t_end=45", "output.snapshot_every=0.1", "output.checkpoint_every_steps=20",
                     "scheme.energy_update=compatible", "scheme.timesteps=block"]),
}
wall = {"explicit": ["energy.freezing=on", "boundary.cushion=1"],
        "cvode": ["energy.freezing=off", "boundary.accrete=true", "boundary.cushion=1"],
        "arkode-imex": ["energy.freezing=on"]}
for integrator, every in (("explicit", 20000), ("cvode", 5000), ("arkode-imex", 5000)):
    cases[f"cooling-{integrator}"] = (
        os.path.join(root, "examples", "collapse.toml"),
        ["initial.n_shells=200", "cooling.enabled=true", f"energy.integrator={integrator}", *wall[integrator],
         "output.snapshot_every=0.01", f"output.checkpoint_every_steps={every}"])
# A Lambda-CDM background (issue 23): its clock, and the virial sphere at z_c in the checkpoint.
cases["cooling-lcdm"] = (
    os.path.join(root, "examples", "collapse.toml"),
    ["initial.n_shells=200", "cooling.enabled=true", "energy.integrator=explicit", *wall["explicit"],
     "cosmology.model=lcdm", "output.snapshot_every=0.01", "output.checkpoint_every_steps=20000"])
# Block timesteps with cooling: the integrator's kept step sizes, the events of zones ending
# their steps within blocks, zones reordered and absorbed at the wall at blocks' ends.
cases["cooling-block"] = (
    os.path.join(root, "examples", "collapse.toml"),
    ["initial.n_shells=200", "cooling.enabled=true", "energy.integrator=arkode-imex",
     "energy.freezing=off", "boundary.accrete=true", "boundary.cushion=1",
     "scheme.energy_update=compatible", "scheme.timesteps=block", "output.snapshot_every=0.01",
     "output.checkpoint_every_steps=20"])
rng = random.Random(2026)


def kill_and_restart(toml, overrides, broken, duration):
    """Runs into `broken`, killed args.kills times at random moments and restarted from its
    checkpoint each time (from scratch if none was written); returns how many kills landed."""
    cmd = [args.onion, "run", toml, "--out", broken, "--quiet", *overrides]
    kills = 0
    for attempt in range(args.kills + 1):
        proc = subprocess.Popen(cmd)
        if attempt < args.kills:
            time.sleep(rng.uniform(0.15, 0.45) * duration)
            if proc.poll() is None:
                proc.send_signal(signal.SIGKILL)
                kills += 1
        proc.wait()
        if proc.returncode == 0:
            return kills
        if not os.path.exists(os.path.join(broken, "checkpoint.h5")):
            cmd = [args.onion, "run", toml, "--out", broken, "--quiet", *overrides]
        else:
            cmd = [args.onion, "run", "--restart", broken, "--quiet"]
    raise RuntimeError(f"{broken}: the run did not finish after {args.kills} restarts")


failed = 0
for name, (toml, sets) in cases.items():
    if args.case and name not in args.case:
        continue
    overrides = [x for s in sets for x in ("--set", s)]
    whole = os.path.join(args.out, name, "whole")
    broken = os.path.join(args.out, name, "killed")
    for d in (whole, broken):
        shutil.rmtree(d, ignore_errors=True)
    start = time.time()
    subprocess.run([args.onion, "run", toml, "--out", whole, "--quiet", *overrides], check=True)
    duration = time.time() - start

    # The first run's wall time only estimates the next ones' on a loaded machine: a run that ends
    # before its first kill is started over with the kills earlier, not counted as survived.
    scale = 1.0
    for _ in range(5):
        shutil.rmtree(broken, ignore_errors=True)
        kills = kill_and_restart(toml, overrides, broken, duration * scale)
        if kills:
            break
        scale /= 2
    differences = compare_runs(whole, broken)
    verdict = "bit-identical" if not differences else f"{len(differences)} differences"
    print(f"{name}: {kills} kills and restarts -> {verdict}")
    for d in differences[:20]:
        print("   differs:", d)
    if differences or kills == 0:
        failed += 1
        if kills == 0:
            print(f"   the run finished before it could be killed ({duration:.2f} s)")
sys.exit(1 if failed else 0)
