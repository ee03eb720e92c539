"""Determinism: the same input run twice gives bit-identical outputs.

Compares every dataset and attribute of the two run.h5 files bit for bit, except the root
attribute `created` (a wall-clock date) and, in /config, `[output] dir` (where each run was
written), and summary.json except `wall_seconds`, `wall_seconds_parts` and each level's
`wall_seconds`.
usage: check.py --onion ONION --input FILE.toml --out DIR [--set ...]
"""
import argparse
import json
import os
import subprocess
import sys
import tomllib

import h5py
import numpy as np

def compare_runs(run_a, run_b):
    """Every difference between two run folders, bit for bit, apart from wall-clock fields."""
    differences = []
    with h5py.File(os.path.join(run_a, "run.h5")) as fa, h5py.File(os.path.join(run_b, "run.h5")) as fb:
        _compare("/", fa, fb, differences)
    sa, sb = (json.load(open(os.path.join(r, "summary.json"))) for r in (run_a, run_b))
    for s in (sa, sb):
        s.pop("wall_seconds", None)
        s.pop("wall_seconds_parts", None)
        for level in s.get("levels", []):  # block timesteps: each level's wall seconds
            level.pop("wall_seconds", None)
    if sa != sb:
        differences.append("summary.json: " + ", ".join(k for k in sa if sa.get(k) != sb.get(k)))
    return differences


def _config_without_dir(dataset):
    raw = dataset[()]
    config = tomllib.loads(raw.decode() if isinstance(raw, bytes) else str(raw))
    config.get("output", {}).pop("dir", None)
    return config


def _compare(name, a, b, differences):
    for key in sorted(set(a.attrs) | set(b.attrs)):
        if name == "/" and key == "created":
            continue
        va, vb = a.attrs.get(key), b.attrs.get(key)
        if not np.array_equal(np.asarray(va), np.asarray(vb)):
            differences.append(f"attribute {name}@{key}")
    if isinstance(a, h5py.Dataset):
        if name == "/config":
            if _config_without_dir(a) != _config_without_dir(b):
                differences.append("dataset /config")
            return
        x, y = a[()], b[()]
        same = (x.tobytes() == y.tobytes()) if isinstance(x, np.ndarray) else (x == y)
        if not same:
            differences.append(f"dataset {name}")
        return
    if set(a.keys()) != set(b.keys()):
        differences.append(f"members of {name}")
    for key in sorted(set(a.keys()) & set(b.keys())):
        _compare(f"{name.rstrip('/')}/{key}", a[key], b[key], differences)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--onion", required=True)
    p.add_argument("--input", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--set", action="append", default=[])
    args = p.parse_args()

    runs = []
    for k in ("a", "b"):
        out = os.path.join(args.out, k)
        cmd = [args.onion, "run", args.input, "--out", out, "--quiet"]
        for s in args.set:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True)
        runs.append(out)
    differences = compare_runs(*runs)
    for d in differences:
        print("differs:", d)
    print("bit-identical" if not differences else f"{len(differences)} differences")
    sys.exit(1 if differences else 0)


if __name__ == "__main__":
    main()
