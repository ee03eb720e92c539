"""§3.1, Fig 2c: the second radial mode at 15% of the radius steepens into shocks.

Checks: entropy is produced (the rise of the mean specific entropy exceeds, by a factor of
100, the first-order drift of eq 14 that the same run shows at 1% amplitude, about 1e-6 per
period), and it is produced in the outer shells, where the amplitude of the mode is largest:
more than 90% of the mass-weighted entropy rise lies in shells that start outside r = R/2.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import onion_validation as ov  # noqa: E402
from onion_validation import np, plt  # noqa: E402

args = ov.arguments(__doc__)
here = os.path.dirname(os.path.abspath(__file__))
toml = os.path.join(here, "mode.toml")
period = 2 * np.pi / ov.modes(args.onion, toml, count=2)["omega"][1]
periods = 5
run = ov.Run(ov.run(args.onion, toml, os.path.join(args.out, "shock"),
                    ["polytrope.mode=2", "polytrope.amplitude=0.15", f"run.t_end={periods * period}",
                     "output.snapshot_every=0.02"]))
h = run.history
first, last = run.snapshot(0), run.snapshot(-1)
gamma = 5.0 / 3.0
s0 = np.log(first["p"] / first["rho"] ** gamma) / (gamma - 1)
s1 = np.log(last["p"] / last["rho"] ** gamma) / (gamma - 1)
ds = s1 - s0
dm = first["dm"]
mass = dm.sum()
r0 = first["r"]
r_zone = 0.5 * (r0[1:] + r0[:-1])
rise = (h["S"][-1] - h["S"][0]) / mass
outer = (dm * ds)[r_zone > 0.5].sum() / (dm * ds).sum()
q_max = run.field_over_time("q").max(axis=0)

c = ov.Checks("polytrope mode 2 at 15% amplitude: shocks in the outer shells (§3.1, Fig 2c)")
c.less("first-order drift bound x 100 (per unit mass) < entropy rise", 100 * 1e-6 * periods, rise)
c.less("fraction of the entropy rise outside r = R/2 > 0.9 (1 - fraction)", 1.0 - outer, 0.1)
print(f"  entropy rise per unit mass {rise:.4g}; fraction outside R/2: {outer:.4f}")

fig, ax = plt.subplots(1, 3, figsize=(15, 4.8))
r = run.field_over_time("r")
for i in range(10, r.shape[1], 10):
    ax[0].plot(run.times / period, r[:, i], lw=0.6, color="C0")
ax[0].set_xlabel("t / T_2")
ax[0].set_ylabel("shell radius r / R")
ax[0].set_title("every 10th shell (the outermost are ejected)")
ax[0].set_ylim(0, 2)
ax[1].plot(h["t"] / period, (h["S"] - h["S"][0]) / mass)
ax[1].set_xlabel("t / T_2")
ax[1].set_ylabel("entropy produced per unit mass")
ax[2].plot(r_zone, ds, label="ds over the run")
ax2 = ax[2].twinx()
ax2.semilogy(r_zone, np.maximum(q_max, 1e-30), color="C1", lw=0.7, label="max q")
ax2.set_ylabel("max viscous pressure q", color="C1")
ax2.set_ylim(1e-12, None)
ax[2].set_xlabel("initial radius of the zone, r / R")
ax[2].set_ylabel("specific entropy change")
fig.suptitle(f"Second mode at 15% amplitude, N_g = 500, {periods} periods (Thoul & Weinberg Fig 2c)")
fig.tight_layout()
figure = os.path.join(args.out, "polytrope_shock.png")
fig.savefig(figure, dpi=100)
ov.finish(c, figure)
