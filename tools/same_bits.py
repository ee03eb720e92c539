#!/usr/bin/python3
"""Runs the same inputs with two onion binaries and says whether their outputs are the same bits.

For a change that must not move a number (a refactoring): every dataset and attribute of run.h5
(the resolved input in /config key by key, but for [output] dir: a key only the new binary
knows is listed, not counted), and every value of summary.json except the wall-clock ones must be
identical, NaN matching NaN.
The cases cover each rule at the inner wall (freezing, accretion, the cushion, the lapse),
each energy integrator, dark shells, pre-heating and the table and polytrope profiles; each
takes a few seconds. Prints one line per case and exits 1 if any differs.

usage: /usr/bin/python3 tools/same_bits.py --old OLD_ONION --new NEW_ONION [--work DIR (default: $TMPDIR/onion-same-bits)] [--case NAME ...]
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import tomllib

import h5py
import numpy as np

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(root, "tests", "regression"))
from check import flatten  # noqa: E402  (nested tables to "section.key")
collapse = os.path.join(root, "examples", "collapse.toml")
peak_1e9 = ["--set", "peak.filter_mass=1e9"]
CASES = {
    "explicit-freeze": (collapse, ["--set", "energy.integrator=explicit"]),
    "explicit-freeze-1e9-lapse": (collapse, ["--set", "energy.integrator=explicit",
                                             "--set", "energy.freeze_lapse=true"] + peak_1e9),
    "imex-accrete-cushion": (collapse, ["--set", "energy.freezing=off", "--set", "boundary.accrete=true",
                                        "--set", "boundary.cushion=5", "--set", "peak.filter_mass=1e14"]),
    "cvode-freeze-cushion": (collapse, ["--set", "energy.integrator=cvode", "--set", "boundary.cushion=3",
                                        "--set", "initial.n_shells=300"] + peak_1e9),
    "cvode-accrete-cushion": (collapse, ["--set", "energy.integrator=cvode", "--set", "energy.freezing=off",
                                         "--set", "boundary.accrete=true", "--set", "boundary.cushion=5",
                                         "--set", "initial.n_shells=300", "--set", "peak.filter_mass=1e14"]),
    "imex-nofreeze-capped": (collapse, ["--set", "energy.freezing=off", "--set", "run.max_steps=20000"]),
    "mixed-explicit": (collapse, ["--set", "energy.integrator=explicit", "--set", "cosmology.omega_b=0.1",
                                  "--set", "dark.n_shells=1000", "--set", "peak.filter_mass=1e11"]),
    "preheat": (collapse, ["--set", "energy.integrator=explicit", "--set", "gas.preheat_temperature=1e5",
                           "--set", "initial.n_shells=300"]),
    "adiabatic-peak": (collapse, ["--set", "cooling.enabled=false", "--set", "run.t_end=0.5"]),
    "polytrope-mode": (os.path.join(root, "tests", "regression", "polytrope_mode2.toml"), []),
    "mixed-tophat": (os.path.join(root, "tests", "regression", "mixed_tophat.toml"), []),
    "table-collapse": (os.path.join(root, "tests", "regression", "table_collapse.toml"), []),
}
# Not what a run computed: how long it took, and which build wrote it.
WALL_KEYS = {"wall_seconds", "wall_seconds_parts", "build"}


def run(onion, toml, sets, out):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [onion, "run", toml, "--out", out, "--quiet", "--set", "output.checkpoint_every=0"] + sets
    return subprocess.run(cmd, capture_output=True, text=True).returncode


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def h5_differences(path_a, path_b):
    """Every dataset and attribute below the root, reached by name (so that the external links
    of an index, and the groups of a finished run.h5, compare alike); the root's attributes say
    which binary wrote the file and when, not what it computed."""
    out = []
    with h5py.File(path_a, "r") as fa, h5py.File(path_b, "r") as fb:
        def walk(name, a, b):
            for k, v in a.attrs.items():
                if name and (k not in b.attrs or not same(v, b.attrs[k])):
                    out.append(f"{name}@{k}")
            if isinstance(a, h5py.Dataset):
                if name != "config" and not same(a[()], b[()]):  # config: config_differences
                    out.append(name)
                return
            for key in sorted(set(a.keys()) | set(b.keys())):
                path = f"{name}/{key}" if name else key
                if key not in b:
                    out.append(f"{path} missing")
                elif key not in a:
                    out.append(f"{path} extra")
                else:
                    walk(path, a[key], b[key])
        walk("", fa, fb)
    return out


def config_differences(path_a, path_b):
    """run.h5's /config, the resolved input as TOML, key by key: a key only the new binary
    knows (a new input key, at the default that keeps the old behaviour) is not a difference
    but is listed, so that the reader can check that its default is the old behaviour.
    Returns (differences, keys only in the new)."""
    texts = []
    for path in (path_a, path_b):
        with h5py.File(path, "r") as f:
            raw = f["config"][()]
            texts.append(raw.decode() if isinstance(raw, bytes) else str(raw))
    a, b = (flatten(tomllib.loads(t)) for t in texts)
    for keys in (a, b):
        keys.pop("output.dir", None)  # where each binary wrote its run
    diffs = [f"config {k}: {a[k]!r} != {b.get(k)!r}" for k in sorted(a) if a[k] != b.get(k)]
    return diffs, sorted(set(b) - set(a))


def json_differences(a, b, path="", new_fields=None):
    """Differences between two summaries; a field only the new binary writes is not one but
    goes into new_fields, as a config key only it knows does."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            if k in WALL_KEYS:
                continue
            if k not in a and new_fields is not None:
                new_fields.append(f"{path}{k}")
            elif k not in a or k not in b:
                out.append(f"{path}{k} only in one")
            else:
                out += json_differences(a[k], b[k], f"{path}{k}.", new_fields)
        return out
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return []
    return [] if a == b and kind(a) == kind(b) else [f"{path[:-1]}: {a!r} != {b!r}"]


def kind(x):
    """A JSON value's type, integers and floats as one: a writer may print 45.0 or 45."""
    return "number" if isinstance(x, (int, float)) and not isinstance(x, bool) else type(x).__name__


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--old", required=True)
    p.add_argument("--new", required=True)
    # Outside the checkout: the runs take some 150 MB, which must not end up in a commit.
    p.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "onion-same-bits"))
    p.add_argument("--case", nargs="*", default=list(CASES))
    args = p.parse_args()
    failed = 0
    for name in args.case:
        toml, sets = CASES[name]
        dirs = [os.path.join(args.work, name, which) for which in ("old", "new")]
        codes = [run(binary, toml, sets, d) for binary, d in zip((args.old, args.new), dirs)]
        diffs = [] if codes[0] == codes[1] else [f"exit codes {codes[0]} != {codes[1]}"]
        diffs += h5_differences(*(os.path.join(d, "run.h5") for d in dirs))
        config_diffs, new_keys = config_differences(*(os.path.join(d, "run.h5") for d in dirs))
        diffs += config_diffs
        summaries = []
        for d in dirs:
            with open(os.path.join(d, "summary.json")) as f:
                summaries.append(json.load(f))
        new_fields = []
        diffs += json_differences(*summaries, new_fields=new_fields)
        new_keys += [f"summary {k}" for k in new_fields]
        steps = summaries[1].get("steps")
        print(f"{name:28s} {'same' if not diffs else 'DIFFERENT'}  ({steps} steps, exit {codes[1]})"
              + ("" if not diffs else ": " + "; ".join(diffs[:8]))
              + ("" if not new_keys else f" (new keys: {', '.join(new_keys)})"), flush=True)
        failed += bool(diffs)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
