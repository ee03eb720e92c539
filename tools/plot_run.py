"""Plots a run folder: energies over time and the first and last gas profiles.

usage: python3 tools/plot_run.py RUN_DIR  (writes RUN_DIR/overview.png)
"""
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

folder = sys.argv[1]
with open(os.path.join(folder, "summary.json")) as f:
    summary = json.load(f)
with h5py.File(os.path.join(folder, "run.h5"), "r") as f:
    h = {k: f["history"][k][()] for k in f["history"]}
    names = sorted(f["snapshots"].keys())
    first = {k: f["snapshots"][names[0]]["gas"][k][()] for k in ("r", "rho", "u")}
    last = {k: f["snapshots"][names[-1]]["gas"][k][()] for k in ("r", "rho", "u")}
    t_last = f["snapshots"][names[-1]].attrs["t"]

fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
for key in ("E_kin", "E_th", "E_pot", "E_tot"):
    ax[0].plot(h["t"], h[key] - h[key][0], label=f"{key} - initial", lw=0.8)
ax[0].set_xlabel("t [code]")
ax[0].legend(fontsize=8)
ax[0].set_title("energies")
for snap, label in ((first, "t = 0"), (last, f"t = {t_last:.4g}")):
    rz = 0.5 * (snap["r"][1:] + snap["r"][:-1])
    ax[1].semilogy(rz, snap["rho"], label=label)
    ax[2].semilogy(rz, snap["u"], label=label)
ax[1].set_xlabel("r [code]")
ax[1].set_ylabel("density")
ax[2].set_xlabel("r [code]")
ax[2].set_ylabel("specific internal energy")
ax[1].legend()
fig.suptitle(f"{summary['name']}: {summary['steps']} steps, energy error {summary['energy_error']:.2g}")
fig.tight_layout()
path = os.path.join(folder, "overview.png")
fig.savefig(path, dpi=100)
print(path)
