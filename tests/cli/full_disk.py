"""A run on a full disk (issue 22, item 1): on a tmpfs of 300 kB, a run with snapshots and
checkpoints must end with one line naming the file and 'No space left on device', exit 1,
no crash; its run.h5 readable with every linked snapshot and its checkpoint usable: once
there is space, --restart continues it to an end bit-identical to a run never short of space.
Needs root to mount the tmpfs; skipped with a message otherwise.

usage: full_disk.py --onion ONION --out DIR
"""
import argparse
import os
import shutil
import subprocess
import sys

import h5py

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tests", "determinism"))
from check import compare_runs  # noqa: E402

POLYTROPE = os.path.join(ROOT, "examples", "polytrope.toml")
# About 500 kB of snapshots in a second: the disk fills after a few checkpoints.
SETS = ["--set", "polytrope.relax_time=0", "--set", "initial.n_shells=100", "--set", "run.t_end=2",
        "--set", "output.snapshot_every=0.05", "--set", "output.checkpoint_every_steps=50"]


def readable(run):
    """'' if run.h5 and every snapshot it links read back, else why not."""
    try:
        with h5py.File(os.path.join(run, "run.h5"), "r") as f:
            for name in f["snapshots"]:
                for field in f["snapshots"][name]["gas"].values():
                    field[()]
            for column in f["history"].values():
                column[()]
        return ""
    except Exception as e:  # noqa: BLE001 (any failure to read is the failure under test)
        return f"run.h5 unreadable: {e}"


def check(onion, out):
    disk = os.path.join(out, "disk")
    run = os.path.join(disk, "run")
    p = subprocess.run([onion, "run", POLYTROPE, "--out", run, "--quiet", *SETS],
                       capture_output=True, text=True, timeout=120)
    lines = p.stderr.strip().splitlines()
    if p.returncode != 1 or len(lines) != 1 or "No space left on device" not in lines[0]:
        return f"on the full disk: exit {p.returncode}, stderr {lines!r}"
    print(f"full disk: exit 1, {lines[0]}")
    why = readable(run)
    if why or not os.path.exists(os.path.join(run, "checkpoint.h5")):
        return why or "no checkpoint left"
    subprocess.run(["mount", "-o", "remount,size=64m", disk], check=True)
    p = subprocess.run([onion, "run", "--restart", run, "--quiet"], capture_output=True, text=True,
                       timeout=120)
    if p.returncode != 0:
        return f"restart once there is space: exit {p.returncode}, {p.stderr.strip()!r}"
    whole = os.path.join(out, "whole")
    subprocess.run([onion, "run", POLYTROPE, "--out", whole, "--quiet", *SETS], check=True,
                   timeout=120)
    return "; ".join(compare_runs(whole, run)[:5])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--onion", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    disk = os.path.join(args.out, "disk")
    if os.path.ismount(disk):
        subprocess.run(["umount", disk], check=True)
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(disk)
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=300k", "tmpfs", disk],
                                           capture_output=True).returncode != 0:
        print("skipped: mounting a small tmpfs needs root")
        return
    try:
        why = check(args.onion, args.out)
    finally:
        subprocess.run(["umount", disk], check=True)
    print("FAIL " + why if why else "ok: one line, exit 1, outputs readable, restart bit-identical")
    sys.exit(1 if why else 0)


if __name__ == "__main__":
    main()
