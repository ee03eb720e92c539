"""§3.1: the relaxed n = 1.5 polytrope stays in equilibrium for about 100 dynamical times.

Paper: shell positions fluctuate by |dr/r| < 1e-7, the kinetic energy stays below 1e-14, and
the potential energy, thermal energy and entropy change by less than 1e-8. Those are the
limits checked here (energies relative to their initial values; entropy as the change of the
mean specific entropy in units of k_B / (mu m_H), which is also the mass-weighted relative
change of p / rho^gamma divided by gamma - 1).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
here = os.path.dirname(os.path.abspath(__file__))
run = ov.Run(ov.run(args.onion, os.path.join(here, "equilibrium.toml"), os.path.join(args.out, "equilibrium")))
h = run.history
r = run.field_over_time("r")[:, 1:]  # edge 0 sits at the centre
dr_over_r = np.abs(r / r[0] - 1.0).max(axis=1)
mass = run.snapshot(0)["dm"].sum()

c = ov.Checks("polytrope equilibrium over 100 dynamical times (§3.1)")
c.less("max |dr/r| over all shells and snapshots", dr_over_r.max(), 1e-7)
c.less("max kinetic energy", h["E_kin"].max(), 1e-14)
for name, key in [("potential", "E_pot"), ("thermal", "E_th")]:
    c.less(f"max relative change of the {name} energy", np.abs(h[key] / h[key][0] - 1).max(), 1e-8)
c.less("max change of the mean specific entropy", np.abs(h["S"] - h["S"][0]).max() / mass, 1e-8)
c.true("ran to t_end", h["t"][-1] >= 100.0, f"t = {h['t'][-1]:.4g}")

fig, ax = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
ax[0, 0].semilogy(run.times, np.maximum(dr_over_r, 1e-20))
ax[0, 0].axhline(1e-7, color="k", ls="--", lw=0.8, label="paper's bound")
ax[0, 0].set_ylabel("max |dr/r|")
ax[0, 0].legend()
ax[0, 1].semilogy(h["t"], np.maximum(h["E_kin"], 1e-40))
ax[0, 1].axhline(1e-14, color="k", ls="--", lw=0.8)
ax[0, 1].set_ylabel("kinetic energy")
floor = 1e-18  # below double rounding of these sums: plotted as the floor
for key, label in [("E_pot", "potential"), ("E_th", "thermal")]:
    ax[1, 0].semilogy(h["t"], np.maximum(np.abs(h[key] / h[key][0] - 1), floor), label=label)
ax[1, 0].axhline(1e-8, color="k", ls="--", lw=0.8)
ax[1, 0].set_ylabel("|relative change|")
ax[1, 0].legend()
ax[1, 1].semilogy(h["t"], np.maximum(np.abs(h["S"] - h["S"][0]) / mass, floor))
ax[1, 1].axhline(1e-8, color="k", ls="--", lw=0.8)
ax[1, 1].set_ylabel("|change of mean specific entropy|")
for a in ax[1]:
    a.set_xlabel("t  [sqrt(R^3/GM)]")
fig.suptitle("Relaxed n = 1.5 polytrope, N_g = 500 (Thoul & Weinberg §3.1)")
fig.tight_layout()
figure = os.path.join(args.out, "polytrope_equilibrium.png")
fig.savefig(figure, dpi=110)
ov.finish(c, figure)
