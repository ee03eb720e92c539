"""Outputs that survive: a run killed with SIGKILL at random moments, most of them in the
middle of writing a snapshot, leaves a run.h5 that h5py opens, in which every linked snapshot
and every history column reads back completely.

usage: kill_test.py --onion ONION --out DIR [--kills N]
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import h5py

p = argparse.ArgumentParser()
p.add_argument("--onion", required=True)
p.add_argument("--out", required=True)
p.add_argument("--kills", type=int, default=10)
args = p.parse_args()
here = os.path.dirname(os.path.abspath(__file__))
example = os.path.join(here, "..", "..", "examples", "polytrope.toml")
rng = random.Random(12345)
failures = 0
for k in range(args.kills):
    out = os.path.join(args.out, f"kill{k}")
    shutil.rmtree(out, ignore_errors=True)
    # Without relaxation the run starts writing at once; a snapshot every few steps keeps
    # the writer busy, so most kills land inside a write.
    proc = subprocess.Popen([args.onion, "run", example, "--out", out, "--quiet",
                             "--set", "polytrope.relax_time=0", "--set", "output.snapshot_every=0.002",
                             "--set", "output.history_every=1", "--set", "run.t_end=1000"])
    while not os.path.exists(os.path.join(out, "run.h5")):
        time.sleep(0.01)
    time.sleep(rng.uniform(0.05, 1.5))
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    try:
        with h5py.File(os.path.join(out, "run.h5"), "r") as f:
            names = sorted(f["snapshots"].keys())
            for n in names:
                for field in f["snapshots"][n]["gas"].values():
                    field[()]
            rows = {len(f["history"][c][()]) for c in f["history"]}
            # No columns at all: killed before the first snapshot, whose index is the first to
            # list the history columns (the folder's first index is written as it is created,
            # before the run has set up): a readable, empty run.
            assert len(rows) <= 1, "history columns of different lengths"
            f["config"].asstr()[()]
        print(f"kill {k}: readable, {len(names)} snapshots, {rows.pop() if rows else 0} history rows")
    except Exception as e:  # noqa: BLE001 (any failure to read is the failure under test)
        failures += 1
        print(f"kill {k}: NOT readable: {e}")
print(f"{args.kills - failures} of {args.kills} killed runs readable")
sys.exit(1 if failures else 0)
