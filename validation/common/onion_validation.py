"""Shared helpers of the validation scripts: run onion, read its outputs, report checks.

Each validation script runs onion on its paper test, computes its own error against the
reference (an analytic solution or a number from the paper), writes a PNG figure and exits
non-zero if any check fails. Every check prints one line: what, measured, limit, verdict.
"""
import argparse
import json
import os
import subprocess
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def code_unit(attr):
    """The cgs value in a dataset's units attribute, 'code length unit = X cm'."""
    text = attr.decode() if isinstance(attr, bytes) else attr
    return float(text.split("=")[1].split()[0])


def arguments(description, extra=None):
    """--onion (the program) and --out (a working folder for runs and figures); `extra(parser)`
    adds a script's own options."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--onion", required=True, help="path of the onion executable")
    p.add_argument("--out", required=True, help="folder for the runs and the figure")
    if extra:
        extra(p)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    return args


def run(onion, toml, out, sets=()):
    """Runs onion on `toml` with --set overrides; returns the run folder."""
    cmd = [onion, "run", toml, "--out", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    return out


def modes(onion, toml, count=2, sets=()):
    """onion's own radial-mode eigenvalues for the polytrope of `toml`."""
    cmd = [onion, "modes", toml, "--count", str(count)]
    for s in sets:
        cmd += ["--set", s]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


class Run:
    """The outputs of one run folder: history columns, snapshots and summary."""

    def __init__(self, folder):
        self.folder = folder
        with open(os.path.join(folder, "summary.json")) as f:
            self.summary = json.load(f)
        with h5py.File(os.path.join(folder, "run.h5"), "r") as f:
            self.history = {k: f["history"][k][()] for k in f["history"]}
            self.snapshot_names = sorted(f["snapshots"].keys())
            self.times = np.array([f["snapshots"][n].attrs["t"] for n in self.snapshot_names])

    def snapshot(self, index, group="gas"):
        """The fields of snapshot `index` (negative counts from the end) as a dict."""
        name = self.snapshot_names[index]
        with h5py.File(os.path.join(self.folder, "run.h5"), "r") as f:
            g = f["snapshots"][name][group]
            return {k: g[k][()] for k in g}

    def field_over_time(self, field, group="gas"):
        """One field of every snapshot, stacked: shape (snapshots, cells)."""
        with h5py.File(os.path.join(self.folder, "run.h5"), "r") as f:
            return np.array([f["snapshots"][n][group][field][()] for n in self.snapshot_names])


class Checks:
    """Collects named checks; report() prints them and returns the exit code."""

    def __init__(self, title):
        self.title = title
        self.rows = []

    def less(self, what, value, limit):
        self.rows.append((what, value, f"< {limit:.3g}", bool(value < limit)))

    def within(self, what, value, target, rel):
        err = abs(value - target) / abs(target)
        self.rows.append((what, value, f"{target:.6g} +/- {100 * rel:.3g}%  (off {100 * err:.3g}%)",
                          bool(err <= rel)))

    def true(self, what, condition, detail=""):
        self.rows.append((what, detail, "", bool(condition)))

    def report(self):
        print(f"== {self.title}")
        for what, value, limit, ok in self.rows:
            v = f"{value:.6g}" if isinstance(value, (float, np.floating)) else str(value)
            print(f"  [{'pass' if ok else 'FAIL'}] {what}: {v} {limit}")
        failed = sum(not r[3] for r in self.rows)
        print(f"== {len(self.rows) - failed} passed, {failed} failed")
        return 1 if failed else 0


def period_from_crossings(t, x):
    """Mean period of an oscillating signal from its upward crossings of its mean, with
    linear interpolation between samples; also returns the number of full periods used."""
    y = x - np.mean(x)
    up = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    tc = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    if len(tc) < 2:
        return float("nan"), 0
    return (tc[-1] - tc[0]) / (len(tc) - 1), len(tc) - 1


def crossing_radius(r, values, level):
    """The outermost r where `values` falls through `level` outwards, linearly interpolated:
    a captured shock's position."""
    k = int(np.nonzero((values[:-1] >= level) & (values[1:] < level))[0][-1])
    return float(r[k] + (level - values[k]) * (r[k + 1] - r[k]) / (values[k + 1] - values[k]))


def runs_per_update(onion, toml, out, sizes, measure, updates=("compatible", "paper")):
    """`measure(folder)` of a run of `toml` at each [initial] n_shells of `sizes` with each
    [scheme] energy_update, keyed by (update, n)."""
    results = {}
    for update in updates:
        for n in sizes:
            folder = run(onion, toml, os.path.join(out, f"{update}_n{n}"),
                         [f"initial.n_shells={n}", f"scheme.energy_update={update}"])
            results[update, n] = measure(folder)
    return results


def check_updates(checks, results, sizes, errors, paper_energy_floor, order=1.0, tolerance=0.25):
    """The checks both shock tests make of runs_per_update's results: the compatible update
    keeps the energy to 1e-10 at every N, the paper's loses more than `paper_energy_floor`, and
    each of the compatible update's `errors` (name -> one error per N) converges at `order`
    (within the fraction `tolerance`) from each N to the next."""
    for n in sizes:
        checks.less(f"compatible, N = {n}: energy error", results["compatible", n]["energy_error"],
                    1e-10)
        paper = results["paper", n]["energy_error"]
        checks.true(f"paper, N = {n}: energy error > {paper_energy_floor:g} (eq 14 in the shock)",
                    paper > paper_energy_floor, f"{paper:.3e}")
    for name, err in errors.items():
        for k in range(1, len(sizes)):
            checks.within(f"compatible: order of the {name} error from N = {sizes[k - 1]} to "
                          f"{sizes[k]}", float(np.log2(err[k - 1] / err[k])), order, tolerance)


def density_panel(ax, results, sizes, r_exact, rho_exact, exact_label, title):
    """The density of runs_per_update's results against an exact profile: the compatible
    update at every N, the paper's at the largest."""
    ax.plot(r_exact, rho_exact, "k-", lw=1, label=exact_label)
    for n in sizes:
        m = results["compatible", n]
        ax.plot(m["r"], m["rho"], "-", lw=1, label=f"compatible, N = {n}")
    m = results["paper", sizes[-1]]
    ax.plot(m["r"], m["rho"], "--", lw=1, label=f"paper (eq 14), N = {sizes[-1]}")
    ax.set_xlim(0, r_exact[-1])
    ax.set_xlabel("r")
    ax.set_ylabel("density")
    ax.set_title(title)
    ax.legend(fontsize=8)


def finish(checks, figure_path):
    print(f"  figure: {figure_path}")
    sys.exit(checks.report())
