"""Plots a run folder: energies over time, trajectories of every 50th gas edge, and the first
and last gas profiles of density and internal energy.

usage: python3 tools/plot_run.py RUN_DIR  (writes RUN_DIR/overview.png)
"""
import argparse
import json
import os

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0].replace("\n", " "))
parser.add_argument("run_dir", help="a run folder (run.h5 and summary.json); the figure goes there")
folder = parser.parse_args().run_dir
for needed in ("summary.json", "run.h5"):
    if not os.path.isfile(os.path.join(folder, needed)):
        parser.error(f"{folder}: no {needed} (not a finished onion run folder)")
with open(os.path.join(folder, "summary.json")) as f:
    summary = json.load(f)
with h5py.File(os.path.join(folder, "run.h5"), "r") as f:
    h = {k: f["history"][k][()] for k in f["history"]}
    names = sorted(f["snapshots"].keys())
    snaps = [f["snapshots"][n] for n in names]
    times = np.array([s.attrs["t"] for s in snaps])
    redshifts = [s.attrs.get("z") for s in snaps]
    # Frozen zones (§2.4) leave the gas arrays from the inside: edge j of a snapshot is edge
    # j + id[0] at t = 0, and a frozen edge's trajectory ends (NaN).
    n_edges = len(snaps[0]["gas"]["r"])
    radii = np.full((len(snaps), n_edges), np.nan)
    for k, snap in enumerate(snaps):
        r = snap["gas"]["r"][()]
        offset = int(snap["gas"]["id"][0]) if "id" in snap["gas"] and len(r) > 1 else 0
        radii[k, offset:offset + len(r)] = r
    first = {k: snaps[0]["gas"][k][()] for k in ("r", "rho", "u")}
    last = {k: snaps[-1]["gas"][k][()] for k in ("r", "rho", "u")}

fig, ax = plt.subplots(1, 4, figsize=(18, 4.2))
for key in ("E_kin", "E_th", "E_pot", "E_tot"):
    ax[0].plot(h["t"], h[key] - h[key][0], label=f"{key} - initial", lw=0.8)
ax[0].set_xlabel("t [code]")
ax[0].legend(fontsize=8)
ax[0].set_title("energies")
edges = range(0, radii.shape[1], max(1, radii.shape[1] // 20))
for i in edges:
    ax[1].plot(times, radii[:, i], lw=0.7)
ax[1].set_yscale("log" if np.nanmin(radii[:, 1:]) > 0 else "linear")
ax[1].set_xlabel("t [code]")
ax[1].set_ylabel("r [code]")
ax[1].set_title("gas edges")


def label(i):
    z = redshifts[i]
    return f"t = {times[i]:.4g}" + ("" if z is None else f" (z = {z:.3g})")


for snap, text in ((first, label(0)), (last, label(-1))):
    rz = 0.5 * (snap["r"][1:] + snap["r"][:-1])
    ax[2].loglog(rz, snap["rho"], label=text)
    hot = snap["u"] > 0  # cold gas (u = 0) has no place on a log axis
    ax[3].loglog(rz[hot], snap["u"][hot], label=text)
ax[2].set_xlabel("r [code]")
ax[2].set_ylabel("density")
ax[3].set_xlabel("r [code]")
ax[3].set_ylabel("specific internal energy (u > 0)")
ax[2].legend(fontsize=8)
fig.suptitle(f"{summary['name']}: {summary['steps']} steps, energy error {summary['energy_error']:.2g}")
fig.tight_layout()
path = os.path.join(folder, "overview.png")
fig.savefig(path, dpi=100)
print(path)
